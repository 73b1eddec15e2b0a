//! MODEL.md §9 over the ROS 2 graph: `evolver_node evolve --backend graph` with two worker
//! pairs (`/w0`, `/w1`) writes the same generations.csv, byte for byte, as the in-process run
//! (population 10, 3 generations, T-maze): the graph only changes where runs are made. A pair
//! that never becomes reachable is left out with a warning, and the others make every run;
//! with none reachable the evolver stops with each pair's reason.
//!
//! Real processes inside a loopback-only namespace; needs the workspace binaries built.

use std::path::{Path, PathBuf};
use std::process::Command;

use graph_tests::graph::{assert_same_generations, bin as built, pair, SMALL_EVOLVE};
use graph_tests::{domains, require_loopback_netns};

const DOMAIN: u16 = domains::EVOLVE;

fn bin(name: &str) -> PathBuf {
    built(name).unwrap_or_else(|e| panic!("{e}"))
}

fn evolve(out: &Path, extra: &[&str]) {
    let mut args = SMALL_EVOLVE.to_vec();
    let o = out.display().to_string();
    args.extend(["--out", o.as_str()]);
    args.extend(extra);
    let status = Command::new(bin("evolver_node"))
        .args(&args)
        .status()
        .expect("run evolver_node");
    assert!(status.success(), "evolver_node {args:?} failed");
}

#[test]
fn graph_evolution_writes_the_same_generations_csv_as_in_process() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let d = DOMAIN.to_string();
    let mut nodes = Vec::new();
    for ns in ["/w0", "/w1"] {
        nodes.push(pair(DOMAIN, ns, &["--topics", "frame"], &["--topics", "frame"]).unwrap());
    }
    let dir = std::env::temp_dir().join(format!("graph-evolve-{}", std::process::id()));
    let (local, graph) = (dir.join("local"), dir.join("graph"));
    evolve(&local, &[]);
    evolve(
        &graph,
        &[
            "--backend",
            "graph",
            "--workers",
            "/w0,/w1",
            "--domain-id",
            &d,
        ],
    );
    assert_same_generations(&local, &graph);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--workers /w6,/w5` where only /w5 runs: /w6 is left out after `--reachable-s`, with a
/// warning naming it, and /w5 alone writes the in-process generations.csv. With no pair
/// reachable at all, the evolver fails and says so.
#[test]
fn a_worker_pair_that_is_never_reachable_is_left_out() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let d = DOMAIN.to_string();
    let _nodes = pair(
        DOMAIN,
        "/w5",
        &["--topics", "frame"],
        &["--topics", "frame"],
    )
    .unwrap();
    let dir = std::env::temp_dir().join(format!("graph-evolve-absent-{}", std::process::id()));
    let (local, graph) = (dir.join("local"), dir.join("graph"));
    evolve(&local, &[]);
    let graph_args = |out: &Path, workers: &str| {
        let mut args: Vec<String> = SMALL_EVOLVE.iter().map(|a| a.to_string()).collect();
        let extra = [
            "--backend",
            "graph",
            "--workers",
            workers,
            "--domain-id",
            &d,
        ];
        args.extend(extra.iter().map(|a| a.to_string()));
        args.extend(["--reachable-s".into(), "10".into(), "--out".into()]);
        args.push(out.display().to_string());
        args
    };
    let out = Command::new(bin("evolver_node"))
        .args(graph_args(&graph, "/w6,/w5"))
        .env("NO_COLOR", "1")
        .output()
        .expect("run evolver_node");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "evolve over /w6,/w5 failed: {stderr}");
    assert!(
        stderr.contains("worker pair not reachable") && stderr.contains("/w6"),
        "no warning about /w6: {stderr}"
    );
    assert_same_generations(&local, &graph);

    let none = Command::new(bin("evolver_node"))
        .args(graph_args(&dir.join("none"), "/w6"))
        .env("NO_COLOR", "1")
        .output()
        .expect("run evolver_node");
    let stderr = String::from_utf8_lossy(&none.stderr);
    assert!(
        !none.status.success(),
        "evolve with no reachable pair succeeded"
    );
    assert!(
        stderr.contains("no worker pair is reachable") && stderr.contains("/w6"),
        "unexpected error: {stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
