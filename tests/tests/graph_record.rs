//! Issue 4, recording from the graph: `evolver_node record --backend graph DIR` (the
//! evolver subscribes to every topic of a lock-step worker pair, as `ros2 bag record` would)
//! writes a bag that holds the same messages — topic, log time and CDR bytes, in the same
//! order — as `evolver_node record DIR` in process, for the shipped T-maze genome's
//! whole evaluation (run 0 reaches R1 then R2, so five retests follow: six `start_trial`s).
//! The graph bag then replays identically (`replay --check --drive`).
//!
//! Real processes inside a loopback-only namespace; needs the workspace binaries built.

use std::path::Path;

use graph_tests::bags::messages;
use graph_tests::graph::{evolver, pair};
use graph_tests::{domains, require_loopback_netns};

const DOMAIN: u16 = domains::RECORD;

#[test]
fn a_graph_recorded_trial_holds_the_same_messages_as_the_in_process_recording() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let trial = graph_tests::bags::shipped_evaluation("record");
    let dir = std::env::temp_dir().join(format!("graph-record-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (local, graph) = (dir.join("local"), dir.join("graph"));

    let mut args: Vec<&str> = trial.iter().map(String::as_str).collect();
    args.push(local.to_str().unwrap());
    let local_json = evolver(&args);

    let _pair = pair(DOMAIN, "/rec", &["--topics", "all"], &["--topics", "all"]).unwrap();
    let d = DOMAIN.to_string();
    let mut args: Vec<&str> = trial.iter().map(String::as_str).collect();
    args.push(graph.to_str().unwrap());
    args.extend(["--backend", "graph", "--workers", "/rec", "--domain-id", &d]);
    let graph_json = evolver(&args);
    assert_eq!(
        graph_json, local_json,
        "the same evaluation (fitness, runs)"
    );

    let (a, b) = (messages(&local), messages(&graph));
    let on = |topic: &str| a.iter().filter(|m| m.0 == topic).count();
    assert_eq!(
        on("tf_static"),
        6,
        "the sensors' mounts at each run's start"
    );
    let sparse = on("tf_static") + on("arena_markers") + on("path");
    assert_eq!(on("arena_markers"), on("path"));
    assert_eq!(
        a.len(),
        12 * 24_430 + 4 * 6 + 3 * 24_430 + sparse,
        "six runs of 24 430 steps in all: 12 topics per observation but 4 on each final one, 3 per answer, and the live view's sparse ones"
    );
    assert_eq!(b.len(), a.len(), "as many messages from the graph");
    if let Some(k) = (0..a.len()).find(|&k| a[k] != b[k]) {
        panic!(
            "message {k} differs: in process {} at {} ns ({} bytes), from the graph {} at {} ns ({} bytes)",
            a[k].0, a[k].1, a[k].2.len(), b[k].0, b[k].1, b[k].2.len()
        );
    }

    // The trial's records (the `rosbag2` record holds metadata.yaml, whose topic and file
    // names differ by design).
    let meta = |bag: &Path| {
        let mut m = snn_bag::BagReader::open(bag).unwrap().metadata().unwrap();
        m.retain(|name, _| name == "trial" || name == "runs");
        let source = m.get_mut("trial").and_then(|t| t.remove("source"));
        (m, source.unwrap_or_default())
    };
    let ((ma, sa), (mb, sb)) = (meta(&local), meta(&graph));
    assert_eq!(mb, ma, "the same trial and runs metadata");
    assert!(
        sa.contains("in process") && sb.contains("from the graph"),
        "{sa} / {sb}"
    );
    let topics = snn_bag::BagReader::open(&graph).unwrap().topics();
    assert!(
        topics.iter().all(|t| t.name.starts_with("/rec/")),
        "recorded under the pair's namespace: {topics:?}"
    );

    let replay = evolver(&["replay", graph.to_str().unwrap(), "--check", "--drive"]);
    assert_eq!(
        replay.matches("identical").count(),
        2,
        "check and drive say identical: {replay}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `evolve --backend graph --record best` records the final best from the graph (a second
/// client of the first pair, between batches): the same generations.csv and the same bag,
/// message for message, as `evolve --record best` in process.
#[test]
fn evolve_over_the_graph_records_the_best_from_the_graph() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let dir = std::env::temp_dir().join(format!("graph-evolve-record-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (local, graph) = (dir.join("local"), dir.join("graph"));
    let evolve = |out: &Path, extra: &[&str]| {
        let o = out.to_str().unwrap().to_owned();
        let mut args = vec![
            "evolve",
            "--task",
            "tmaze",
            "--synapse",
            "bipolar",
            "--population",
            "10",
            "--generations",
            "3",
            "--seed",
            "8",
            "--record",
            "best",
            "--out",
            &o,
        ];
        args.extend(extra);
        evolver(&args);
    };
    evolve(&local, &[]);
    let _pair = pair(DOMAIN, "/rec2", &["--topics", "all"], &["--topics", "all"]).unwrap();
    let d = DOMAIN.to_string();
    evolve(
        &graph,
        &[
            "--backend",
            "graph",
            "--workers",
            "/rec2",
            "--domain-id",
            &d,
        ],
    );
    let csv = |out: &Path| std::fs::read_to_string(out.join("generations.csv")).unwrap();
    assert_eq!(csv(&graph), csv(&local));
    let bag = |out: &Path| {
        let bags: Vec<_> = std::fs::read_dir(out.join("bags"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        assert_eq!(bags.len(), 1, "one bag, of the best: {bags:?}");
        bags[0].clone()
    };
    let (a, b) = (bag(&local), bag(&graph));
    assert_eq!(a.file_name(), b.file_name(), "the same best individual");
    let (ma, mb) = (messages(&a), messages(&b));
    assert!(!ma.is_empty());
    assert!(
        ma == mb,
        "the graph's bag holds other messages than the in-process one"
    );
    let source =
        snn_bag::BagReader::open(&b).unwrap().metadata().unwrap()["trial"]["source"].clone();
    assert!(source.contains("from the graph, /rec2"), "{source}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Recording from a pair that publishes only the lock-step frame topics fails after one run,
/// naming the silent topics and the fix, and leaves no finished bag.
#[test]
fn recording_from_a_frame_only_pair_says_what_is_missing() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let _pair = pair(
        DOMAIN,
        "/rec3",
        &["--topics", "frame"],
        &["--topics", "frame"],
    )
    .unwrap();
    let dir = std::env::temp_dir().join(format!("graph-record-frame-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let bag = dir.join("bag");
    let d = DOMAIN.to_string();
    let exe = graph_tests::graph::bin("evolver_node").unwrap_or_else(|e| panic!("{e}"));
    let out = std::process::Command::new(exe)
        .args(graph_tests::bags::shipped_evaluation("record"))
        .arg(&bag)
        .args([
            "--backend",
            "graph",
            "--workers",
            "/rec3",
            "--domain-id",
            &d,
        ])
        .output()
        .expect("run evolver_node");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success(),
        "a recording without the sensor topics must fail"
    );
    assert!(
        stderr.contains("nothing was published on ps0, ps2, ps5")
            && stderr.contains("cmd_vel")
            && stderr.contains("--topics all")
            && !stderr.contains("making it again"),
        "{stderr}"
    );
    assert!(!bag.exists(), "no finished bag");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue 9, bags under a reading: under the 4 cm IR range with retests that keep the
/// network's state (run 0 reaches R1, so five retests skip set_genome), the graph recording
/// (the sim gets the reading with start_trial) holds the same messages and the same trial metadata,
/// `reading` included, as the in-process one, and replays identically under it.
#[test]
fn a_graph_recording_under_a_reading_equals_the_in_process_one() {
    if let Err(e) = require_loopback_netns() {
        panic!("{e}");
    }
    let reading = "ir=4cm,retests=kept-state";
    let mut trial = graph_tests::bags::shipped_evaluation("record");
    trial.extend(["--reading".to_string(), reading.to_string()]);
    let dir = std::env::temp_dir().join(format!("graph-record-reading-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (local, graph) = (dir.join("local"), dir.join("graph"));
    let mut args: Vec<&str> = trial.iter().map(String::as_str).collect();
    args.push(local.to_str().unwrap());
    let local_json = evolver(&args);

    let _pair = pair(DOMAIN, "/rdg", &["--topics", "all"], &["--topics", "all"]).unwrap();
    let d = DOMAIN.to_string();
    let mut args: Vec<&str> = trial.iter().map(String::as_str).collect();
    args.push(graph.to_str().unwrap());
    args.extend(["--backend", "graph", "--workers", "/rdg", "--domain-id", &d]);
    let graph_json = evolver(&args);
    assert_eq!(
        graph_json, local_json,
        "the same evaluation under {reading}"
    );
    let (a, b) = (messages(&local), messages(&graph));
    assert_eq!(b.len(), a.len(), "as many messages from the graph");
    if let Some(k) = (0..a.len()).find(|&k| a[k] != b[k]) {
        panic!(
            "message {k} differs: {} at {} ns / {} at {} ns",
            a[k].0, a[k].1, b[k].0, b[k].1
        );
    }
    let trial_meta = |bag: &Path| {
        let mut m = snn_bag::BagReader::open(bag).unwrap().metadata().unwrap();
        let mut t = m.remove("trial").unwrap();
        t.remove("source");
        t
    };
    let (ma, mb) = (trial_meta(&local), trial_meta(&graph));
    assert_eq!(ma.get("reading").map(String::as_str), Some(reading));
    assert_eq!(mb, ma, "the same trial metadata");
    let replay = evolver(&["replay", graph.to_str().unwrap(), "--check", "--drive"]);
    assert_eq!(
        replay.matches("identical").count(),
        2,
        "check and drive say identical: {replay}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
