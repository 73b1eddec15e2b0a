//! `evolver_node bag reindex` on bags of real, SIGKILLed recordings (`record` of the
//! shipped 6-run T-maze genome, 24 430 robot steps): killed once its header is on disk, and
//! at about 1 MB and 3.5 MB of MCAP, and a finished bag's file cut with a byte count (as
//! `head -c` does). Each comes back as a readable bag: `replay --check --drive` says
//! identical up to its last message, and the Python `rosbags` (folder and bare .mcap) and
//! `mcap` + `mcap_ros2` readers read the same messages (every one decoded) and the
//! `trial` record marked `complete = false`. A folder that is not a bag is refused, naming
//! it, in one line. Needs `.venv` from `scripts/python-env.sh`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_evolver_node");
const TIMEOUT: Duration = Duration::from_secs(300);

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("crate sits in the workspace")
        .to_path_buf()
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("evolver_node runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn record_args(dir: &Path) -> Vec<String> {
    let mut args = graph_tests::bags::shipped_evaluation("record");
    args.push(dir.to_string_lossy().into_owned());
    args
}

/// Starts `record … dir` and SIGKILLs it once its MCAP file has at least `bytes`
/// bytes (then waits `settle`, so the kill lands wherever the writer is by then).
fn record_and_kill(dir: &Path, bytes: u64, settle: Duration) {
    let mcap = dir
        .with_file_name(format!(
            "{}.partial",
            dir.file_name().unwrap().to_string_lossy()
        ))
        .join(format!(
            "{}_0.mcap",
            dir.file_name().unwrap().to_string_lossy()
        ));
    let mut child = Command::new(BIN)
        .args(record_args(dir))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start evolver_node");
    let start = Instant::now();
    while std::fs::metadata(&mcap).map_or(0, |m| m.len()) < bytes {
        if let Some(status) = child.try_wait().unwrap() {
            panic!(
                "the recording ended ({status}) before {} had {bytes} bytes",
                mcap.display()
            );
        }
        assert!(
            start.elapsed() < TIMEOUT,
            "{} never reached {bytes} bytes",
            mcap.display()
        );
        std::thread::sleep(Duration::from_millis(1));
    }
    std::thread::sleep(settle);
    child.kill().unwrap(); // SIGKILL
    let status = child.wait().unwrap();
    assert!(!status.success());
    assert!(
        !dir.exists() && mcap.exists(),
        "a killed recording leaves only .partial"
    );
}

/// Reindexes `name` (the bag folder or what `bag reindex` accepts) and checks the result as
/// the module docs say. Returns the messages recovered.
fn reindex_and_check(arg: &Path, bag: &Path) -> u64 {
    let out = run(&["bag", "reindex", arg.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "bag reindex failed: {}",
        text(&out.stderr)
    );
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    let count = report["message_count"].as_u64().unwrap();
    assert_eq!(report["intact"], false, "{report}");
    assert_eq!(
        report["kind"], "trial bag, trial record rebuilt",
        "{report}"
    );
    assert!(bag.join("metadata.yaml").exists() && !bag.with_extension("partial").exists());

    let out = run(&["replay", bag.to_str().unwrap(), "--check", "--drive"]);
    let stdout = text(&out.stdout);
    assert!(
        out.status.success(),
        "replay: {stdout}{}",
        text(&out.stderr)
    );
    assert!(
        stdout.starts_with(&format!(
            "check: identical ({count} messages compared); the bag is incomplete"
        )),
        "{stdout}"
    );
    assert!(stdout.contains("\ndrive: identical ("), "{stdout}");

    let python = workspace().join(".venv/bin/python");
    assert!(
        python.exists(),
        "{} is missing: run scripts/python-env.sh",
        python.display()
    );
    let out = Command::new(python)
        .arg(workspace().join("tests/python/read_recovered.py"))
        .arg(bag)
        .arg(snn_msgs::ROS_DISTRO)
        .arg(workspace().join("msgs"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "read_recovered.py: {}",
        text(&out.stderr)
    );
    let seen: Value = serde_json::from_slice(&out.stdout).unwrap();
    let topics: serde_json::Map<String, Value> = report["topics"]
        .as_object()
        .unwrap()
        .iter()
        .filter(|(_, n)| n.as_u64() != Some(0))
        .map(|(t, n)| (t.clone(), n.clone()))
        .collect();
    let last = report["start_ns"].as_u64().unwrap() + report["duration_ns"].as_u64().unwrap();
    let mut step_sums = Vec::new();
    for reader in ["rosbags_folder", "rosbags_mcap", "mcap_ros2"] {
        let r = &seen[reader];
        assert_eq!(r["message_count"].as_u64(), Some(count), "{reader}: {r}");
        assert_eq!(r["topics"].as_object(), Some(&topics), "{reader}");
        if count > 0 {
            assert_eq!(r["last_ns"].as_u64(), Some(last), "{reader}");
        }
        step_sums.push(r["status_step_sum"].clone());
    }
    assert!(step_sums.windows(2).all(|w| w[0] == w[1]), "{step_sums:?}");
    assert_eq!(
        seen["rosbags_folder"]["header_message_count"].as_u64(),
        Some(count)
    );
    assert_eq!(
        seen["mcap_ros2"]["statistics_message_count"].as_u64(),
        Some(count)
    );
    let trial = &seen["mcap_ros2"]["trial"];
    assert_eq!(trial["complete"], "false", "{trial}");
    assert_eq!(
        (&trial["task"], &trial["individual"]),
        (&"tmaze".into(), &"324".into())
    );
    count
}

#[test]
fn sigkilled_recordings_come_back_with_bag_reindex() {
    let tmp = tempfile::tempdir().unwrap();
    let mut counts = Vec::new();
    let started = Instant::now();
    // 1 byte + 20 ms: the header (channels, trial_header, genome) is flushed at the start.
    let points = [
        (1, Duration::from_millis(20)),
        (1_000_000, Duration::ZERO),
        (3_500_000, Duration::ZERO),
    ];
    for (i, (bytes, settle)) in points.into_iter().enumerate() {
        let bag = tmp.path().join(format!("killed{i}"));
        record_and_kill(&bag, bytes, settle);
        // The bag's name, though only `killed{i}.partial/` exists.
        counts.push(reindex_and_check(&bag, &bag));
    }
    assert!(
        counts.windows(2).all(|w| w[0] < w[1]),
        "later kills keep more: {counts:?}"
    );

    // A finished bag whose .mcap is cut to 60 % (the `head -c` case), given as the file.
    let full = tmp.path().join("full");
    let out = run(&record_args(&full)
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let file = full.join("full_0.mcap");
    let bytes = std::fs::read(&file).unwrap();
    std::fs::write(&file, &bytes[..bytes.len() * 6 / 10]).unwrap();
    let out = run(&["replay", full.to_str().unwrap(), "--check"]);
    let stderr = text(&out.stderr);
    assert!(!out.status.success());
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert_eq!(
        stderr.matches("Bad magic number").count(),
        1,
        "said once: {stderr}"
    );
    assert!(
        stderr.contains(file.to_str().unwrap()) && stderr.contains("bag reindex"),
        "{stderr}"
    );
    counts.push(reindex_and_check(&file, &full));
    assert!(full.join("full_0.mcap.orig").exists());
    println!(
        "recovered message counts {counts:?} in {:.1} s",
        started.elapsed().as_secs_f64()
    );
}

#[test]
fn a_folder_that_is_not_a_bag_is_refused_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("holiday_photos");
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join("a.jpg"), b"\xff\xd8").unwrap();
    let out = run(&["bag", "reindex", dir.to_str().unwrap()]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("no .mcap file in bag folder") && stderr.contains("holiday_photos"),
        "{stderr}"
    );
    assert!(
        !dir.join("metadata.yaml").exists(),
        "nothing written into it"
    );
}
