//! MODEL.md §9 over the ROS 2 graph: `evolver_node evolve --backend graph` with two worker
//! pairs (`/w0`, `/w1`) writes the same generations.csv, byte for byte, as the in-process run
//! (population 10, 3 generations, T-maze): the graph only changes where runs are made.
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
