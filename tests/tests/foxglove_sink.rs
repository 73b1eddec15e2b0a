//! Issue 28, the Foxglove live sink (`graph_runtime::foxglove`), seen by the official npm
//! client `@foxglove/ws-protocol` (tests/foxglove/client.mjs on Node's WebSocket):
//!
//! - `evolver_node replay bags/tmaze_unipolar --foxglove 127.0.0.1:0`: a client offering only
//!   the old subprotocol name `foxglove.websocket.v1` (as Foxglove Studio 1.48 does) is served
//!   through the bridge; it is advertised every topic of the bag with encoding `cdr`, schema
//!   encoding `ros2msg`, the ROS type as schema name and the schema text the bag holds (the
//!   writer's `RosMessage::schema_text`); the first messages of `/tf`, `/tf_static`,
//!   `/arena_markers` and `/path` are the bag's first ones on those topics, byte for byte,
//!   stamped with their log times, and the tf frames read by the client's own CDR reader are
//!   `odom` → `base_link` and `base_link` → the sensors. A second client offering the crate's
//!   own `foxglove.sdk.v1` is served that one.
//! - `arena_sim_node --foxglove`: the node's channels (namespaced like its DDS topics) with the
//!   same schemas, and a trial's first tf, markers and path (a trial started over DDS, with
//!   no controller: step 0 is published at the start).
//!
//! Needs `scripts/foxglove-env.sh` (the npm client) and the workspace binaries built; the
//! arena test runs inside a loopback-only namespace.

use std::collections::BTreeMap;
use std::time::Duration;

use graph_runtime::service::{call_idempotent, Resend};
use graph_runtime::{GraphNode, GraphOptions};
use graph_tests::foxglove::{
    assert_channel, assert_tf_frames, client, first, report, served_url, spawn_logged, start_client,
};
use graph_tests::graph::{bin, graph_args, workspace};
use graph_tests::wait::settle;
use graph_tests::{domains, require_loopback_netns};
use serde_json::Value;
use snn_msgs::{cdr, MarkerArray, Path as PathMsg, RosMessage, StartTrialRequest, TFMessage};

/// How long the start_trial call may take (a loaded 2-core machine).
const CALL: Duration = Duration::from_secs(30);

/// The live-view topics every check looks at, with their types' schema texts.
fn live_view_schemas() -> [(&'static str, &'static str, String); 4] {
    [
        ("tf", TFMessage::ROS_TYPE, TFMessage::schema_text()),
        ("tf_static", TFMessage::ROS_TYPE, TFMessage::schema_text()),
        (
            "arena_markers",
            MarkerArray::ROS_TYPE,
            MarkerArray::schema_text(),
        ),
        ("path", PathMsg::ROS_TYPE, PathMsg::schema_text()),
    ]
}

#[test]
fn replay_serves_the_shipped_bag_to_the_npm_client_under_both_protocol_names() {
    let root = workspace();
    let bag_dir = root.join("bags/tmaze_unipolar");
    let reader = snn_bag::BagReader::open(&bag_dir).expect("the shipped bag");
    let topics = reader.topics();
    let mut bag_first: BTreeMap<String, (Vec<u8>, u64)> = BTreeMap::new();
    for m in reader.messages().unwrap() {
        let m = m.unwrap();
        bag_first.entry(m.topic).or_insert((m.data, m.log_time));
    }

    let tmp = tempfile::tempdir().unwrap();
    let log = tmp.path().join("replay.log");
    let args: Vec<String> = [
        "replay",
        bag_dir.to_str().unwrap(),
        "--foxglove",
        "127.0.0.1:0",
    ]
    .map(String::from)
    .to_vec();
    let mut replay = spawn_logged(
        "replay --foxglove",
        &bin("evolver_node").unwrap(),
        &args,
        &log,
    );
    let url = served_url(&log, &mut replay);
    assert!(url.starts_with("ws://127.0.0.1:"), "{url}");

    let wanted: Vec<String> = live_view_schemas()
        .iter()
        .map(|(t, _, _)| format!("/{t}"))
        .collect();
    let old = client(&url, "foxglove.websocket.v1", &wanted, 60);
    assert_eq!(old["protocol"], "foxglove.websocket.v1", "bridged: {old}");
    assert_eq!(old["server"], "evolver_node replay");
    assert_eq!(
        old["channels"].as_array().unwrap().len(),
        topics.len(),
        "every topic of the bag"
    );
    for t in &topics {
        assert_channel(&old, &t.name, &t.ros_type, &t.schema_text);
    }
    for (topic, ros_type, schema) in live_view_schemas() {
        let topic = format!("/{topic}");
        assert_channel(&old, &topic, ros_type, &schema);
        let (bytes, time) = first(&old, &topic);
        let (bag_bytes, bag_time) = &bag_first[&topic];
        assert_eq!(&bytes, bag_bytes, "{topic}: the bag's CDR bytes");
        assert_eq!(time, *bag_time, "{topic}: the bag's log time");
    }
    assert_tf_frames(&old, "/tf", 1, "odom", "base_link");
    assert_tf_frames(&old, "/tf_static", 6, "base_link", "ps0");
    let markers: MarkerArray = cdr::from_cdr(&first(&old, "/arena_markers").0).unwrap();
    assert!(
        markers.markers.iter().any(|m| m.ns == "walls"),
        "{markers:?}"
    );
    let path: PathMsg = cdr::from_cdr(&first(&old, "/path").0).unwrap();
    assert_eq!(path.header.frame_id, "odom");
    assert!(!path.poses.is_empty());

    // The play goes on (the trial is minutes long): a client of the crate's own protocol name
    // joins it and gets the same channels and live transforms.
    // The latched topics (transient-local in the bag) reach it at once: the last
    // tf_static, sent at step 0 only, with its own time.
    let late: Vec<String> = ["/tf", "/tf_static", "/arena_markers"]
        .map(String::from)
        .to_vec();
    let new = client(&url, "foxglove.sdk.v1", &late, 60);
    assert_eq!(new["protocol"], "foxglove.sdk.v1", "{new}");
    assert_eq!(new["channels"], old["channels"]);
    assert_tf_frames(&new, "/tf", 1, "odom", "base_link");
    let (_, later) = first(&new, "/tf");
    assert!(later > bag_first["/tf"].1, "joined later: {later}");
    assert_eq!(
        first(&new, "/tf_static"),
        bag_first["/tf_static"],
        "latched"
    );
    assert!(
        first(&new, "/arena_markers").1 <= later,
        "the last array before it joined"
    );
}

#[test]
fn arena_sim_serves_its_topics_and_a_trials_first_step() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let tmp = tempfile::tempdir().unwrap();
    let log = tmp.path().join("arena.log");
    let ns = "/fox";
    let mut args: Vec<String> = ["--foxglove", "0"].map(String::from).to_vec();
    args.extend(graph_args(domains::FOXGLOVE, ns));
    let mut sim = spawn_logged(
        "arena_sim_node --foxglove",
        &bin("arena_sim_node").unwrap(),
        &args,
        &log,
    );
    let url = served_url(&log, &mut sim);
    sim.json_line(Duration::from_secs(30), "the sim's ready line")
        .unwrap();

    // a trial started over DDS: step 0 is published at once, and again each resend
    let opts = GraphOptions::new("foxglove_test")
        .with_domain_id(Some(domains::FOXGLOVE))
        .with_namespace(ns);
    let mut node = GraphNode::start(&opts).unwrap();
    let start = node.client_of(&snn_msgs::topics::START_TRIAL).unwrap();
    let wanted: Vec<String> = live_view_schemas()
        .iter()
        .map(|(t, _, _)| format!("{ns}/{t}"))
        .collect();
    // the client has subscribed before the trial starts (tf_static is sent at step 0 only)
    let viewer = start_client(&url, "foxglove.websocket.v1", &wanted, 90);
    // the protocol does not acknowledge a subscription: give the server time to take them
    std::thread::sleep(Duration::from_secs(2));
    let request = StartTrialRequest {
        trial_id: 7,
        task: "tmaze".into(),
        seed: 3,
        ..StartTrialRequest::default()
    };
    let answer = smol::block_on(async {
        // made again: ros2-client's match wait can miss an event and then waits forever
        settle("start_trial", || start.wait_for_service(node.node())).await;
        call_idempotent(&start, "start_trial", &request, Resend::within(CALL)).await
    })
    .unwrap();
    assert!(answer.accepted, "{answer:?}");
    let report = report(viewer, 90);
    assert_eq!(report["server"], "arena_sim");
    for (topic, ros_type, schema) in live_view_schemas() {
        assert_channel(&report, &format!("{ns}/{topic}"), ros_type, &schema);
    }
    assert_tf_frames(&report, &format!("{ns}/tf"), 1, "odom", "base_link");
    assert_tf_frames(&report, &format!("{ns}/tf_static"), 6, "base_link", "ps0");
    let tf: TFMessage = cdr::from_cdr(&first(&report, &format!("{ns}/tf")).0).unwrap();
    let (_, stamp) = first(&report, &format!("{ns}/tf"));
    let s = &tf.transforms[0].header.stamp;
    assert_eq!(
        stamp,
        s.sec as u64 * 1_000_000_000 + s.nanosec as u64,
        "the message time is its stamp"
    );
    let path: PathMsg = cdr::from_cdr(&first(&report, &format!("{ns}/path")).0).unwrap();
    assert_eq!(path.header.frame_id, "odom");

    // A viewer joining after step 0 still gets the latched tf_static and markers.
    let latched = [format!("{ns}/tf_static"), format!("{ns}/arena_markers")];
    let late = client(&url, "foxglove.sdk.v1", &latched, 60);
    for topic in &latched {
        assert_eq!(
            first(&late, topic),
            first(&report, topic),
            "{topic} latched"
        );
    }
}

/// bags/foxglove_layout.json names only topics the shipped bag holds, and a frame its
/// transforms have, so importing it shows the bag.
#[test]
fn the_shipped_layout_names_the_bags_topics_and_frames() {
    let root = workspace();
    let layout: Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("bags/foxglove_layout.json")).unwrap(),
    )
    .unwrap();
    let reader = snn_bag::BagReader::open(root.join("bags/tmaze_unipolar")).unwrap();
    let topics: Vec<String> = reader.topics().into_iter().map(|t| t.name).collect();
    let mut frames = Vec::new();
    for m in reader.messages().unwrap() {
        let m = m.unwrap();
        if m.topic == "/tf" || m.topic == "/tf_static" {
            for t in m.decode::<TFMessage>().unwrap().transforms {
                frames.push(t.header.frame_id);
                frames.push(t.child_frame_id);
            }
        }
    }
    let panels = layout["configById"].as_object().unwrap();
    let mut named = Vec::new();
    for (id, config) in panels {
        if id.starts_with("3D!") {
            let follow = config["followTf"].as_str().unwrap();
            assert!(frames.iter().any(|f| f == follow), "{id}: frame {follow}");
            named.extend(config["topics"].as_object().unwrap().keys().cloned());
        }
        if let Some(path) = config["topicPath"].as_str() {
            named.push(path.to_string());
        }
    }
    assert!(named.len() >= 3, "{named:?}");
    for topic in &named {
        assert!(
            topics.contains(topic),
            "{topic} is not in the bag: {topics:?}"
        );
    }
    // and the layout's panels are the ones it lays out
    let leaves = [&layout["layout"]["first"], &layout["layout"]["second"]];
    for leaf in leaves {
        assert!(panels.contains_key(leaf.as_str().unwrap()), "{leaf}");
    }
}
