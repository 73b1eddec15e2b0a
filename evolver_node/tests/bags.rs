//! Bags made by the `evolver_node` binary with real processes (INTERFACES.md "Bags"):
//! `evolve --record improvements` writes replayable bags (§10: a re-run is the same trial);
//! SIGINT / SIGTERM during `record` finish a valid bag marked incomplete and the
//! process exits on its own; SIGKILL leaves the bag being written under `.partial` and
//! earlier bags byte for byte intact; the bag shipped in `bags/` replays identically.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use evolver_record::replay::{check, Outcome, RecordedEvaluation};

const BIN: &str = env!("CARGO_BIN_EXE_evolver_node");
const TIMEOUT: Duration = Duration::from_secs(600);

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("crate sits in the workspace")
        .to_path_buf()
}

/// The genome shipped in `bags/`: as individual 324 of experiment seed 1 its run 0 reaches R1,
/// so the T-maze evaluation has 6 runs (24 430 robot steps): long enough to be signalled
/// while it records.
fn long_genome() -> PathBuf {
    workspace().join(graph_tests::bags::SHIPPED_GENOME)
}

fn spawn(args: &[&str]) -> Child {
    Command::new(BIN)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start evolver_node")
}

/// Waits for `child` (killed and failing the test after [`TIMEOUT`]).
fn finish(mut child: Child) -> Output {
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > TIMEOUT {
            child.kill().ok();
            panic!("evolver_node did not finish within {TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

/// Waits until `path` exists (the recorder created its `.partial` folder), then a little more.
fn wait_for(path: &Path, child: &mut Child) {
    let start = Instant::now();
    while !path.exists() {
        assert!(
            child.try_wait().expect("wait").is_none(),
            "evolver_node ended before {} appeared",
            path.display()
        );
        assert!(
            start.elapsed() < TIMEOUT,
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    std::thread::sleep(Duration::from_millis(300));
}

fn signal(child: &Child, name: &str) {
    let status = Command::new("kill")
        .args(["-s", name, &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success(), "kill -s {name} failed");
}

fn record_shipped(dir: &Path) -> Child {
    let mut args = graph_tests::bags::shipped_evaluation("record");
    args.push(dir.to_string_lossy().into_owned());
    spawn(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

fn partial(dir: &Path) -> PathBuf {
    dir.with_file_name(format!(
        "{}.partial",
        dir.file_name().unwrap().to_string_lossy()
    ))
}

fn assert_identical(dir: &Path) -> RecordedEvaluation {
    let bag = RecordedEvaluation::load(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let outcome = check(&bag).unwrap();
    assert!(
        matches!(outcome, Outcome::Identical { compared } if compared == bag.messages.len()),
        "{}: {outcome}",
        dir.display()
    );
    bag
}

/// SIGINT and SIGTERM while `record` writes: the process ends by itself (exit code 1,
/// the error names the signal), the bag has its final name, no `.partial`, reads back with
/// `complete = false` and `stopped_by`, holds fewer messages than the whole evaluation, and
/// its prefix equals the re-run message for message.
#[test]
fn sigint_and_sigterm_finish_the_bag_marked_incomplete() {
    let tmp = tempfile::tempdir().unwrap();
    for sig in ["INT", "TERM"] {
        let dir = tmp.path().join(format!("stopped_{sig}"));
        let mut child = record_shipped(&dir);
        wait_for(&partial(&dir), &mut child);
        signal(&child, sig);
        let out = finish(child);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "SIG{sig}: {stderr}");
        assert!(
            stderr.contains(&format!("stopped by SIG{sig}"))
                && stderr.contains("marked incomplete"),
            "{stderr}"
        );
        assert!(dir.join("metadata.yaml").is_file() && !partial(&dir).exists());
        let meta = snn_bag::BagReader::open(&dir).unwrap().metadata().unwrap();
        assert_eq!(
            (
                meta["trial"]["complete"].as_str(),
                meta["trial"]["stopped_by"].as_str()
            ),
            ("false", format!("SIG{sig}").as_str())
        );
        let bag = assert_identical(&dir);
        assert!(!bag.complete);
        // 6 runs of the whole evaluation hold ≈ 14 messages × 25 000 steps.
        assert!(
            !bag.messages.is_empty() && bag.messages.len() < 14 * 25_000,
            "{} messages",
            bag.messages.len()
        );
    }
}

/// `evolve --record improvements` (population 4, 2 generations) writes one bag per new
/// best-so-far, generation 0's first, each replaying identically (§10). Then a `trial
/// --record` into the same folder is SIGKILLed: its bag stays `.partial` without a final
/// folder, and the earlier bags are byte for byte what they were.
#[test]
fn evolve_records_improvements_and_sigkill_spares_finished_bags() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("evo");
    let args = [
        "evolve",
        "--task",
        "tmaze",
        "--synapse",
        "unipolar",
        "--population",
        "4",
        "--generations",
        "2",
        "--seed",
        "11",
    ];
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--record", "improvements", "--out", out.to_str().unwrap()]);
    let done = finish(spawn(&all));
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let bags_dir = out.join("bags");
    let mut bags: Vec<PathBuf> = std::fs::read_dir(&bags_dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    bags.sort();
    assert!(!bags.is_empty());
    assert!(
        bags[0]
            .file_name()
            .unwrap()
            .to_string_lossy()
            .starts_with("gen00000_ind"),
        "{bags:?}"
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let last = RecordedEvaluation::load(bags.last().unwrap()).unwrap();
    assert_eq!(
        last.fitness,
        summary["best"]["fitness"].as_f64().unwrap(),
        "the last improvement is the final best"
    );
    let before: Vec<Vec<u8>> = bags
        .iter()
        .map(|b| std::fs::read(mcap_of(b)).unwrap())
        .collect();
    for b in &bags {
        assert_identical(b);
    }

    let killed = bags_dir.join("killed");
    let mut child = record_shipped(&killed);
    wait_for(&partial(&killed), &mut child);
    child.kill().unwrap(); // SIGKILL
    let out = finish(child);
    assert!(!out.status.success());
    assert!(partial(&killed).is_dir() && !killed.exists());
    assert!(
        !partial(&killed).join("metadata.yaml").exists(),
        "an unfinished bag has no metadata.yaml"
    );
    for (b, bytes) in bags.iter().zip(&before) {
        assert_eq!(
            &std::fs::read(mcap_of(b)).unwrap(),
            bytes,
            "{} changed",
            b.display()
        );
        assert_identical(b);
    }
}

/// `--record all` makes one bag per evaluation (population 2 + 2 children of generation 1),
/// `--record best` one bag, of the final best; each says which individual it holds.
#[test]
fn evolve_records_all_evaluations_or_the_best() {
    let tmp = tempfile::tempdir().unwrap();
    for mode in ["all", "best"] {
        let out = tmp.path().join(mode);
        let args = [
            "evolve",
            "--task",
            "tmaze",
            "--synapse",
            "unipolar",
            "--population",
            "2",
            "--generations",
            "1",
            "--seed",
            "5",
            "--record",
            mode,
            "--out",
            out.to_str().unwrap(),
        ];
        let done = finish(spawn(&args));
        let stderr = String::from_utf8_lossy(&done.stderr);
        assert!(done.status.success(), "{stderr}");
        let mut names: Vec<String> = std::fs::read_dir(out.join("bags"))
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
        if mode == "all" {
            assert!(stderr.contains("warning: --record all"), "{stderr}");
            assert_eq!(names, ["ind000000", "ind000001", "ind000002", "ind000003"]);
        } else {
            assert_eq!(names, [format!("best_ind{}", summary["best"]["id"])]);
        }
        let meta = snn_bag::BagReader::open(out.join("bags").join(names.last().unwrap()))
            .unwrap()
            .metadata()
            .unwrap();
        assert_eq!(
            meta["trial"]["source"],
            format!("evolver_node evolve --record {mode} (in process, re-run)")
        );
    }
}

fn mcap_of(dir: &Path) -> PathBuf {
    dir.join(format!(
        "{}_0.mcap",
        dir.file_name().unwrap().to_string_lossy()
    ))
}

/// The shipped bag (bags/README.md): run 0 of a 6-run evaluation, reaching R1 then R2 (§7);
/// `replay --check` and `--drive` say identical.
#[test]
fn shipped_bag_replays_identically() {
    let dir = workspace().join("bags/tmaze_unipolar");
    let meta = snn_bag::BagReader::open(&dir).unwrap().metadata().unwrap();
    assert_eq!(
        (
            meta["runs"]["0.reached_r1"].as_str(),
            meta["runs"]["0.reached_goal"].as_str()
        ),
        ("true", "true")
    );
    assert_eq!(meta["trial"]["complete"], "true");
    // run 0 only is recorded (bags/README.md: size); the evaluation had 6 runs
    assert_eq!(
        (
            meta["trial"]["recorded_runs"].as_str(),
            meta["trial"]["runs"].as_str()
        ),
        ("1", "6")
    );
    let out = Command::new(BIN)
        .args(["replay", dir.to_str().unwrap(), "--check", "--drive"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("check: identical") && stdout.contains("drive: identical"),
        "{stdout}"
    );
}

/// Runs `evolver_node ARGS` to its end and gives (success, stdout + stderr).
fn run_bin(args: &[&str]) -> (bool, String, String) {
    let out = finish(spawn(args));
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Bags under a reading (issue 9): `record --reading R DIR` records the evaluation
/// under R — a (low, low) reading, arena readings, retests that keep the network's state —
/// writes R into the bag's trial metadata, prints the same JSON as the same
/// `trial` without a bag, and `replay --check --drive` of the bag runs under R and says
/// identical; `replay --reading` with another reading is refused. The shipped bag, which
/// names no reading, still replays under `spec` (and `--reading spec` is accepted for it).
#[test]
fn bags_record_and_replay_under_a_reading() {
    let tmp = tempfile::tempdir().unwrap();
    let genome = long_genome();
    let genome = genome.to_str().unwrap();
    let cases = [
        ("tmaze", "lowlow=keep", "324"),
        // run 0 reaches R1: five retests, each going on with the network's state
        ("tmaze", "ir=4cm,retests=kept-state", "324"),
        ("phototaxis", "noise=relative,bump=reverse-at-once", "3"),
    ];
    for (k, (task, reading, individual)) in cases.into_iter().enumerate() {
        let dir = tmp.path().join(format!("bag{k}"));
        let trial = [
            "trial",
            "--task",
            task,
            "--genome",
            genome,
            "--seed",
            "1",
            "--individual",
            individual,
            "--reading",
            reading,
        ];
        let (ok, plain, err) = run_bin(&trial);
        assert!(ok, "{reading}: {err}");
        let mut recorded = trial.to_vec();
        recorded[0] = "record";
        recorded.push(dir.to_str().unwrap());
        let (ok, json, err) = run_bin(&recorded);
        assert!(ok, "{reading}: {err}");
        assert_eq!(json, plain, "{reading}: recording changes nothing");
        let meta = snn_bag::BagReader::open(&dir).unwrap().metadata().unwrap();
        assert_eq!(meta["trial"]["reading"], reading);
        assert_eq!(meta["trial_header"]["reading"], reading);
        let bag = assert_identical(&dir);
        assert_eq!(bag.info.reading.to_string(), reading);
        let (ok, out, err) = run_bin(&["replay", dir.to_str().unwrap(), "--check", "--drive"]);
        assert!(ok, "{reading}: {out}{err}");
        assert!(
            out.contains("check: identical") && out.contains("drive: identical"),
            "{reading}: {out}"
        );
        let (ok, _, err) = run_bin(&["replay", dir.to_str().unwrap(), "--reading", "spec"]);
        assert!(!ok && err.contains(reading), "{reading}: {err}");
    }
    let shipped = workspace().join("bags/tmaze_unipolar");
    let meta = snn_bag::BagReader::open(&shipped)
        .unwrap()
        .metadata()
        .unwrap();
    assert!(!meta["trial"].contains_key("reading"), "an old bag");
    assert!(assert_identical(&shipped).info.reading.is_spec());
    let shipped = shipped.to_str().unwrap();
    let (ok, out, err) = run_bin(&["replay", shipped, "--reading", "spec", "--drive"]);
    assert!(ok && out.contains("drive: identical"), "{out}{err}");
    let (ok, _, err) = run_bin(&["replay", shipped, "--reading", "lowlow=keep"]);
    assert!(!ok && err.contains("lowlow=keep"), "{err}");
}
