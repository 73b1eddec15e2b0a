//! Interop with a non-Rust DDS stack: Eclipse Cyclone DDS from Python (what rmw_cyclonedds
//! uses) plays a robot in standard mode against `pong --relay`: Range on `ps0` in, Twist on
//! `cmd_vel` out, matched by DDS type name, reliable/volatile/keep-last 10 both ways.
//! Inside a loopback-only namespace only (Cyclone multicasts a probe at start-up).
//!
//! Needs `cargo build -p graph_runtime --examples` and `scripts/python-env.sh` first.

use std::path::PathBuf;
use std::time::Duration;

use graph_tests::{built_binary, domains, require_loopback_netns, Proc};
use serde_json::json;

#[test]
fn python_cyclonedds_robot_gets_one_twist_per_range_reading() {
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
    let pong = built_binary("pong", true, "graph_runtime").unwrap_or_else(|e| panic!("{e}"));
    let d = domains::PYTHON_PEER.to_string();
    let relay = Proc::spawn(
        "pong --relay",
        &pong,
        &["--relay".into(), "--domain-id".into(), d.clone()],
        &[],
    )
    .unwrap();
    relay
        .json_line(Duration::from_secs(20), "pong's ready line")
        .unwrap();
    let script = root
        .join("tests/graph_python/dds_peer.py")
        .display()
        .to_string();
    let args = [
        script,
        "--domain".into(),
        d,
        "--count".into(),
        "20".into(),
        "--timeout".into(),
        "20".into(),
    ];
    let mut peer = Proc::spawn("dds_peer.py", &python, &args, &[]).unwrap();
    let report = peer
        .json_line(Duration::from_secs(30), "the peer's report")
        .unwrap();
    assert_eq!(report["answers"], json!(20), "{report}");
    assert_eq!(report["mismatches"], json!([]), "{report}");
    assert!(peer.wait(Duration::from_secs(10)).unwrap().success());
}
