//! A time limit on a whole DDS test binary, so that a hang fails the suite in minutes with a
//! diagnosis instead of holding CI until its own limit (a hang inside rustdds cannot be
//! bounded by the test's own timeouts: a participant's drop joins its threads).
//!
//! [`arm`] is called by [`crate::require_loopback_netns`], which every DDS test begins with;
//! the first call in a process starts one thread that sleeps until the limit
//! (`GRAPH_TESTS_LIMIT_S`, default [`DEFAULT_LIMIT`]). If the process is still running then,
//! it prints, for itself and for each child process (the nodes a test started), every
//! thread's state and kernel wait channel ([`crate::process::thread_states`]) and, where
//! `gdb` is installed, every thread's backtrace; then it kills the children (SIGKILL: a
//! [`crate::Proc`] is not dropped on exit) and exits with status 1, so cargo reports the
//! binary as failed and goes on with the next one (`--no-fail-fast`).

use std::process::Command;
use std::sync::OnceLock;
use std::time::Duration;

use crate::thread_states;

/// The default limit of one test binary: ~4.6 times the slowest binary in CI (graph_record,
/// 130 s in a debug build on 2 loaded cores).
pub const DEFAULT_LIMIT: Duration = Duration::from_secs(600);

/// The environment variable that overrides [`DEFAULT_LIMIT`], in seconds.
pub const LIMIT_VAR: &str = "GRAPH_TESTS_LIMIT_S";

/// The binary's limit: `GRAPH_TESTS_LIMIT_S` seconds if set to a positive number, else
/// [`DEFAULT_LIMIT`].
pub fn limit() -> Duration {
    parse_limit(std::env::var(LIMIT_VAR).ok().as_deref())
}

fn parse_limit(value: Option<&str>) -> Duration {
    value
        .and_then(|v| v.trim().parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .map(Duration::from_secs_f64)
        .unwrap_or(DEFAULT_LIMIT)
}

/// Starts this process' watchdog once (later calls do nothing).
pub fn arm() {
    static ARMED: OnceLock<()> = OnceLock::new();
    ARMED.get_or_init(|| {
        let limit = limit();
        std::thread::Builder::new()
            .name("graph_tests watchdog".into())
            .spawn(move || {
                std::thread::sleep(limit);
                expire(limit);
            })
            .expect("spawn the test watchdog thread");
    });
}

/// Prints the diagnosis, kills the children and exits with status 1.
fn expire(limit: Duration) -> ! {
    let me = std::process::id();
    let exe = std::env::current_exe()
        .map(|p| p.display().to_string())
        .unwrap_or_default();
    eprintln!(
        "\n== graph_tests watchdog: {exe} still running after {} s ({LIMIT_VAR}); a test hangs",
        limit.as_secs_f64()
    );
    let children = child_pids(me);
    for pid in std::iter::once(me).chain(children.iter().copied()) {
        eprintln!("-- pid {pid} {}", command_line(pid));
        eprintln!("   threads: {}", thread_states(pid));
        if let Some(backtraces) = gdb_backtraces(pid) {
            eprintln!("{backtraces}");
        }
    }
    for pid in &children {
        let _ = Command::new("kill")
            .args(["-KILL", &pid.to_string()])
            .status();
    }
    eprintln!("== graph_tests watchdog: killed {children:?}; exiting with status 1");
    std::process::exit(1);
}

/// The pids of `pid`'s children, from each of its threads' `children` list in /proc.
fn child_pids(pid: u32) -> Vec<u32> {
    let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else {
        return Vec::new();
    };
    let mut pids: Vec<u32> = tasks
        .flatten()
        .filter_map(|t| std::fs::read_to_string(t.path().join("children")).ok())
        .flat_map(|s| {
            s.split_whitespace()
                .filter_map(|p| p.parse().ok())
                .collect::<Vec<u32>>()
        })
        .collect();
    pids.sort_unstable();
    pids.dedup();
    pids
}

fn command_line(pid: u32) -> String {
    std::fs::read(format!("/proc/{pid}/cmdline"))
        .map(|b| {
            String::from_utf8_lossy(&b)
                .replace('\0', " ")
                .trim()
                .to_owned()
        })
        .unwrap_or_default()
}

/// Every thread's backtrace of process `pid` by `gdb -batch` (None when gdb is not installed
/// or fails).
pub fn gdb_backtraces(pid: u32) -> Option<String> {
    let out = Command::new("timeout")
        .args(["60", "gdb", "-p", &pid.to_string(), "-batch", "-nx"])
        .args(["-ex", "set pagination off", "-ex", "thread apply all bt"])
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

#[cfg(test)]
mod tests {
    use super::{child_pids, parse_limit, DEFAULT_LIMIT};
    use std::time::Duration;

    #[test]
    fn the_limit_is_the_variable_in_seconds_or_the_default() {
        assert_eq!(parse_limit(None), DEFAULT_LIMIT);
        assert_eq!(parse_limit(Some("42")), Duration::from_secs(42));
        assert_eq!(parse_limit(Some(" 1.5 ")), Duration::from_millis(1500));
        for bad in ["", "x", "0", "-3", "inf", "NaN"] {
            assert_eq!(parse_limit(Some(bad)), DEFAULT_LIMIT, "{bad:?}");
        }
    }

    /// The hung binary of the test below: arms a 1 s watchdog, starts a child and hangs.
    /// Ignored, so only that test runs it (`--ignored --exact`, with the variable set).
    #[test]
    #[ignore]
    fn hung_binary() {
        if std::env::var_os("GRAPH_TESTS_HUNG_CHILD").is_none() {
            return;
        }
        let mut child = std::process::Command::new("sleep")
            .arg("600")
            .spawn()
            .unwrap();
        println!("child {}", child.id());
        super::arm();
        std::thread::sleep(Duration::from_secs(600));
        let _ = child.wait(); // not reached: the watchdog kills the child and exits first
    }

    #[test]
    fn a_hung_binary_is_diagnosed_its_children_killed_and_it_fails() {
        let started = std::time::Instant::now();
        let out = std::process::Command::new(std::env::current_exe().unwrap())
            .args([
                "--ignored",
                "--exact",
                "watchdog::tests::hung_binary",
                "--nocapture",
            ])
            .env("GRAPH_TESTS_HUNG_CHILD", "1")
            .env(super::LIMIT_VAR, "1")
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{stdout}\n{stderr}");
        assert!(started.elapsed() < Duration::from_secs(120), "{stderr}");
        assert!(stderr.contains("still running after 1 s"), "{stderr}");
        assert!(stderr.contains("threads: "), "{stderr}");
        let child: u32 = stdout
            .lines()
            .find_map(|l| l.strip_prefix("child "))
            .and_then(|p| p.trim().parse().ok())
            .unwrap_or_else(|| panic!("no child pid in {stdout}"));
        assert!(
            stderr.contains(&format!("-- pid {child} sleep 600")),
            "{stderr}"
        );
        // Killed: gone, or a zombie until whoever adopted it reaps it.
        let deadline = std::time::Instant::now() + Duration::from_secs(10);
        loop {
            let stat = std::fs::read_to_string(format!("/proc/{child}/stat")).unwrap_or_default();
            let state = stat
                .rsplit_once(')')
                .and_then(|(_, r)| r.split_whitespace().next());
            if matches!(state, None | Some("Z")) {
                break;
            }
            assert!(
                std::time::Instant::now() < deadline,
                "child {child} alive: {stat}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    #[test]
    fn child_pids_lists_a_started_child() {
        let mut child = std::process::Command::new("sleep")
            .arg("5")
            .spawn()
            .unwrap();
        let listed = child_pids(std::process::id());
        let _ = child.kill();
        let _ = child.wait();
        assert!(
            listed.contains(&child.id()),
            "{listed:?} lacks {}",
            child.id()
        );
    }
}
