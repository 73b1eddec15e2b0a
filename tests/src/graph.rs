//! Starting the graph's node binaries for a test: the binaries (release build preferred, see
//! [`built_binary`]), one node waiting for its `ready` line, and an `arena_sim` +
//! `snn_controller` worker pair in a namespace.

use std::path::PathBuf;
use std::time::Duration;

use crate::{built_binary, Proc, ProcError};

/// How long a node may take to print its `ready` line (a loaded 2-core machine).
pub const STARTUP: Duration = Duration::from_secs(30);

/// The workspace binary `name` (package of the same name).
pub fn bin(name: &str) -> Result<PathBuf, ProcError> {
    built_binary(name, false, name)
}

/// Runs `evolver_node args…` to the end and returns its stdout; panics (the test fails) with
/// its stderr when it fails.
pub fn evolver(args: &[&str]) -> String {
    let exe = bin("evolver_node").unwrap_or_else(|e| panic!("{e}"));
    let out = std::process::Command::new(exe)
        .args(args)
        .output()
        .expect("run evolver_node");
    assert!(
        out.status.success(),
        "evolver_node {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The evolution the graph-evolution tests make, before their `--out` and backend options:
/// T-maze, unipolar, population 10, 3 generations, seed 4.
pub const SMALL_EVOLVE: &[&str] = &[
    "evolve",
    "--task",
    "tmaze",
    "--synapse",
    "unipolar",
    "--population",
    "10",
    "--generations",
    "3",
    "--seed",
    "4",
];

/// Asserts that `other/generations.csv` equals `in_process/generations.csv` byte for byte
/// and that it holds a [`SMALL_EVOLVE`] run (a header and generations 0..=3).
pub fn assert_same_generations(in_process: &std::path::Path, other: &std::path::Path) {
    let a = std::fs::read(in_process.join("generations.csv")).unwrap();
    let b = std::fs::read(other.join("generations.csv")).unwrap();
    assert_eq!(String::from_utf8_lossy(&b), String::from_utf8_lossy(&a));
    assert_eq!(
        a.iter().filter(|&&c| c == b'\n').count(),
        5,
        "header + generations 0..=3"
    );
}

/// The path of the spec vector `name` (snn_controller_node/network/tests/vectors/).
pub fn vector_path(name: &str) -> PathBuf {
    workspace()
        .join("snn_controller_node/network/tests/vectors")
        .join(name)
}

/// The text of the spec vector `name` (a genome JSON).
pub fn vector(name: &str) -> String {
    let path = vector_path(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The workspace's root folder (where `bags/` and `Cargo.toml` are).
pub fn workspace() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// Owned strings of `list`.
pub fn strings(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// Starts binary `name` with `args` and waits for its `{"ready": …}` line.
pub fn node(name: &str, args: &[String]) -> Result<Proc, ProcError> {
    let p = Proc::spawn(name, &bin(name)?, args, &[])?;
    p.json_line(STARTUP, "a node's ready line")?;
    Ok(p)
}

/// The graph options every node of a test gets: its domain and `namespace` as `--ros-args`.
pub fn graph_args(domain: u16, namespace: &str) -> Vec<String> {
    strings(&[
        "--domain-id",
        &domain.to_string(),
        "--ros-args",
        "-r",
        &format!("__ns:={namespace}"),
    ])
}

/// A worker pair in `namespace`: `arena_sim_node` and `snn_controller_node run`, each with
/// its extra options (`--topics frame`, `--input standard`, …) before the graph options.
pub fn pair(
    domain: u16,
    namespace: &str,
    sim_extra: &[&str],
    ctl_extra: &[&str],
) -> Result<(Proc, Proc), ProcError> {
    let mut sim = strings(sim_extra);
    sim.extend(graph_args(domain, namespace));
    let sim = node("arena_sim_node", &sim)?;
    let ctl = controller(domain, namespace, ctl_extra)?;
    Ok((sim, ctl))
}

/// `snn_controller_node run` in `namespace`.
pub fn controller(domain: u16, namespace: &str, extra: &[&str]) -> Result<Proc, ProcError> {
    let mut ctl = vec!["run".to_string()];
    ctl.extend(strings(extra));
    ctl.extend(graph_args(domain, namespace));
    node("snn_controller_node", &ctl)
}

/// The next JSON line of `proc` that has the key `key` (e.g. `trial_end`; lines with other
/// keys, such as the sim's `trial_start`, are skipped); its value. At most `timeout` in all.
pub fn line_with(
    proc: &Proc,
    key: &str,
    timeout: Duration,
    waiting_for: &'static str,
) -> Result<serde_json::Value, ProcError> {
    let deadline = std::time::Instant::now() + timeout;
    loop {
        let left = deadline.saturating_duration_since(std::time::Instant::now());
        let mut line = proc.json_line(left, waiting_for)?;
        if let Some(v) = line.get_mut(key) {
            return Ok(v.take());
        }
    }
}

/// Reads `sim`'s lines until its `count`-th `trial_start` line from now (an arena_sim's), at
/// most `timeout` for each line.
pub fn trial_starts(sim: &Proc, count: usize, timeout: Duration) -> Result<(), ProcError> {
    let mut seen = 0;
    while seen < count {
        let line = sim.json_line(timeout, "the sim's trial lines")?;
        seen += usize::from(line.get("trial_start").is_some());
    }
    Ok(())
}
