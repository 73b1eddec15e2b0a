//! Tests of `replicate`: arguments, the manifest guard, claims and selection of runs.

use super::super::{Cli, Command};
use super::*;
use clap::Parser;

fn parse(args: &[&str]) -> ReplicateArgs {
    let mut all = vec!["evolver_node", "replicate"];
    all.extend_from_slice(args);
    match Cli::try_parse_from(all).unwrap().command {
        Command::Replicate(a) => a,
        other => panic!("not replicate: {other:?}"),
    }
}

/// §9 defaults; --quick is a preset that explicit options override.
#[test]
fn defaults_are_the_paper_and_quick_is_overridable() {
    let c = parse(&["--out", "x"]).validate().unwrap();
    assert_eq!(c.config, ReplicationConfig::paper(1));
    let q = parse(&[
        "--out",
        "x",
        "--quick",
        "--repeats",
        "2",
        "--tasks",
        "tmaze",
        "--synapses",
        "unipolar,constant",
    ])
    .validate()
    .unwrap();
    assert_eq!(
        (
            q.config.repeats,
            q.config.population,
            q.config.tmaze_generations
        ),
        (2, 20, 10)
    );
    assert_eq!(q.config.tasks, ["tmaze"]);
    assert_eq!(
        q.config.synapses,
        [SynapseType::Unipolar, SynapseType::Constant]
    );
    assert!(q.config.quick);
    assert!(parse(&["--out", "x", "--jobs", "0"]).validate().is_err());
    assert!(parse(&["--out", "x", "--repeats", "0"]).validate().is_err());
}

/// A resume with another config is refused; an unrelated non-empty directory too.
#[test]
fn manifest_guards_the_directory() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rep");
    let quick = ReplicationConfig::quick(1);
    open_replication(&out, &quick).unwrap();
    open_replication(&out, &quick).unwrap();
    let other = ReplicationConfig {
        repeats: 4,
        ..quick.clone()
    };
    let err = open_replication(&out, &other).unwrap_err().to_string();
    assert!(err.contains("different config"), "{err}");
    let stop = ReplicationConfig {
        reading: "lowlow=stop".parse().unwrap(),
        ..quick.clone()
    };
    let err = open_replication(&out, &stop).unwrap_err().to_string();
    assert!(
        err.contains("reading `spec`") && err.contains("lowlow=stop"),
        "{err}"
    );
    let text = fs::read_to_string(out.join(MANIFEST)).unwrap();
    assert!(
        !text.contains("reading"),
        "a spec manifest is written as before"
    );
    let dir_stop = dir.path().join("stop");
    open_replication(&dir_stop, &stop).unwrap();
    let text = fs::read_to_string(dir_stop.join(MANIFEST)).unwrap();
    assert!(text.contains("\"reading\": \"lowlow=stop\""), "{text}");
    let err = open_replication(&dir_stop, &quick).unwrap_err().to_string();
    assert!(err.contains("reading `lowlow=stop`"), "{err}");
    let stranger = dir.path().join("stranger");
    fs::create_dir_all(&stranger).unwrap();
    fs::write(stranger.join("a.txt"), "x").unwrap();
    assert!(open_replication(&stranger, &quick)
        .unwrap_err()
        .to_string()
        .contains("not empty"));
}

/// `--runs`, `--shard` and `--array-task` choose plan indices; bad ones say the valid range.
#[test]
fn selection_options_choose_plan_indices() {
    let quick = ["--out", "x", "--quick"];
    let indices = |extra: &[&str], env: Option<&str>| {
        let args: Vec<&str> = quick.iter().chain(extra).copied().collect();
        parse(&args)
            .validate_with(env)
            .map(|c| c.selected.iter().map(|(k, _)| *k).collect::<Vec<_>>())
            .map_err(|e| format!("{e:#}"))
    };
    assert_eq!(indices(&[], None).unwrap(), (0..18).collect::<Vec<_>>());
    assert_eq!(indices(&["--runs", "0-2,9"], None).unwrap(), [0, 1, 2, 9]);
    assert_eq!(
        indices(&["--shard", "1/3"], None).unwrap(),
        [6, 7, 8, 9, 10, 11]
    );
    let array = ["--array-task", "--runs-per-task", "4"];
    assert_eq!(indices(&array, Some("4")).unwrap(), [16, 17]);
    assert_eq!(indices(&["--array-task"], Some("17")).unwrap(), [17]);
    let e = indices(&["--runs", "500"], None).unwrap_err();
    assert!(
        e.contains("run 500 is beyond the plan: the plan has 18 runs, 0-17"),
        "{e}"
    );
    let e = indices(&["--array-task"], Some("18")).unwrap_err();
    assert!(e.contains("array indices 0-17"), "{e}");
    let e = indices(&["--array-task"], None).unwrap_err();
    assert!(e.contains("SLURM_ARRAY_TASK_ID is not set"), "{e}");
    let e = indices(&["--array-task"], Some("x")).unwrap_err();
    assert!(e.contains("not an index"), "{e}");
    let e = indices(&["--claim-stale", "0"], None).unwrap_err();
    assert!(e.contains("at least 1 second"), "{e}");
    let clap_refuses = |extra: &[&str]| {
        let mut all = vec!["evolver_node", "replicate"];
        all.extend(quick.iter().chain(extra));
        Cli::try_parse_from(all).unwrap_err().to_string()
    };
    let e = clap_refuses(&["--runs", "1", "--shard", "0/2"]);
    assert!(e.contains("cannot be used with"), "{e}");
    let e = clap_refuses(&["--shard", "3/2"]);
    assert!(e.contains("must be below N: 0/2 to 1/2"), "{e}");
    let e = clap_refuses(&["--runs", "5-2"]);
    assert!(e.contains("goes down"), "{e}");
    let e = clap_refuses(&["--runs-per-task", "2"]);
    assert!(e.contains("--array-task"), "{e}");
}

/// Every file of every run folder under `runs`, by relative path, without the wall times
/// (`timing.json`'s `wall_seconds` and `steps_per_second`).
fn run_files(out: &Path) -> std::collections::BTreeMap<String, String> {
    let mut files = std::collections::BTreeMap::new();
    for run in fs::read_dir(out.join("runs")).unwrap() {
        let run = run.unwrap().path();
        for f in fs::read_dir(&run).unwrap() {
            let f = f.unwrap().path();
            let mut text = fs::read_to_string(&f).unwrap();
            if f.ends_with("timing.json") {
                let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
                v["wall_seconds"] = serde_json::Value::Null;
                v["steps_per_second"] = serde_json::Value::Null;
                text = v.to_string();
            }
            files.insert(f.strip_prefix(out).unwrap().display().to_string(), text);
        }
    }
    files
}

/// A study made in parts (a `--runs` part, then the rest over an incomplete folder, a
/// partial folder and a stale claim left by a killed process) equals one made at once; no
/// claim or partial folder is left.
#[test]
fn a_study_made_in_parts_over_leftovers_equals_one_made_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let (whole, parts) = (dir.path().join("whole"), dir.path().join("parts"));
    let args = |out: &Path, extra: &[&str]| {
        let o = out.display().to_string();
        let mut all = vec![
            "--out",
            o.as_str(),
            "--tasks",
            "phototaxis",
            "--synapses",
            "unipolar,constant",
            "--repeats",
            "2",
            "--population",
            "6",
            "--phototaxis-generations",
            "3",
            "--jobs",
            "2",
            "--claim-stale",
            "2",
        ];
        all.extend(extra);
        parse(&all).validate_with(None).unwrap()
    };
    run(args(&whole, &[])).unwrap();
    run(args(&parts, &["--runs", "1"])).unwrap();
    let runs = parts.join("runs");
    let plan = args(&parts, &[]).config.plan();
    // A killed process's leftovers for run 0: an incomplete folder, a partial one, a claim
    // whose heartbeats stopped 10 s ago.
    fs::create_dir_all(runs.join(plan[0].name())).unwrap();
    fs::write(runs.join(plan[0].name()).join("generations.csv"), "half").unwrap();
    fs::create_dir_all(runs.join(format!(".{}.partial-1-2", plan[0].name()))).unwrap();
    let claim = claim_path(&runs, &plan[0].name());
    fs::write(&claim, "{\"host\":\"gone\",\"pid\":1,\"token\":\"t\"}\n").unwrap();
    fs::File::options()
        .write(true)
        .open(&claim)
        .unwrap()
        .set_modified(std::time::SystemTime::now() - Duration::from_secs(10))
        .unwrap();
    run(args(&parts, &[])).unwrap();
    assert_eq!(run_files(&parts), run_files(&whole));
    assert_eq!(run_files(&whole).len(), 4 * 5, "4 runs of 5 files");
    let names: Vec<String> = fs::read_dir(&runs)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 4, "only run folders are left: {names:?}");
    let sessions = fs::read_to_string(parts.join("sessions.jsonl")).unwrap();
    assert!(sessions.contains("\"runs\":\"--runs 1\""), "{sessions}");
}
