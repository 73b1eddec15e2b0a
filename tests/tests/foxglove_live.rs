//! Issue 28, `evolver_node evolve --live [HOST:]PORT`: the best controller so far re-run at
//! robot speed beside the evolution, streamed through the Foxglove sink, seen by the official
//! npm client `@foxglove/ws-protocol` (tests/foxglove/client.mjs, offering only the old
//! subprotocol name `foxglove.websocket.v1` as Foxglove Studio 1.48 does):
//!
//! - every topic of a bag is advertised, with the bag's encodings, ROS types and schema texts;
//! - the first `/tf`, `/tf_static`, `/arena_markers`, `/path`, `/cmd_vel` and `/ps0` messages
//!   are CDR bytes that the run's own `--record improvements` bags hold on those topics (the
//!   live view plays the best's evaluation, which those bags recorded), and the client's own
//!   CDR reader finds `odom` → `base_link` in `/tf` and the six sensor mounts in `/tf_static`;
//! - the evolution's files (`generations.csv`, `best_genome.json`, the bags' names) are the
//!   same as those of the same run without `--live`.
//!
//! Needs `scripts/foxglove-env.sh` (the npm client) and the workspace binaries built. The
//! viewer is waited for before generation 0 (`--live-wait`), so the test does not race the GA.

use std::path::Path;
use std::time::Duration;

use graph_tests::foxglove::{
    assert_channel, assert_tf_frames, client, first, served_url, spawn_logged,
};
use graph_tests::graph::{bin, evolver};

/// A small phototaxis evolution that records each new best, as `evolve` arguments.
fn small(out: &Path) -> Vec<String> {
    [
        "evolve",
        "--task",
        "phototaxis",
        "--synapse",
        "unipolar",
        "--population",
        "10",
        "--generations",
        "30",
        "--seed",
        "5",
        "--record",
        "improvements",
        "--out",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec()
}

/// Every message's bytes of every bag under `bags`, by topic.
fn bag_messages(bags: &Path) -> Vec<(String, Vec<u8>)> {
    let mut all = Vec::new();
    for entry in std::fs::read_dir(bags).unwrap() {
        let reader = snn_bag::BagReader::open(entry.unwrap().path()).unwrap();
        for m in reader.messages().unwrap() {
            let m = m.unwrap();
            all.push((m.topic, m.data));
        }
    }
    all
}

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn evolve_live_streams_the_best_as_the_bags_hold_it_and_leaves_the_results_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = tmp.path().join("plain");
    let args = small(&plain);
    evolver(&args.iter().map(String::as_str).collect::<Vec<_>>());

    let live = tmp.path().join("live");
    let mut args = small(&live);
    args.extend(["--live", "127.0.0.1:0", "--live-wait", "120"].map(String::from));
    let log = tmp.path().join("live.log");
    let mut evolve = spawn_logged("evolve --live", &bin("evolver_node").unwrap(), &args, &log);
    let url = served_url(&log, &mut evolve);
    assert!(url.starts_with("ws://127.0.0.1:"), "{url}");

    let wanted: Vec<String> = [
        "/tf",
        "/tf_static",
        "/arena_markers",
        "/path",
        "/cmd_vel",
        "/ps0",
    ]
    .map(String::from)
    .to_vec();
    let report = client(&url, "foxglove.websocket.v1", &wanted, 120);
    assert_eq!(report["protocol"], "foxglove.websocket.v1", "bridged");
    assert_eq!(report["server"], "evolver_node evolve --live");

    let status = evolve.wait(Duration::from_secs(600)).unwrap();
    let text = std::fs::read_to_string(&log).unwrap_or_default();
    assert!(status.success(), "evolve --live failed ({status}): {text}");
    assert!(text.contains("live: a viewer subscribed"), "{text}");

    // the channels are a bag's topics, as the bag holds them
    let bags = live.join("bags");
    let bag_names = names(&bags);
    let reader = snn_bag::BagReader::open(bags.join(&bag_names[0])).unwrap();
    let topics = reader.topics();
    assert_eq!(
        report["channels"].as_array().unwrap().len(),
        topics.len(),
        "every topic of a bag: {report}"
    );
    for t in &topics {
        assert_channel(&report, &t.name, &t.ros_type, &t.schema_text);
    }
    // the messages are the bags' bytes
    let recorded = bag_messages(&bags);
    for topic in &wanted {
        let (bytes, _) = first(&report, topic);
        assert!(
            recorded.iter().any(|(t, b)| t == topic && *b == bytes),
            "{topic}: the first live message is in none of the run's bags"
        );
    }
    assert_tf_frames(&report, "/tf", 1, "odom", "base_link");
    assert_tf_frames(&report, "/tf_static", 6, "base_link", "ps0");

    // the evolution is the same with and without --live
    for file in ["generations.csv", "best_genome.json"] {
        assert_eq!(
            std::fs::read(plain.join(file)).unwrap(),
            std::fs::read(live.join(file)).unwrap(),
            "{file} differs with --live"
        );
    }
    assert_eq!(names(&plain.join("bags")), bag_names, "the bags recorded");
}

/// `--live` refuses a host that is not a loopback address without `--live-remote`, before
/// anything is written.
#[test]
fn evolve_live_is_loopback_only_unless_asked() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let mut args = small(&out);
    args.extend(["--live", "0.0.0.0:0"].map(String::from));
    let run = std::process::Command::new(bin("evolver_node").unwrap())
        .args(&args)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "{err}");
    assert!(err.contains("--live-remote"), "{err}");
    assert!(!out.join("generations.csv").exists());
}
