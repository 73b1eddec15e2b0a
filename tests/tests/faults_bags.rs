//! Bags under a freeze (issue 32): the process that records a trial from the graph stopped
//! (SIGSTOP) mid-way and continued (SIGCONT) after long enough for rustdds 0.15.1 to end its
//! participant's loops (`graph_runtime::GraphNode::participant_lost`). It builds a new
//! participant and a new tap, as the nodes and the evolution's workers rebuild theirs
//! (docs/model-notes/graph.md, "Faults"), and the recording still holds the in-process bag's
//! messages.
//!
//! Real processes inside a loopback-only namespace (the freeze injector refuses to run
//! elsewhere); needs the workspace binaries built.

use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::Duration;

use graph_tests::bags::messages;
use graph_tests::faults::Freeze;
use graph_tests::graph::{bin as built, evolver, pair, strings, trial_starts};
use graph_tests::{domains, require_loopback_netns, watchdog, Proc};

fn bin(name: &str) -> PathBuf {
    built(name).unwrap_or_else(|e| panic!("{e}"))
}

/// `evolver_node args…` with stderr into `log`, as a guarded process.
fn spawn_logged(args: &[&str], log: &Path) -> Proc {
    let file = std::fs::File::create(log).unwrap();
    Proc::spawn_with_stderr(
        "evolver_node",
        &bin("evolver_node"),
        &strings(args),
        &[],
        Stdio::from(file),
    )
    .unwrap()
}

#[test]
fn a_recording_whose_recorder_is_frozen_still_holds_the_in_process_bag() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let domain = domains::FAULTS_RECORD;
    let trial = graph_tests::bags::shipped_evaluation("record");
    let dir = std::env::temp_dir().join(format!("graph-faults-record-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (local, graph) = (dir.join("local"), dir.join("graph"));
    let mut args: Vec<&str> = trial.iter().map(String::as_str).collect();
    args.push(local.to_str().unwrap());
    evolver(&args);

    let (sim, _ctl) = pair(domain, "/rec", &["--topics", "all"], &["--topics", "all"]).unwrap();
    let d = domain.to_string();
    let mut args: Vec<&str> = trial.iter().map(String::as_str).collect();
    args.push(graph.to_str().unwrap());
    args.extend(["--backend", "graph", "--workers", "/rec", "--domain-id", &d]);
    let log_path = dir.join("recorder.log");
    let mut recorder = spawn_logged(&args, &log_path);
    // The recorder frozen 2 s in the second run (of six), 200 ms after its start.
    trial_starts(&sim, 2, Duration::from_secs(120)).unwrap();
    std::thread::sleep(Duration::from_millis(200));
    Freeze::start(recorder.pid(), 2.0)
        .unwrap()
        .wait(2.0)
        .unwrap();
    // As long as the binary's watchdog allows (GRAPH_TESTS_LIMIT_S), no fixed limit of its own:
    // at load 25–40 on 2 cores this recording ran past 600 s while still progressing; a hang
    // is the watchdog's to diagnose (every thread's backtrace).
    let exit = recorder.wait(watchdog::limit()).unwrap();
    let log = std::fs::read_to_string(&log_path).unwrap();
    assert!(exit.success(), "the recording failed: {exit}\n{log}");
    assert!(
        log.contains("the evolver's DDS participant stopped"),
        "the freeze did not stop the recorder's participant, or it was not replaced:\n{log}"
    );

    let (a, b) = (messages(&local), messages(&graph));
    assert_eq!(b.len(), a.len(), "as many messages from the graph");
    if let Some(k) = (0..a.len()).find(|&k| a[k] != b[k]) {
        panic!(
            "message {k} differs: in process {} at {} ns, from the graph {} at {} ns",
            a[k].0, a[k].1, b[k].0, b[k].1
        );
    }
    let runs =
        |bag: &Path| snn_bag::BagReader::open(bag).unwrap().metadata().unwrap()["runs"].clone();
    assert_eq!(runs(&graph), runs(&local), "the same runs metadata");
    let replay = evolver(&["replay", graph.to_str().unwrap(), "--check"]);
    assert!(replay.contains("identical"), "replay --check: {replay}");
    let _ = std::fs::remove_dir_all(&dir);
}
