//! `evolver_node replicate` as many processes filling one study folder: two processes
//! started together on an empty folder share the plan (each run made by exactly one of them,
//! the manifest written once), a process stopped by SIGINT mid-way leaves no partial or
//! claimed run and the same command finishes the study, and both studies equal one made by a
//! single process, file for file (wall times aside).
//!
//! No DDS: plain processes and files.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use graph_tests::graph::bin;

/// A small study: 2 cells × 3 repeats of phototaxis, about a second a run in release.
const STUDY: &[&str] = &[
    "replicate",
    "--tasks",
    "phototaxis",
    "--synapses",
    "unipolar,constant",
    "--repeats",
    "3",
    "--population",
    "6",
    "--phototaxis-generations",
    "12",
    "--seed",
    "3",
];

fn command(out: &Path, extra: &[&str]) -> Command {
    let exe = bin("evolver_node").unwrap_or_else(|e| panic!("{e}"));
    let mut cmd = Command::new(exe);
    cmd.args(STUDY)
        .arg("--out")
        .arg(out)
        .args(extra)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    cmd
}

/// A child killed (SIGKILL) when the test ends early.
struct Guard(Child);

impl Drop for Guard {
    fn drop(&mut self) {
        if let Ok(None) = self.0.try_wait() {
            let _ = self.0.kill();
            let _ = self.0.wait();
        }
    }
}

fn finish(guard: Guard) -> (bool, String) {
    let mut guard = guard;
    let stderr = guard.0.stderr.take();
    let mut text = String::new();
    if let Some(mut s) = stderr {
        use std::io::Read;
        let _ = s.read_to_string(&mut text);
    }
    let status = guard.0.wait().expect("wait for evolver_node");
    (status.success(), text)
}

fn run_to_end(out: &Path, extra: &[&str]) -> String {
    let (ok, stderr) = finish(Guard(command(out, extra).spawn().expect("spawn")));
    assert!(ok, "replicate into {} failed: {stderr}", out.display());
    stderr
}

/// Every file of every run folder, by relative path, with the wall-time fields of
/// `timing.json` (`wall_seconds`, `steps_per_second`) blanked.
fn run_files(out: &Path) -> BTreeMap<String, String> {
    let mut files = BTreeMap::new();
    for run in std::fs::read_dir(out.join("runs")).unwrap() {
        let run = run.unwrap().path();
        assert!(run.is_dir(), "only run folders in runs/: {}", run.display());
        for f in std::fs::read_dir(&run).unwrap() {
            let f = f.unwrap().path();
            let mut text = std::fs::read_to_string(&f).unwrap();
            if f.ends_with("timing.json") {
                let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
                assert!(v["wall_seconds"].as_f64().is_some(), "{text}");
                v["wall_seconds"] = serde_json::Value::Null;
                v["steps_per_second"] = serde_json::Value::Null;
                text = v.to_string();
            }
            files.insert(f.strip_prefix(out).unwrap().display().to_string(), text);
        }
    }
    files
}

/// The runs a process's log says it made (`… done, … running, ETA … s: <name> …`).
fn made(stderr: &str) -> Vec<String> {
    stderr
        .lines()
        .filter_map(|l| l.split_once(" s: ").map(|(_, rest)| rest))
        .filter_map(|rest| rest.split_whitespace().next().map(str::to_owned))
        .collect()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("replicate-shards-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn processes_share_a_study_and_a_stopped_one_is_finished_by_the_same_command() {
    let (reference, shared, stopped) = (scratch("ref"), scratch("shared"), scratch("stopped"));
    run_to_end(&reference, &["--jobs", "2"]);
    let expected = run_files(&reference);
    assert_eq!(expected.len(), 6 * 5, "6 runs of 5 files");

    // Two processes on one empty folder at once, one thread each.
    let a = Guard(command(&shared, &["--jobs", "1"]).spawn().expect("spawn"));
    let b = Guard(command(&shared, &["--jobs", "1"]).spawn().expect("spawn"));
    let ((ok_a, log_a), (ok_b, log_b)) = (finish(a), finish(b));
    assert!(ok_a && ok_b, "a: {log_a}\nb: {log_b}");
    let (mut made_a, made_b) = (made(&log_a), made(&log_b));
    assert!(
        made_a.iter().all(|r| !made_b.contains(r)),
        "a run made twice: {made_a:?} {made_b:?}"
    );
    made_a.extend(made_b);
    made_a.sort();
    let names: Vec<String> = expected
        .keys()
        .filter_map(|k| k.strip_prefix("runs/")?.strip_suffix("/summary.json"))
        .map(str::to_owned)
        .collect();
    assert_eq!(made_a, names, "every run made exactly once");
    assert_eq!(run_files(&shared), expected);

    // SIGINT once the first run is in place.
    let child = Guard(command(&stopped, &["--jobs", "2"]).spawn().expect("spawn"));
    let runs = stopped.join("runs");
    let deadline = Instant::now() + Duration::from_secs(300);
    let complete = || {
        std::fs::read_dir(&runs).map_or(0, |d| {
            d.filter_map(Result::ok)
                .filter(|e| e.path().join("summary.json").exists())
                .count()
        })
    };
    while complete() == 0 {
        assert!(Instant::now() < deadline, "no run finished in 300 s");
        std::thread::sleep(Duration::from_millis(20));
    }
    let status = Command::new("kill")
        .args(["-INT", &child.0.id().to_string()])
        .status()
        .expect("kill");
    assert!(status.success());
    let (ok, log) = finish(child);
    assert!(!ok, "a stopped replicate exits with an error: {log}");
    assert!(log.contains("stopped by SIGINT"), "{log}");
    let left = complete();
    assert!(left < 6, "SIGINT came after the end: {log}");
    for e in std::fs::read_dir(&runs).unwrap().filter_map(Result::ok) {
        let name = e.file_name().to_string_lossy().into_owned();
        assert!(
            e.path().join("summary.json").exists(),
            "left behind after SIGINT: {name}"
        );
    }
    let log = run_to_end(&stopped, &["--jobs", "2"]);
    assert!(
        log.contains(&format!("{left} of them complete")),
        "the resume keeps the {left} complete runs: {log}"
    );
    assert_eq!(run_files(&stopped), expected);
    for dir in [reference, shared, stopped] {
        let _ = std::fs::remove_dir_all(dir);
    }
}
