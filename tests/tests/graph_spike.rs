//! Phase A of the ROS 2 graph, proved with real processes over DDS/RTPS on 127.0.0.1:
//! `graph_runtime`'s `ping` and `pong` examples exchange geometry_msgs/Twist and call a
//! std_srvs/Trigger service (INTERFACES.md: Enhanced mapping by default), each test on its own
//! ROS domain id, inside a loopback-only network namespace (run via scripts/in-netns.sh).
//!
//! Needs `cargo build -p graph_runtime --examples` first.

use std::path::PathBuf;
use std::time::Duration;

use graph_tests::{built_binary, domains, require_loopback_netns, Proc};
use serde_json::json;

const STARTUP: Duration = Duration::from_secs(20);

fn isolated() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
}

fn example(name: &str) -> PathBuf {
    built_binary(name, true, "graph_runtime").unwrap_or_else(|e| panic!("{e}"))
}

fn args(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

fn pong(domain: u16, extra: &[&str]) -> Proc {
    let d = domain.to_string();
    let mut a = args(&["--domain-id", &d]);
    a.extend(args(extra));
    let p = Proc::spawn("pong", &example("pong"), &a, &[]).unwrap();
    let ready = p.json_line(STARTUP, "pong's ready line").unwrap();
    assert_eq!(ready["domain_id"], json!(domain));
    p
}

fn ping(domain: u16, extra: &[&str]) -> Proc {
    let d = domain.to_string();
    let mut a = args(&["--domain-id", &d]);
    a.extend(args(extra));
    Proc::spawn("ping", &example("ping"), &a, &[]).unwrap()
}

#[test]
fn twists_echo_unchanged_and_trigger_answers_in_order_across_processes() {
    isolated();
    let mut server = pong(domains::PING_PONG, &[]);
    let mut client = ping(domains::PING_PONG, &["--count", "20"]);
    let report = client.json_line(STARTUP, "ping's report").unwrap();
    assert_eq!(report["echoed"], json!(20));
    assert_eq!(report["mismatches"], json!(0));
    assert_eq!(report["service"], json!(["pong 1", "pong 2", "pong 3"]));
    assert!(client.wait(STARTUP).unwrap().success());
    server.signal("TERM").unwrap();
    let summary = server.json_line(STARTUP, "pong's summary").unwrap();
    // 20 checked echoes plus the first, discovery-confirming round trip.
    assert_eq!(
        (&summary["echoed"], &summary["calls"]),
        (&json!(21), &json!(3)),
        "{summary}"
    );
    assert!(
        server.wait(STARTUP).unwrap().success(),
        "pong must exit 0 after SIGTERM"
    );
}

#[test]
fn sigint_ends_a_node_cleanly() {
    isolated();
    let mut server = pong(domains::SIGINT, &[]);
    server.signal("INT").unwrap();
    let summary = server.json_line(STARTUP, "pong's summary").unwrap();
    assert_eq!(
        (&summary["echoed"], &summary["calls"]),
        (&json!(0), &json!(0)),
        "{summary}"
    );
    assert!(server.wait(STARTUP).unwrap().success());
}

#[test]
fn namespaces_separate_two_robots_on_one_domain() {
    isolated();
    let _w0 = pong(domains::NAMESPACES, &["--ros-args", "-r", "__ns:=/w0"]);
    // A ping in /w1 finds nobody: its topics are rt/w1/..., pong's are rt/w0/...
    let mut stray = ping(
        domains::NAMESPACES,
        &["--timeout-s", "2", "--ros-args", "-r", "__ns:=/w1"],
    );
    let status = stray.wait(STARTUP).unwrap();
    assert_eq!(status.code(), Some(2), "ping in /w1 must time out");
    let mut same = ping(
        domains::NAMESPACES,
        &["--count", "5", "--ros-args", "-r", "__ns:=/w0"],
    );
    assert_eq!(
        same.json_line(STARTUP, "ping's report").unwrap()["echoed"],
        json!(5)
    );
    assert!(same.wait(STARTUP).unwrap().success());
}

#[test]
fn different_domains_do_not_see_each_other() {
    isolated();
    let _server = pong(domains::DOMAINS_APART, &[]);
    let mut other = ping(domains::DOMAINS_APART + 1, &["--timeout-s", "2"]);
    assert_eq!(other.wait(STARTUP).unwrap().code(), Some(2));
}

#[test]
fn discovery_off_finds_no_peer() {
    isolated();
    let _server = pong(domains::DISCOVERY_OFF, &["--discovery", "OFF"]);
    let mut client = ping(
        domains::DISCOVERY_OFF,
        &["--discovery", "OFF", "--timeout-s", "2"],
    );
    assert_eq!(
        client.wait(STARTUP).unwrap().code(),
        Some(2),
        "OFF must not discover the other process"
    );
}

#[test]
fn cyclone_service_mapping_works_between_our_processes() {
    isolated();
    let _server = pong(domains::CYCLONE_MAPPING, &["--service-mapping", "cyclone"]);
    let mut client = ping(
        domains::CYCLONE_MAPPING,
        &["--count", "2", "--service-mapping", "cyclone"],
    );
    let report = client.json_line(STARTUP, "ping's report").unwrap();
    assert_eq!(report["service"], json!(["pong 1", "pong 2", "pong 3"]));
    assert!(client.wait(STARTUP).unwrap().success());
}

#[test]
fn environment_domain_id_is_honoured() {
    isolated();
    let _server = pong(domains::ENV_DOMAIN, &[]);
    let d = (domains::ENV_DOMAIN).to_string();
    let mut client = Proc::spawn(
        "ping",
        &example("ping"),
        &args(&["--count", "1"]),
        &[("ROS_DOMAIN_ID", &d)],
    )
    .unwrap();
    assert_eq!(
        client.json_line(STARTUP, "ping's report").unwrap()["domain_id"],
        json!(domains::ENV_DOMAIN)
    );
    assert!(client.wait(STARTUP).unwrap().success());
}
