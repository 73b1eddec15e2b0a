//! Interop with a non-ROS-library robot (INTERFACES.md "standard" input mode): a Python Cyclone
//! DDS peer publishes `ps0/ps2/ps5` (sensor_msgs/Range, m) and `ls0/ls2/ls5`
//! (sensor_msgs/Illuminance, lux) under their ROS 2 DDS names and receives `cmd_vel` from
//! `snn_controller_node run --input standard`. The commands equal what the same genome computes
//! in process from the same readings (MODEL.md §1 inputs via `inputs_from_standard`, §3–§4
//! network, §5 kinematics), tick for tick. The readings include a NaN illuminance and a range
//! that cannot be (negative): clamped (with a warning), no crash.
//!
//! Inside a loopback-only namespace only (Cyclone multicasts a probe at start-up); needs
//! `scripts/python-env.sh` and the workspace binaries.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use futures::FutureExt;
use graph_runtime::{GraphNode, GraphOptions};
use graph_tests::graph::{controller, line_with, strings, STARTUP};
use graph_tests::{domains, require_loopback_netns, Proc};
use snn_msgs::{topics, SetGenomeRequest};
use snn_network::action::LowLow;
use snn_network::controller::Controller;
use snn_network::genome::Genome;
use snn_network::genome::SiteRule;
use snn_network::messages::{controller_messages, inputs_from_standard};

const NS: &str = "/w0";
const COUNT: usize = 40;
/// ps0, ps2, ps5 (m) and ls0, ls2, ls5 (lux): a negative range and NaN lux are broken
/// sensors, both clamped; 5 m is far beyond the IR sensor's reach (reads 0, no warning).
const RANGES: [f32; 3] = [0.02, -0.01, 5.0];
const LUX: [f64; 3] = [700.0, f64::NAN, 40.0];

#[test]
fn a_python_robot_gets_the_commands_the_genome_computes_in_process() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let python = root.join(".venv/bin/python");
    assert!(
        python.is_file(),
        "{} missing: run scripts/python-env.sh first",
        python.display()
    );
    let mut ctl = controller(domains::ROBOT_PEER, NS, &["--input", "standard"]).unwrap();

    let script = root
        .join("tests/graph_python/dds_peer.py")
        .display()
        .to_string();
    let ranges = RANGES.map(|r| r.to_string()).join(",");
    let lux = LUX
        .map(|l| {
            if l.is_nan() {
                "nan".to_string()
            } else {
                l.to_string()
            }
        })
        .join(",");
    let d = domains::ROBOT_PEER.to_string();
    let args = strings(&[
        &script,
        "--robot",
        "--domain",
        &d,
        "--namespace",
        NS,
        "--ranges",
        &ranges,
        "--lux",
        &lux,
        "--count",
        &COUNT.to_string(),
        "--timeout",
        "60",
    ]);
    let mut peer = Proc::spawn("dds_peer.py --robot", &python, &args, &[]).unwrap();
    line_with(&peer, "matched", STARTUP, "the peer's matched line").unwrap();
    // Matching is per direction: give the controller's writers time to match the peer's readers
    // (cmd_vel before the genome is loaded is never published, so nothing is lost either way;
    // the steps list below checks the first command is the network's step 0).
    std::thread::sleep(Duration::from_millis(500));

    let text = std::fs::read_to_string(
        root.join("snn_controller_node/network/tests/vectors/1-unipolar.genome.json"),
    )
    .unwrap();
    let genome = Genome::from_json(&text, SiteRule::NoIo).unwrap();
    let opts = GraphOptions::new("robot_peer_test")
        .with_domain_id(Some(domains::ROBOT_PEER))
        .with_namespace(NS);
    let mut node = GraphNode::start(&opts).unwrap();
    let client = node.client_of(&topics::SET_GENOME).unwrap();
    smol::block_on(async {
        let deadline = Instant::now() + STARTUP;
        loop {
            let matched = futures::select! {
                () = client.wait_for_service(node.node()).fuse() => true,
                _ = FutureExt::fuse(smol::Timer::after(Duration::from_millis(250))) => false,
            };
            if matched {
                break;
            }
            assert!(Instant::now() < deadline, "set_genome not reachable");
        }
        let req = SetGenomeRequest {
            genome_json: text.clone(),
            synapse_type: "unipolar".into(),
            low_low: String::new(),
            reading: String::new(),
            for_trial: false,
            trial_id: 0,
        };
        let resp = client.async_call_service(req).await.unwrap();
        assert!(resp.accepted, "{resp:?}");
    });

    let report = loop {
        let line = peer
            .json_line(Duration::from_secs(90), "the peer's report")
            .unwrap();
        if line.get("cmd_vel").is_some() {
            break line;
        }
    };
    let steps: Vec<u64> = serde_json::from_value(report["steps"].clone()).unwrap();
    assert_eq!(
        steps.first(),
        Some(&0),
        "the first network_activity the peer saw is not step 0: {steps:?}"
    );
    let got: Vec<[f64; 2]> = serde_json::from_value(report["cmd_vel"].clone()).unwrap();
    assert_eq!(got.len(), COUNT);

    let (inputs, warnings) = inputs_from_standard(RANGES.map(f64::from), LUX);
    assert_eq!(
        warnings.len(),
        2,
        "the NaN lux and the negative range are clamped: {warnings:?}"
    );
    let mut net = Controller::new(&genome, LowLow::default());
    let expected: Vec<[f64; 2]> = (0..COUNT as u64)
        .map(|step| {
            let s = net.step(&inputs);
            let m = controller_messages(&s.report, step, s.wheels, 0);
            [m.cmd_vel.linear.x, m.cmd_vel.angular.z]
        })
        .collect();
    assert_eq!(
        got, expected,
        "cmd_vel over DDS vs in process, tick by tick"
    );
    assert!(peer.wait(Duration::from_secs(10)).unwrap().success());
    assert!(
        ctl.wait(Duration::from_millis(100)).is_err(),
        "the controller survived the bad readings"
    );
    ctl.signal("TERM").unwrap();
    assert!(ctl.wait(Duration::from_secs(10)).unwrap().success());
}
