//! Whether a node's DDS participant still runs: its two rustdds threads, watched by id.
//!
//! rustdds 0.15.1 runs each participant on two threads of its own, named `RustDDS Participant
//! N event loop` and `RustDDS discovery thread`, and ends either loop on any error of its
//! `epoll_wait`. Linux makes that call fail with EINTR after the process was stopped and
//! continued (SIGSTOP or Ctrl-Z, then SIGCONT; a debugger's attach; the freezer of a suspend),
//! even with no signal handler (signal(7), "Interruption of system calls and library functions
//! by stop signals"). The process stays up and its participant is gone: no discovery, no
//! datagram in or out. No error reaches the application, so this module looks for it: the
//! ids of the threads a participant's creation started ([`ParticipantThreads::created_by`]),
//! and whether each one is still in `/proc/self/task` with the same name
//! ([`ParticipantThreads::lost`]). That catches every cause of a loop's end, not only stop
//! signals. A node that sees its participant lost builds a new one ([`crate::GraphNode`]'s
//! `lost`, docs/model-notes/graph.md, "Faults").
//!
//! Without `/proc` (not Linux) no thread is found and a participant is never reported lost.

use std::sync::Mutex;

/// The prefix of the names (`comm`, at most 15 bytes) of rustdds' threads.
const RUSTDDS_THREAD: &str = "RustDDS";

/// Participants are created one at a time, so the threads that appeared during a creation are
/// that participant's.
static CREATING: Mutex<()> = Mutex::new(());

/// The threads a participant's creation started: (thread id, name).
#[derive(Debug, Clone, Default)]
pub struct ParticipantThreads {
    threads: Vec<(u32, String)>,
}

impl ParticipantThreads {
    /// Runs `create` (which creates one participant) and returns its result with the rustdds
    /// threads that appeared meanwhile.
    pub fn created_by<T>(create: impl FnOnce() -> T) -> (T, ParticipantThreads) {
        let _one_at_a_time = CREATING.lock().unwrap_or_else(|e| e.into_inner());
        let before = rustdds_threads();
        let made = create();
        let threads = rustdds_threads()
            .into_iter()
            .filter(|t| !before.contains(t))
            .collect();
        (made, ParticipantThreads { threads })
    }

    /// How many threads are watched (2 for a rustdds 0.15.1 participant on Linux).
    pub fn count(&self) -> usize {
        self.threads.len()
    }

    /// The name of the first watched thread that has ended, if any has.
    pub fn lost(&self) -> Option<&str> {
        self.threads
            .iter()
            .find(|(tid, name)| thread_name(*tid).as_deref() != Some(name.as_str()))
            .map(|(_, name)| name.as_str())
    }
}

/// This process's threads whose name starts with [`RUSTDDS_THREAD`].
fn rustdds_threads() -> Vec<(u32, String)> {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return Vec::new();
    };
    tasks
        .filter_map(|t| t.ok()?.file_name().to_str()?.parse::<u32>().ok())
        .filter_map(|tid| Some((tid, thread_name(tid)?)))
        .filter(|(_, name)| name.starts_with(RUSTDDS_THREAD))
        .collect()
}

/// The name of thread `tid` of this process, if it is running.
fn thread_name(tid: u32) -> Option<String> {
    let comm = std::fs::read_to_string(format!("/proc/self/task/{tid}/comm")).ok()?;
    Some(comm.trim_end_matches('\n').to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_thread_that_ends_is_reported_lost_and_one_that_runs_is_not() {
        let (stop, stopped) = std::sync::mpsc::channel::<()>();
        let ((), watched) = ParticipantThreads::created_by(|| {
            std::thread::Builder::new()
                .name("RustDDS test".into())
                .spawn(move || {
                    let _ = stopped.recv();
                })
                .map(|_| ())
                .unwrap();
            // the name is set by the new thread itself: wait until it shows
            while !rustdds_threads().iter().any(|(_, n)| n == "RustDDS test") {
                std::thread::yield_now();
            }
        });
        assert_eq!(watched.count(), 1, "{watched:?}");
        assert_eq!(watched.lost(), None);
        stop.send(()).unwrap();
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(10);
        while watched.lost().is_none() {
            assert!(std::time::Instant::now() < deadline, "never seen ending");
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        assert_eq!(watched.lost(), Some("RustDDS test"));
    }
}
