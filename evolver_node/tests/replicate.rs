//! End-to-end test of `evolver_node replicate` checkpointing (MODEL.md §9 design, §10
//! determinism): a replication killed mid-run and started again with the same command ends
//! with exactly the files of an undisturbed one; a different config is refused.

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_evolver_node");
const TIMEOUT: Duration = Duration::from_secs(900);
const ARGS: [&str; 10] = [
    "replicate",
    "--quick",
    "--repeats",
    "2",
    "--population",
    "6",
    "--phototaxis-generations",
    "6",
    "--tmaze-generations",
    "3",
];

fn command(out: &Path) -> Command {
    let mut c = Command::new(BIN);
    c.args(ARGS)
        .args(["--jobs", "2", "--seed", "5", "--out"])
        .arg(out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

fn finish(mut child: std::process::Child) -> Output {
    let start = Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if start.elapsed() > TIMEOUT {
            child.kill().ok();
            panic!("replicate did not finish within {TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

fn complete_runs(out: &Path) -> usize {
    std::fs::read_dir(out.join("runs"))
        .map(|d| {
            d.filter_map(Result::ok)
                .filter(|e| e.path().join("summary.json").exists())
                .count()
        })
        .unwrap_or(0)
}

/// Every file of every run except timing.json (wall time), as (relative path, bytes).
fn run_files(out: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    let mut dirs: Vec<_> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    dirs.sort();
    for dir in dirs {
        let mut names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        for name in names.into_iter().filter(|n| n != "timing.json") {
            let rel = format!(
                "{}/{}",
                dir.file_name().unwrap().to_string_lossy(),
                name.to_string_lossy()
            );
            files.push((rel, std::fs::read(dir.join(&name)).unwrap()));
        }
    }
    files
}

#[test]
fn killed_replication_resumes_to_identical_results() {
    let tmp = tempfile::tempdir().unwrap();
    let (calm, killed) = (tmp.path().join("calm"), tmp.path().join("killed"));
    let undisturbed = finish(command(&calm).spawn().unwrap());
    assert!(
        undisturbed.status.success(),
        "{}",
        String::from_utf8_lossy(&undisturbed.stderr)
    );
    assert_eq!(complete_runs(&calm), 12, "2 repeats x 3 synapses x 2 tasks");

    // Kill (SIGKILL: no clean-up possible) once the first run is complete.
    let mut child = command(&killed).spawn().unwrap();
    let start = Instant::now();
    while complete_runs(&killed) == 0 && child.try_wait().unwrap().is_none() {
        assert!(start.elapsed() < TIMEOUT, "no run completed");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().ok();
    child.wait().unwrap();
    let before = complete_runs(&killed);
    assert!(before >= 1);
    // A kill between a run's rename into place and the release of its claim leaves the
    // claim on a complete run; make that instant happen on every run of this test: the
    // resume removes it (its holder, a process of this host, is gone).
    let first_complete = std::fs::read_dir(killed.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.join("summary.json").exists())
        .unwrap();
    let left_claim = first_complete.with_extension("claim");
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap();
    std::fs::write(
        &left_claim,
        format!(
            "{{\"host\":\"{}\",\"pid\":4194311,\"token\":\"t\",\"claimed_unix\":0}}\n",
            host.trim()
        ),
    )
    .unwrap();

    let resumed = finish(command(&killed).spawn().unwrap());
    let log = String::from_utf8_lossy(&resumed.stderr);
    assert!(resumed.status.success(), "{log}");
    assert!(log.contains(&format!("{before} of them complete")), "{log}");
    assert!(log.contains("removed the claim"), "{log}");
    assert!(!left_claim.exists());
    assert_eq!(run_files(&calm), run_files(&killed));
    assert_eq!(
        std::fs::read(calm.join("replication.json")).unwrap(),
        std::fs::read(killed.join("replication.json")).unwrap()
    );

    // The report of the resumed replication is written and names the tables.
    let report = Command::new(BIN)
        .arg("report")
        .arg(&killed)
        .output()
        .unwrap();
    assert!(
        report.status.success(),
        "{}",
        String::from_utf8_lossy(&report.stderr)
    );
    let md = std::fs::read_to_string(killed.join("REPORT.md")).unwrap();
    for heading in [
        "## Headline",
        "## Table 1",
        "## Table 2",
        "## Table 3",
        "## Table 4",
        "## Generation 0",
        "## How phase 2 was solved",
    ] {
        assert!(md.contains(heading), "{heading} missing");
    }
    assert!(killed.join("figures/fig9_tmaze_paths.png").exists());

    // The analyses re-ran what the replication made: each T-maze repeat's best controller,
    // and generation 0 (6 random networks) of each phototaxis repeat, per synapse type.
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(killed.join("summary.json")).unwrap()).unwrap();
    for synapse in ["unipolar", "bipolar", "constant"] {
        let routes = &summary["tmaze_routes"][synapse];
        assert_eq!(routes["controllers"], 2, "{summary}");
        let runs: u64 = ["no_r1", "direct", "via_r1", "back_to_r1", "neither"]
            .iter()
            .map(|k| routes[k].as_u64().unwrap())
            .sum();
        assert_eq!(Some(runs), routes["runs"].as_u64());
        assert!(runs >= 2);
        let gen0 = &summary["phototaxis_gen0"][synapse];
        assert_eq!(
            (gen0["repeats"].as_u64(), gen0["networks"].as_u64()),
            (Some(2), Some(12))
        );
        let steps = |group: &str| -> u64 {
            gen0[group]
                .as_object()
                .unwrap()
                .values()
                .map(|v| v.as_u64().unwrap())
                .sum()
        };
        // 12 networks: a solver takes under 8000 steps, the others exactly 8000.
        let others = 12 - gen0["solvers"].as_u64().unwrap();
        assert_eq!(steps("other_steps"), others * 8000);
        assert!(steps("solver_steps") < gen0["solvers"].as_u64().unwrap() * 8000 + 1);
        for reading in ["stop", "keep_previous"] {
            let still = gen0["solvers_still_solving"][reading].as_u64().unwrap();
            assert!(still <= gen0["solvers"].as_u64().unwrap());
            assert!(still <= gen0["solving_under"][reading].as_u64().unwrap());
        }
    }

    // Another config into the same directory is refused.
    let other = Command::new(BIN)
        .args(ARGS)
        .args(["--seed", "6", "--out"])
        .arg(&killed)
        .output()
        .unwrap();
    assert!(!other.status.success());
    assert!(String::from_utf8_lossy(&other.stderr).contains("different config"));
}
