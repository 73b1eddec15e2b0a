//! Clean shutdown on SIGINT or SIGTERM.
//!
//! A node's loop checks [`Shutdown::is_requested`] or awaits [`Shutdown::wait`], finishes its step,
//! flushes what it records (bags) and returns; `main` then exits with code 0. SIGTERM matters as
//! much as SIGINT: a process started with `&` from a non-interactive script ignores SIGINT.
//! A second signal while shutting down is left to the default handler's successor: signal-hook's
//! `flag::register_conditional_shutdown` makes it terminate at once (exit code 1).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use signal_hook::consts::{SIGINT, SIGTERM};

use crate::GraphError;

/// A shared "please stop" flag that signals (or code) can raise, and that async code can await.
///
/// ```
/// let shutdown = graph_runtime::Shutdown::new();
/// let seen_by_loop = shutdown.clone();
/// assert!(!seen_by_loop.is_requested());
/// shutdown.request();
/// assert!(seen_by_loop.is_requested());
/// smol::block_on(seen_by_loop.wait()); // resolves at once now
/// ```
#[derive(Debug, Clone)]
pub struct Shutdown {
    flag: Arc<AtomicBool>,
    // Closing the channel wakes every clone waiting in `wait` (a broadcast without messages).
    sender: smol::channel::Sender<()>,
    receiver: smol::channel::Receiver<()>,
}

impl Default for Shutdown {
    fn default() -> Self {
        Shutdown::new()
    }
}

impl Shutdown {
    /// A flag that only code raises (no signal handlers).
    pub fn new() -> Shutdown {
        let (sender, receiver) = smol::channel::bounded(1);
        Shutdown {
            flag: Arc::new(AtomicBool::new(false)),
            sender,
            receiver,
        }
    }

    /// A flag raised by SIGINT and SIGTERM. A second such signal terminates the process at once.
    /// Call it once per process, early in `main`.
    pub fn on_signals() -> Result<Shutdown, GraphError> {
        let shutdown = Shutdown::new();
        let err = |e: std::io::Error| GraphError::Signals {
            reason: e.to_string(),
        };
        for signal in [SIGINT, SIGTERM] {
            // Order matters: the conditional handler sees the flag as it was before this signal.
            signal_hook::flag::register_conditional_shutdown(signal, 1, Arc::clone(&shutdown.flag))
                .map_err(err)?;
            signal_hook::flag::register(signal, Arc::clone(&shutdown.flag)).map_err(err)?;
        }
        let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]).map_err(err)?;
        let waker = shutdown.clone();
        std::thread::Builder::new()
            .name("shutdown-signals".into())
            .spawn(move || {
                if let Some(signal) = signals.forever().next() {
                    tracing::info!(signal, "shutdown requested by signal");
                    waker.request();
                }
            })
            .map_err(err)?;
        Ok(shutdown)
    }

    /// Raises the flag and wakes every waiter.
    pub fn request(&self) {
        self.flag.store(true, Ordering::SeqCst);
        self.sender.close();
    }

    /// Whether shutdown has been requested.
    pub fn is_requested(&self) -> bool {
        self.flag.load(Ordering::SeqCst)
    }

    /// Resolves once shutdown is requested (at once if it already was).
    pub async fn wait(&self) {
        if self.is_requested() {
            return;
        }
        // `recv` fails exactly when the channel is closed by `request`; nothing is ever sent.
        let _ = self.receiver.recv().await;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wait_resolves_when_another_thread_requests() {
        let shutdown = Shutdown::new();
        let other = shutdown.clone();
        let handle = std::thread::spawn(move || other.request());
        smol::block_on(shutdown.wait());
        assert!(shutdown.is_requested());
        handle.join().unwrap();
    }
}
