//! SIGINT and SIGTERM while a bag is being written: flags only (signal-hook, no logic in
//! the handler), on only while armed ([`SignalStop::guard`], or `evolver_record::rerun::arm`
//! through [`RecordingStop`]); see the [`super`] module docs.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

use anyhow::Context;
use evolver_record::rerun::RecordingStop;
use signal_hook::consts::{SIGINT, SIGTERM};

/// Flags set by SIGINT / SIGTERM while a bag is being written.
#[derive(Debug, Clone)]
pub struct SignalStop {
    stop: Arc<AtomicBool>,
    which: Arc<AtomicUsize>,
    idle: Arc<AtomicBool>,
}

impl SignalStop {
    /// Installs the handlers: while [`SignalStop::recording`] is on, a signal sets the flags;
    /// otherwise it does what it did before (terminate). A second signal exits with 128 + n.
    pub fn install() -> anyhow::Result<SignalStop> {
        let s = SignalStop {
            stop: Arc::new(AtomicBool::new(false)),
            which: Arc::new(AtomicUsize::new(0)),
            idle: Arc::new(AtomicBool::new(true)),
        };
        for sig in [SIGINT, SIGTERM] {
            let fail = || format!("cannot install the handler of signal {sig}");
            signal_hook::flag::register_conditional_default(sig, Arc::clone(&s.idle))
                .with_context(fail)?;
            signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, Arc::clone(&s.stop))
                .with_context(fail)?;
            signal_hook::flag::register_usize(sig, Arc::clone(&s.which), sig as usize)
                .with_context(fail)?;
            signal_hook::flag::register(sig, Arc::clone(&s.stop)).with_context(fail)?;
        }
        Ok(s)
    }

    /// Until the guard is dropped, signals stop the recording instead of the process.
    pub fn guard(&self) -> RecordingGuard<'_> {
        self.idle.store(false, Ordering::SeqCst);
        RecordingGuard(self)
    }

    /// The signal that stopped the recording, if one came.
    pub fn caught(&self) -> Option<&'static str> {
        if !self.stop.load(Ordering::SeqCst) {
            return None;
        }
        Some(match self.which.load(Ordering::SeqCst) as i32 {
            SIGINT => "SIGINT",
            SIGTERM => "SIGTERM",
            _ => "signal",
        })
    }
}

/// While alive, SIGINT / SIGTERM stop the recording (see [`SignalStop::guard`]).
#[derive(Debug)]
pub struct RecordingGuard<'a>(&'a SignalStop);

impl Drop for RecordingGuard<'_> {
    fn drop(&mut self) {
        self.0.idle.store(true, Ordering::SeqCst);
    }
}

impl RecordingStop for SignalStop {
    fn flag(&self) -> &Arc<AtomicBool> {
        &self.stop
    }
    fn caught(&self) -> Option<&'static str> {
        SignalStop::caught(self)
    }
    fn set_armed(&self, armed: bool) {
        self.idle.store(!armed, Ordering::SeqCst);
    }
}
