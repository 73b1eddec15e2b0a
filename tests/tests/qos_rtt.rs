//! `qos_rtt` (tests/examples/qos_rtt.rs) at its smallest, so that the measurement cannot rot:
//! one round of 20 round trips per transport. It must end cleanly with every step answered
//! (a lost or misnumbered answer is an error there) and print both transports' rows and the
//! round's ratios. Nothing is timed here: the figures are measured, not asserted.

use std::process::Command;

use graph_tests::{built_binary, domains, require_loopback_netns};

#[test]
fn qos_rtt_runs_at_its_smallest() {
    require_loopback_netns().unwrap();
    let exe = built_binary("qos_rtt", true, "graph_tests").unwrap_or_else(|e| panic!("{e}"));
    let domain = domains::QOS_RTT.to_string();
    let args = [
        "--count",
        "20",
        "--rounds",
        "1",
        "--seconds",
        "60",
        "--domain",
        &domain,
    ];
    let out = Command::new(exe).args(args).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "qos_rtt failed: {}\n{stdout}",
        String::from_utf8_lossy(&out.stderr)
    );
    for transport in ["udp", "dds"] {
        assert!(
            stdout.contains(&format!("| 0 | {transport} | 20 |")),
            "no {transport} row:\n{stdout}"
        );
    }
    let last = stdout.lines().last().unwrap_or_default();
    let round: serde_json::Value = serde_json::from_str(last).unwrap();
    for key in ["wall_ratio_median", "cpu_ratio"] {
        let ratio = round[key].as_f64().unwrap_or(0.0);
        assert!(ratio.is_finite() && ratio > 0.0, "{key} = {ratio}: {last}");
    }
}
