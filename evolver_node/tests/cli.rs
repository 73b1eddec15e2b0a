//! End-to-end tests of the `evolver_node` binary (MODEL.md §9, §10): determinism of
//! `evolve` across runs and thread counts, and of `evaluate` (alias `trial`) with `--path`.

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_evolver_node");
const TIMEOUT: Duration = Duration::from_secs(600);

/// Runs the binary with a timeout (a hung child is killed and the test fails).
fn run(args: &[&str], threads: &str) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .env("RAYON_NUM_THREADS", threads)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start evolver_node");
    let start = Instant::now();
    loop {
        if child.try_wait().expect("wait").is_some() {
            return child.wait_with_output().expect("output");
        }
        if start.elapsed() > TIMEOUT {
            child.kill().ok();
            panic!("evolver_node {args:?} did not finish within {TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn evolve(out: &Path, threads: &str) -> Output {
    let out = out.to_str().unwrap();
    let args = [
        "evolve",
        "--task",
        "tmaze",
        "--synapse",
        "unipolar",
        "--population",
        "10",
        "--generations",
        "5",
        "--seed",
        "11",
        "--out",
        out,
    ];
    run(&args, threads)
}

/// The four files `evolve` writes into `a` and `b` are byte for byte the same.
fn assert_same_results(a: &Path, b: &Path) {
    for file in [
        "generations.csv",
        "best_genome.json",
        "population.json",
        "summary.json",
    ] {
        let (fa, fb) = (
            std::fs::read(a.join(file)).unwrap(),
            std::fs::read(b.join(file)).unwrap(),
        );
        assert_eq!(fa, fb, "{file} differs");
    }
}

/// §10: the same seed gives byte-identical results, with 1 or 2 evaluation threads.
#[test]
fn evolve_is_byte_identical_across_runs_and_thread_counts() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let ra = evolve(&a, "1");
    assert!(
        ra.status.success(),
        "{}",
        String::from_utf8_lossy(&ra.stderr)
    );
    let rb = evolve(&b, "2");
    assert!(
        rb.status.success(),
        "{}",
        String::from_utf8_lossy(&rb.stderr)
    );
    assert_same_results(&a, &b);
    let csv = std::fs::read_to_string(a.join("generations.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 6, "header + generations 0..=5");
    assert!(lines[0].starts_with("generation,best,mean,nodes_mean,connectivity_mean,mu_mean"));
    assert!(lines[6].starts_with("5,"));
    // A second run into the same, now non-empty, directory is refused without --force.
    let again = evolve(&a, "2");
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
}

/// `evolve --full-evaluations` writes the same files as the default, whose children's
/// evaluations stop at the population's worst fitness (evolver::cutoff). A phototaxis run
/// of four whose worst is soon a solver, so that children are cut.
#[test]
fn evolve_with_full_evaluations_writes_the_same_files() {
    let dir = tempfile::tempdir().unwrap();
    let (cut, full) = (dir.path().join("cut"), dir.path().join("full"));
    let args = |out: &Path| {
        let out = out.to_str().unwrap().to_owned();
        let fixed = "evolve --task phototaxis --synapse constant --population 4 --generations 40 --seed 3 --out";
        let mut args: Vec<String> = fixed.split(' ').map(str::to_owned).collect();
        args.push(out);
        args
    };
    let mut full_args = args(&full);
    full_args.push("--full-evaluations".into());
    let mut said = Vec::new();
    for args in [args(&cut), full_args] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let r = run(&args, "2");
        let stderr = String::from_utf8_lossy(&r.stderr).into_owned();
        assert!(r.status.success(), "{stderr}");
        let line = stderr
            .lines()
            .find(|l| l.contains("stopped at the population's worst"));
        said.push(line.expect("the evaluations line").to_owned());
    }
    let counts = |line: &str| -> Vec<u64> {
        let digits = line.split(|c: char| !c.is_ascii_digit());
        digits.filter_map(|w| w.parse().ok()).collect()
    };
    let (cut_counts, full_counts) = (counts(&said[0]), counts(&said[1]));
    // [evaluations, cut short, robot steps]: 4 + 2 · 40 evaluations both ways.
    assert_eq!(
        (cut_counts[0], full_counts[0], full_counts[1]),
        (84, 84, 0),
        "{said:?}"
    );
    assert!(
        cut_counts[1] > 0 && cut_counts[2] < full_counts[2],
        "{said:?}"
    );
    assert_same_results(&cut, &full);
}

/// §10: `evaluate` reruns bit-identically; `--path` writes one CSV row per robot step (the
/// old name `trial`, which the other tests here spell, is the same subcommand).
#[test]
fn evaluate_reruns_identically_and_writes_its_path() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("evo");
    let r = evolve(&out, "2");
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let genome = out.join("best_genome.json");
    let path = dir.path().join("path.csv");
    let args = [
        "evaluate",
        "--task",
        "tmaze",
        "--genome",
        genome.to_str().unwrap(),
        "--seed",
        "4",
        "--individual",
        "2",
        "--path",
        path.to_str().unwrap(),
    ];
    let first = run(&args, "1");
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let second = run(&args, "2");
    assert_eq!(first.stdout, second.stdout);
    let report: serde_json::Value = serde_json::from_slice(&first.stdout).unwrap();
    let steps = report["steps"].as_u64().unwrap();
    let runs = report["runs"].as_array().unwrap();
    assert!(runs.len() == 1 || runs.len() == 6);
    assert_eq!(
        runs.iter()
            .map(|r| r["steps"].as_u64().unwrap())
            .sum::<u64>(),
        steps
    );
    let csv = std::fs::read_to_string(&path).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("step,run,phase,x,y,heading,action"));
    assert_eq!(lines.count() as u64, steps);
    // `--wear` gives the same evaluation (on the device kernel) and the wear beside it.
    let worn = run(
        &[&args[..9], &["--wear", "--endurance", "1000"]].concat(),
        "1",
    );
    assert!(
        worn.status.success(),
        "{}",
        String::from_utf8_lossy(&worn.stderr)
    );
    let mut worn: serde_json::Value = serde_json::from_slice(&worn.stdout).unwrap();
    let wear = worn["wear"].take();
    worn.as_object_mut().unwrap().remove("wear");
    assert_eq!(worn, report);
    let per_synapse = wear["per_synapse"].as_array().unwrap();
    let total: u64 = per_synapse.iter().map(|c| c.as_u64().unwrap()).sum();
    assert_eq!(wear["total"].as_u64(), Some(total));
    assert_eq!(wear["endurance"].as_u64(), Some(1000));
    // `record --wear` writes a bag that carries the same wear (its `wear` record) and prints
    // the same JSON; `replay --check` re-counts it.
    let bag = dir.path().join("worn");
    let recorded = run(
        &[
            &["record"],
            &args[1..9],
            &["--wear", "--endurance", "1000", bag.to_str().unwrap()],
        ]
        .concat(),
        "1",
    );
    assert!(
        recorded.status.success(),
        "{}",
        String::from_utf8_lossy(&recorded.stderr)
    );
    let mut recorded: serde_json::Value = serde_json::from_slice(&recorded.stdout).unwrap();
    assert_eq!(recorded["wear"].take(), wear);
    let record = bag_wear_record(&bag);
    assert_eq!(record["total"], total.to_string());
    let replayed = run(&["replay", bag.to_str().unwrap(), "--check"], "1");
    let said = String::from_utf8_lossy(&replayed.stdout);
    assert!(
        replayed.status.success() && said.contains("check: identical"),
        "{said}{}",
        String::from_utf8_lossy(&replayed.stderr)
    );
    // The robustness instrument: level `off`, fresh seed 0, is the trial of individual
    // 2⁶³ (the report's first re-evaluation); a device level is another evaluation.
    let robust = run(
        &[
            &["robustness"],
            &args[1..7],
            &["--seeds", "2", "--levels", "off;stuck-hrs=1"],
        ]
        .concat(),
        "1",
    );
    assert!(
        robust.status.success(),
        "{}",
        String::from_utf8_lossy(&robust.stderr)
    );
    let csv = String::from_utf8(robust.stdout).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "level,k,device_seed,fitness,solved");
    assert_eq!(rows.len(), 5);
    let fresh = run(
        &[&args[..7], &["--individual", "9223372036854775808"]].concat(),
        "1",
    );
    let fresh: serde_json::Value = serde_json::from_slice(&fresh.stdout).unwrap();
    let fields: Vec<&str> = rows[1].split(',').collect();
    assert_eq!(fields[..3], ["\"off\"", "0", "0"]);
    assert_eq!(
        fields[3].parse::<f64>().unwrap(),
        fresh["fitness"].as_f64().unwrap()
    );
    // Under a device model each fresh evaluation draws its own devices: the seed of
    // individual 2⁶³ + k's evaluation (`evolver::seeds::device_seed`), not the study's.
    for (row, k) in [(rows[3], 0u64), (rows[4], 1)] {
        let drawn = evolver::seeds::device_seed(4, (1 << 63) + k, 0);
        assert!(
            row.starts_with(&format!("\"stuck-hrs=1\",{k},{drawn},")),
            "{row}"
        );
    }
    // A missing genome file is a clean error, not a panic.
    let bad = run(
        &[
            "trial",
            "--task",
            "tmaze",
            "--genome",
            "/nonexistent.json",
            "--seed",
            "1",
        ],
        "1",
    );
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("cannot read genome file"));
}

/// The `wear` metadata record of the bag `dir`.
fn bag_wear_record(dir: &Path) -> std::collections::BTreeMap<String, String> {
    let meta = snn_bag::BagReader::open(dir).unwrap().metadata().unwrap();
    meta.get(evolver::trial_record::WEAR)
        .expect("a bag recorded with --wear has a wear record")
        .clone()
}

/// `screen` goes on after an interruption: given the populations an earlier screen had
/// finished (`populations.partial.csv`), it scores only the rest and writes the same tables
/// as an uninterrupted screen; a resume with other settings is refused.
#[test]
fn an_interrupted_screen_goes_on_and_gives_the_same_tables() {
    let dir = tempfile::tempdir().unwrap();
    let (whole, resumed) = (dir.path().join("whole"), dir.path().join("resumed"));
    let screen = |out: &Path, population: &str| {
        run(
            &[
                "screen",
                "--repeats",
                "1",
                "--population",
                population,
                "--reading",
                "lowlow=stop",
                "--jobs",
                "2",
                "--out",
                out.to_str().unwrap(),
            ],
            "2",
        )
    };
    let r = screen(&whole, "3");
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(!whole.join("populations.partial.csv").exists());
    let populations = std::fs::read_to_string(whole.join("populations.csv")).unwrap();
    let lines: Vec<&str> = populations.lines().collect();
    assert_eq!(
        lines.len(),
        1 + 12,
        "spec and lowlow=stop on 6 cells: {populations}"
    );
    // An interrupted screen: five populations finished, the sixth line cut by the kill.
    std::fs::create_dir_all(&resumed).unwrap();
    let mut partial = lines[..6].join("\n");
    partial.push('\n');
    partial.push_str(&lines[6][..lines[6].len() / 2]);
    std::fs::write(resumed.join("populations.partial.csv"), partial).unwrap();
    std::fs::write(
        resumed.join("screen.progress.json"),
        r#"{"settings":{"population":3,"seed":1},"wall_seconds":1.5}"#,
    )
    .unwrap();
    let refused = screen(&resumed, "4");
    assert!(!refused.status.success());
    let why = String::from_utf8_lossy(&refused.stderr);
    assert!(why.contains("unfinished screen"), "{why}");
    let r = screen(&resumed, "3");
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let said = String::from_utf8_lossy(&r.stderr);
    assert!(said.contains("7 of 12 populations to score"), "{said}");
    for file in ["populations.csv", "screen.csv"] {
        assert_eq!(
            std::fs::read_to_string(resumed.join(file)).unwrap(),
            std::fs::read_to_string(whole.join(file)).unwrap(),
            "{file}"
        );
    }
}

/// Values outside their range are refused before anything starts, with the range in the
/// message: `--stall-s` and `--reachable-s` below 0.01 s (they were raised to it), a
/// negative `--delay` (it was refused only after the graph had started), and a manifest whose
/// task is neither phototaxis nor tmaze (it gave an empty plan).
#[test]
fn values_outside_their_range_are_refused_with_the_range() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let out = out.to_str().unwrap();
    let refused = |args: &[&str], expected: &str| {
        let o = run(args, "1");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} was accepted");
        assert!(err.contains(expected), "{args:?}: {err}");
    };
    let evolve = [
        "evolve",
        "--task",
        "tmaze",
        "--synapse",
        "unipolar",
        "--out",
        out,
    ];
    for option in ["--stall-s", "--reachable-s"] {
        let mut args = evolve.to_vec();
        args.extend([option, "0"]);
        refused(&args, "expected a finite number, 0.01 or more");
    }
    refused(
        &["replay", "bags/tmaze_unipolar", "--publish", "--delay=-1"],
        "expected a finite number, 0 or more",
    );
    let study = dir.path().join("study");
    std::fs::create_dir_all(&study).unwrap();
    let manifest = serde_json::json!({
        "version": 1, "tasks": ["maze"], "synapses": ["unipolar"], "repeats": 1, "seed": 1,
        "population": 4, "phototaxis_generations": 1, "tmaze_generations": 1,
        "node_rule": "text", "quick": true,
    });
    std::fs::write(study.join("replication.json"), manifest.to_string()).unwrap();
    refused(
        &["report", study.to_str().unwrap()],
        "`maze` is not a valid task: expected phototaxis or tmaze",
    );
}
