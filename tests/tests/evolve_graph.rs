//! MODEL.md §9 over the ROS 2 graph: `evolver_node evolve --backend graph` with two worker
//! pairs (`/w0`, `/w1`) writes the same generations.csv, byte for byte, as the in-process run
//! (population 10, 3 generations, T-maze): the graph only changes where runs are made. A pair
//! that never becomes reachable is left out with a warning, and the others make every run;
//! with none reachable the evolver stops with each pair's reason. With children stopped at
//! the population's worst fitness (the cutoff, which the pairs' simulators apply), the
//! graph stops the same evaluations at the same robot steps as in process.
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

/// The cutoff over the graph (`evolver::cutoff`, applied by each pair's arena_sim at the
/// step the in-process runner stops at): a phototaxis run whose small population has a good
/// worst member soon (15 of 34 evaluations stopped in process) writes the generations.csv of
/// the in-process run with the cutoff and of the one without, byte for byte, and reports the
/// same evaluations stopped and the same robot steps as in process.
#[test]
fn a_graph_evolution_stops_children_where_the_in_process_one_does() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let d = DOMAIN.to_string();
    let mut nodes = Vec::new();
    for ns in ["/w2", "/w3"] {
        nodes.push(pair(DOMAIN, ns, &["--topics", "frame"], &["--topics", "frame"]).unwrap());
    }
    let dir = std::env::temp_dir().join(format!("graph-evolve-cut-{}", std::process::id()));
    let run = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = vec![
            "evolve",
            "--task",
            "phototaxis",
            "--synapse",
            "constant",
            "--population",
            "4",
            "--generations",
            "15",
            "--seed",
            "1",
        ];
        let o = out.display().to_string();
        args.extend(["--out", o.as_str()]);
        args.extend(extra);
        let done = Command::new(bin("evolver_node"))
            .args(&args)
            .env("NO_COLOR", "1")
            .output()
            .expect("run evolver_node");
        let stderr = String::from_utf8_lossy(&done.stderr).into_owned();
        assert!(
            done.status.success(),
            "evolver_node {args:?} failed: {stderr}"
        );
        let counts = stderr
            .lines()
            .find(|l| l.contains("of them stopped"))
            .unwrap_or_else(|| panic!("no counts in {stderr}"))
            .to_owned();
        (
            std::fs::read_to_string(out.join("generations.csv")).unwrap(),
            counts,
        )
    };
    let (local, local_counts) = run("local", &[]);
    let (full, full_counts) = run("full", &["--full-evaluations"]);
    let graph_args = [
        "--backend",
        "graph",
        "--workers",
        "/w2,/w3",
        "--domain-id",
        &d,
    ];
    let (graph, graph_counts) = run("graph", &graph_args);
    assert_eq!(local.lines().count(), 17, "header + generations 0..=15");
    assert_eq!(full, local, "the cutoff changes no generation in process");
    assert_eq!(graph, local, "over the graph with the cutoff");
    assert_eq!(
        graph_counts, local_counts,
        "the same evaluations stopped, the same steps"
    );
    assert!(
        local_counts.contains(", 15 of them stopped") && !full_counts.contains(" 15 of them"),
        "{local_counts} / {full_counts}"
    );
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
