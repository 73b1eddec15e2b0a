//! Issue 4, `evolver_node replay BAG --publish`: the shipped T-maze bag's sensor frames,
//! played onto the graph at 20× their recorded timing, drive a live `snn_controller` (frame
//! input, the bag's genome loaded at start) to the same wheel commands as the bag holds,
//! message for message — what `ros2 bag play` into a live controller does on a ROS machine.
//!
//! Before the play, a probe frame answered and a `reset` make sure the controller's writer has
//! matched the test's reader (else its first answers could be lost to it, 1 run in 10 here).
//!
//! Real processes inside a loopback-only namespace; needs the workspace binaries built.

use std::process::Command;
use std::time::{Duration, Instant};

use graph_runtime::service::{call_idempotent, Resend};
use graph_runtime::{GraphNode, GraphOptions};
use graph_tests::graph::{bin as built, controller, workspace};
use graph_tests::{domains, require_loopback_netns};
use ros2_client::QosProfile;
use snn_msgs::{topics, AnyMessage, RosMessage, SensorFrame, TriggerRequest, WheelCommand};

const DOMAIN: u16 = domains::PUBLISH;
const NS: &str = "/play";

#[test]
fn published_frames_drive_a_live_controller_to_the_recorded_commands() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let root = workspace();
    let bag_dir = root.join("bags/tmaze_unipolar");
    let genome = root.join("bags/tmaze_unipolar_genome.json");
    let recorded: Vec<WheelCommand> = evolver_record::replay::RecordedEvaluation::load(&bag_dir)
        .expect("the shipped bag")
        .messages
        .into_iter()
        .filter_map(|(topic, _, m)| match m {
            AnyMessage::WheelCommand(w) if topic == "wheel_cmd" => Some(w),
            _ => None,
        })
        .collect();
    assert!(
        recorded.len() > 2000,
        "run 0 has {} answers",
        recorded.len()
    );

    let _ctl = controller(DOMAIN, NS, &["--genome", genome.to_str().unwrap()]).unwrap();
    let opts = GraphOptions::new("publish_test")
        .with_domain_id(Some(DOMAIN))
        .with_namespace(NS);
    let mut node = GraphNode::start(&opts).unwrap();
    let deep = QosProfile::from(topics::WHEEL_CMD.qos())
        .history(ros2_client::qos::History::KeepLast { depth: 8192 });
    let answers = node
        .subscription::<WheelCommand>(
            topics::WHEEL_CMD.name(),
            WheelCommand::PACKAGE,
            WheelCommand::NAME,
            &deep,
        )
        .unwrap();
    smol::block_on(answers.wait_for_publisher(node.node()));
    // That is this reader's view. The controller's wheel_cmd writer may match this reader a
    // moment later, and what it writes before that is lost to it (volatile). A probe frame,
    // sent again until answered, proves the writer has matched; `reset` then puts the network
    // back to the genome's start, where the bag's run 0 begins.
    let frames = node.publish_to(&topics::SENSOR_FRAME).unwrap();
    let reset = node.client_of(&topics::RESET).unwrap();
    let mut probe = SensorFrame {
        trial_id: u32::MAX,
        ..SensorFrame::default()
    };
    probe.header.stamp.sec = 4242;
    let deadline = Instant::now() + Duration::from_secs(30);
    'probe: loop {
        frames.publish(probe.clone()).unwrap();
        let until = Instant::now() + Duration::from_millis(300);
        while Instant::now() < until {
            match answers.take() {
                Ok(Some((w, _))) if w.header.stamp == probe.header.stamp => break 'probe,
                Ok(Some(_)) => {}
                _ => std::thread::sleep(Duration::from_millis(10)),
            }
        }
        assert!(Instant::now() < deadline, "no answer to the probe frame");
    }
    let trigger = TriggerRequest::default();
    let resp = smol::block_on(call_idempotent(
        &reset,
        "reset",
        &trigger,
        Resend::within(Duration::from_secs(10)),
    ))
    .unwrap();
    assert!(resp.success, "{resp:?}");
    while let Ok(Some(_)) = answers.take() {}

    let d = DOMAIN.to_string();
    let bin = built("evolver_node").unwrap_or_else(|e| panic!("{e}"));
    let out = Command::new(bin)
        .args([
            "replay",
            bag_dir.to_str().unwrap(),
            "--publish",
            "--topics",
            "sensor_frame",
            "--rate",
            "20",
            "--delay",
            "0.5",
            "--wait-for-subscribers",
            "30",
            "--namespace",
            NS,
            "--domain-id",
            &d,
        ])
        .output()
        .expect("run evolver_node replay --publish");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "replay --publish failed: {stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains(&format!("sensor_frame {}", recorded.len())),
        "every answered frame published: {stdout}"
    );

    let mut got = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(20);
    while got.len() < recorded.len() && Instant::now() < deadline {
        match answers.take() {
            Ok(Some((w, _))) if w.header.stamp == probe.header.stamp => {}
            Ok(Some((w, _))) => got.push(w),
            _ => std::thread::sleep(Duration::from_millis(20)),
        }
    }
    let missing: Vec<u64> = recorded
        .iter()
        .filter(|r| !got.iter().any(|g| g.header.stamp == r.header.stamp))
        .map(|r| r.step)
        .collect();
    assert_eq!(
        got.len(),
        recorded.len(),
        "one answer per published frame; no answer to the frames of steps {missing:?}"
    );
    if let Some(k) = (0..got.len()).find(|&k| got[k] != recorded[k]) {
        panic!(
            "answer {k} differs: live {:?}, recorded {:?}",
            got[k], recorded[k]
        );
    }
}
