//! MODEL.md §9 over a graph that loses a worker: during `evolver_node evolve --backend graph`
//! the controller is killed (SIGKILL) in the middle of a lock-step trial and a new one is
//! started in its namespace (as a supervisor would). The evolver notices the stalled run
//! (`--stall-s`), waits for the pair to be reachable again and makes that run again from the
//! start (same genome, same seed): generations.csv equals the undisturbed in-process run's,
//! byte for byte, and the sim saw the abandoned trial (a trial that started and never ended).
//!
//! Real processes inside a loopback-only namespace; needs the workspace binaries built.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use graph_tests::graph::{bin as built, controller, graph_args, node, strings};
use graph_tests::{domains, require_loopback_netns, Proc};

const DOMAIN: u16 = domains::KILLED;
const NS: &str = "/w0";

fn bin(name: &str) -> PathBuf {
    built(name).unwrap_or_else(|e| panic!("{e}"))
}

fn evolve_args(out: &Path) -> Vec<String> {
    let o = out.display().to_string();
    strings(&[
        "evolve",
        "--task",
        "tmaze",
        "--synapse",
        "unipolar",
        "--population",
        "6",
        "--generations",
        "2",
        "--seed",
        "9",
        "--out",
        &o,
    ])
}

#[test]
fn a_controller_killed_mid_trial_is_replaced_and_the_evolution_is_unchanged() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let mut sim_args = strings(&["--topics", "frame"]);
    sim_args.extend(graph_args(DOMAIN, NS));
    let sim = node("arena_sim_node", &sim_args).unwrap();
    let ctl = controller(DOMAIN, NS, &["--topics", "frame"]).unwrap();
    let dir = std::env::temp_dir().join(format!("graph-killed-{}", std::process::id()));
    let (local, graph) = (dir.join("local"), dir.join("graph"));

    let status = Command::new(bin("evolver_node"))
        .args(evolve_args(&local))
        .status()
        .expect("run evolver_node");
    assert!(status.success(), "in-process evolve failed");

    let mut args = evolve_args(&graph);
    args.extend(strings(&[
        "--backend",
        "graph",
        "--workers",
        NS,
        "--domain-id",
        &DOMAIN.to_string(),
        "--stall-s",
        "2",
    ]));
    let mut evolver = Proc::spawn("evolver_node", &bin("evolver_node"), &args, &[]).unwrap();

    // Kill the controller 20 ms into the 4th trial (a lock-step T-maze run is hundreds of
    // steps: far longer than that), then start a fresh one in the same namespace.
    let (mut started, mut ended) = (BTreeSet::new(), BTreeSet::new());
    let mut note = |line: &serde_json::Value| {
        if let Some(id) = line.get("trial_start").and_then(|s| s["trial_id"].as_u64()) {
            started.insert(id);
        }
        if let Some(id) = line.get("trial_end").and_then(|s| s["trial_id"].as_u64()) {
            ended.insert(id);
        }
    };
    let mut starts = 0;
    while starts < 4 {
        let line = sim
            .json_line(Duration::from_secs(60), "the sim's trial lines")
            .unwrap();
        starts += usize::from(line.get("trial_start").is_some());
        note(&line);
    }
    std::thread::sleep(Duration::from_millis(20));
    drop(ctl);
    let _ctl = controller(DOMAIN, NS, &["--topics", "frame"]).unwrap();

    let exit = evolver.wait(Duration::from_secs(600)).unwrap();
    assert!(exit.success(), "graph evolve failed: {exit}");
    let a = std::fs::read(local.join("generations.csv")).unwrap();
    let b = std::fs::read(graph.join("generations.csv")).unwrap();
    assert_eq!(String::from_utf8_lossy(&b), String::from_utf8_lossy(&a));

    // Every trial_start/trial_end the sim printed: some trial started and never ended.
    while let Ok(line) = sim.json_line(Duration::from_millis(500), "the sim's remaining lines") {
        note(&line);
    }
    let abandoned: Vec<_> = started.difference(&ended).collect();
    assert!(
        !abandoned.is_empty(),
        "the kill did not land mid-trial: every started trial ended"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
