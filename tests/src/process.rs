//! Child processes for tests: started with piped stdout, read line by line (JSON) with a
//! timeout, and killed when the guard is dropped, so a failing test never leaves a node running.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

/// The threads of process `pid` as `name state wchan` (from /proc; `R` running, `S`
/// sleeping, `D` in the kernel; wchan is the kernel function a sleeping thread waits in),
/// `;`-separated, for a timeout's message. Empty where /proc cannot be read.
pub fn thread_states(pid: u32) -> String {
    let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else {
        return String::new();
    };
    let mut threads: Vec<String> = tasks
        .flatten()
        .filter_map(|task| {
            let read = |file: &str| {
                std::fs::read_to_string(task.path().join(file)).map(|s| s.trim().to_owned())
            };
            // stat: "tid (comm) state …"; comm may hold spaces, so split after the ')'. A
            // thread that ended while it was listed is left out.
            let stat = read("stat").ok()?;
            let state = stat
                .rsplit_once(')')
                .and_then(|(_, rest)| rest.split_whitespace().next())?
                .to_owned();
            let comm = read("comm").ok()?;
            Some(format!(
                "{comm} {state} {}",
                read("wchan").unwrap_or_default()
            ))
        })
        .collect();
    threads.sort();
    threads.join("; ")
}

/// What went wrong with a child process.
#[derive(Debug, thiserror::Error)]
pub enum ProcError {
    /// The binary is not in the target directory.
    #[error("{path} does not exist: build it first ({hint})")]
    NotBuilt {
        /// Where it was looked for.
        path: String,
        /// The cargo command that builds it.
        hint: String,
    },
    /// Spawning, signalling or waiting failed.
    #[error("{what} {name}: {reason}")]
    Io {
        /// The operation.
        what: &'static str,
        /// The process' name.
        name: String,
        /// The OS error.
        reason: String,
    },
    /// No line (or no exit) within the time allowed.
    #[error("{name}: nothing within {seconds} s while waiting for {waiting_for}; its threads then: {threads}")]
    Timeout {
        /// The process' name.
        name: String,
        /// The time allowed.
        seconds: f64,
        /// What was awaited.
        waiting_for: &'static str,
        /// Each thread's name, state and kernel wait channel at the timeout
        /// ([`thread_states`]): tells a process stuck waiting from one busy computing.
        threads: String,
    },
    /// stdout closed before a line came.
    #[error("{name} closed its stdout (exited?) while a line was expected")]
    Closed {
        /// The process' name.
        name: String,
    },
    /// A line was not JSON.
    #[error("{name} printed {line:?}, not JSON: {reason}")]
    NotJson {
        /// The process' name.
        name: String,
        /// The line.
        line: String,
        /// serde_json's error.
        reason: String,
    },
}

/// Path of a binary built in this workspace's target directory: `examples/<name>` when
/// `example` is true, else `<name>`. Looked for next to the running test executable
/// (`target/<profile>/deps/..`) and in `target/release/`: the release build is taken when it
/// exists and is not older than the test profile's (CI builds `--release` before the tests,
/// scripts/test.sh; graph trials in release are ~10× faster), else the test profile's.
pub fn built_binary(name: &str, example: bool, package: &str) -> Result<PathBuf, ProcError> {
    let exe = std::env::current_exe().map_err(|e| ProcError::Io {
        what: "locate",
        name: "test executable".into(),
        reason: e.to_string(),
    })?;
    let profile_dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .map(PathBuf::from)
        .unwrap_or_default();
    let in_dir = |dir: &Path| {
        if example {
            dir.join("examples").join(name)
        } else {
            dir.join(name)
        }
    };
    let own = in_dir(&profile_dir);
    let release = profile_dir
        .parent()
        .map(|target| in_dir(&target.join("release")));
    if let Some(release) = release.filter(|r| r.is_file() && !older(r, &own)) {
        return Ok(release);
    }
    if own.is_file() {
        return Ok(own);
    }
    let kind = if example {
        format!("--example {name}")
    } else {
        format!("--bin {name}")
    };
    Err(ProcError::NotBuilt {
        path: own.display().to_string(),
        hint: format!("cargo build -p {package} {kind}"),
    })
}

/// Whether `a` was modified before `b` (false when either time is unknown).
fn older(a: &Path, b: &Path) -> bool {
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    matches!((modified(a), modified(b)), (Some(x), Some(y)) if x < y)
}

/// A running child; dropping it kills it (SIGKILL) and reaps it.
pub struct Proc {
    name: String,
    child: Child,
    lines: Receiver<String>,
}

impl Proc {
    /// Starts `program args…` with stdout piped and stderr inherited (shown by failing tests).
    pub fn spawn(
        name: &str,
        program: &PathBuf,
        args: &[String],
        env: &[(&str, &str)],
    ) -> Result<Proc, ProcError> {
        Self::spawn_with_stderr(name, program, args, env, Stdio::inherit())
    }

    /// As [`Proc::spawn`], with stderr going to `stderr` (e.g. a log file a test reads).
    pub fn spawn_with_stderr(
        name: &str,
        program: &PathBuf,
        args: &[String],
        env: &[(&str, &str)],
        stderr: Stdio,
    ) -> Result<Proc, ProcError> {
        let mut cmd = Command::new(program);
        cmd.args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(stderr);
        for (k, v) in env {
            cmd.env(k, v);
        }
        let mut child = cmd.spawn().map_err(|e| ProcError::Io {
            what: "spawn",
            name: name.into(),
            reason: e.to_string(),
        })?;
        let stdout = child
            .stdout
            .take()
            .ok_or_else(|| ProcError::Closed { name: name.into() })?;
        let (tx, lines) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        Ok(Proc {
            name: name.into(),
            child,
            lines,
        })
    }

    /// The OS process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// The next stdout line parsed as JSON, waiting at most `timeout`.
    pub fn json_line(
        &self,
        timeout: Duration,
        waiting_for: &'static str,
    ) -> Result<serde_json::Value, ProcError> {
        let line = match self.lines.recv_timeout(timeout) {
            Ok(line) => line,
            Err(RecvTimeoutError::Timeout) => {
                return Err(ProcError::Timeout {
                    name: self.name.clone(),
                    seconds: timeout.as_secs_f64(),
                    waiting_for,
                    threads: thread_states(self.child.id()),
                })
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(ProcError::Closed {
                    name: self.name.clone(),
                })
            }
        };
        serde_json::from_str(&line).map_err(|e| ProcError::NotJson {
            name: self.name.clone(),
            line,
            reason: e.to_string(),
        })
    }

    /// Sends `signal` ("TERM", "INT") with the system's `kill`.
    pub fn signal(&self, signal: &str) -> Result<(), ProcError> {
        let status = Command::new("kill")
            .arg(format!("-{signal}"))
            .arg(self.pid().to_string())
            .status()
            .map_err(|e| ProcError::Io {
                what: "signal",
                name: self.name.clone(),
                reason: e.to_string(),
            })?;
        if status.success() {
            Ok(())
        } else {
            Err(ProcError::Io {
                what: "signal",
                name: self.name.clone(),
                reason: format!("kill -{signal} exited with {status}"),
            })
        }
    }

    /// Waits for the process to exit, at most `timeout`.
    pub fn wait(&mut self, timeout: Duration) -> Result<ExitStatus, ProcError> {
        let deadline = Instant::now() + timeout;
        loop {
            match self.child.try_wait() {
                Ok(Some(status)) => return Ok(status),
                Ok(None) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(20))
                }
                Ok(None) => {
                    return Err(ProcError::Timeout {
                        name: self.name.clone(),
                        seconds: timeout.as_secs_f64(),
                        waiting_for: "exit",
                        threads: thread_states(self.child.id()),
                    })
                }
                Err(e) => {
                    return Err(ProcError::Io {
                        what: "wait for",
                        name: self.name.clone(),
                        reason: e.to_string(),
                    })
                }
            }
        }
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

#[cfg(test)]
mod thread_state_tests {
    use super::thread_states;

    #[test]
    fn thread_states_lists_every_thread_with_its_state() {
        let here = thread_states(std::process::id());
        let threads: Vec<&str> = here.split("; ").collect();
        assert!(!here.is_empty() && !threads.is_empty(), "{here}");
        for t in threads {
            let state = t.split(' ').nth(1).unwrap_or_default();
            assert!(
                ["R", "S", "D", "T", "t", "Z", "I"].contains(&state),
                "{t} in {here}"
            );
        }
        assert_eq!(thread_states(u32::MAX), "", "no such process");
    }
}
