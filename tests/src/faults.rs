//! Faults for a test's graph, through the project's injectors in `scripts/faults/`: a share of
//! the UDP datagrams of one ROS domain dropped ([`Loss`], `loss.sh`), a node frozen for a while
//! ([`Freeze`], `freeze.sh`), a node that hears nothing for a while ([`Block`], `block.sh`). Each is bounded in time twice over: by the limit the script is
//! given, and by the guard, whose drop stops the script (SIGTERM), which then undoes the
//! fault (the rule removed, the process continued). Killing a node, restarting it, or a pair
//! that never comes back are a test's own [`Proc`]s dropped or started again.
//!
//! Like every DDS test, these only run inside a loopback-only namespace: the scripts refuse
//! to run anywhere else. Loss is limited to the test's domain, so tests on other domains
//! running beside it see none.

use std::path::PathBuf;
use std::time::Duration;

use crate::graph::workspace;
use crate::{Proc, ProcError};

/// How long an injector may take to put its fault in place and say so.
const SETUP: Duration = Duration::from_secs(10);

fn script(name: &str) -> PathBuf {
    workspace().join("scripts/faults").join(name)
}

/// A running injector: stopped (SIGTERM, then waited for) when dropped, so its trap undoes
/// the fault; a plain [`Proc`] drop would SIGKILL it and leave the fault in place.
struct Injector(Proc);

impl Injector {
    fn start(name: &str, args: &[String], waiting_for: &'static str) -> Result<Self, ProcError> {
        let p = Proc::spawn(name, &script(name), args, &[])?;
        p.json_line(SETUP, waiting_for)?;
        Ok(Injector(p))
    }

    /// Stops it and returns its last line (what it reports when it undoes the fault).
    fn stop(mut self) -> Result<serde_json::Value, ProcError> {
        // TERM fails only if it has already ended: its last line is still there to read.
        let _ = self.0.signal("TERM");
        let last = self.0.json_line(SETUP, "the injector's closing line");
        self.0.wait(SETUP)?;
        last
    }
}

impl Drop for Injector {
    fn drop(&mut self) {
        if self.0.wait(Duration::ZERO).is_err() {
            let _ = self.0.signal("TERM");
            let _ = self.0.wait(SETUP);
        }
    }
}

/// `percent` % of the UDP datagrams to ROS domain `domain`'s ports dropped at random, until
/// dropped or `limit`.
pub struct Loss(Option<Injector>);

impl Loss {
    /// Starts the loss and returns once the rule is in place.
    pub fn start(percent: f64, domain: u16, limit: Duration) -> Result<Loss, ProcError> {
        let args = [
            percent.to_string(),
            limit.as_secs().max(1).to_string(),
            "--domain".into(),
            domain.to_string(),
        ];
        Injector::start("loss.sh", &args, "the loss rule in place").map(|i| Loss(Some(i)))
    }

    /// Ends the loss; how many datagrams it dropped.
    pub fn stop(mut self) -> Result<u64, ProcError> {
        let last = self.0.take().expect("present until stopped").stop()?;
        Ok(last["dropped"].as_u64().unwrap_or(0))
    }
}

/// Process `pid` stopped (SIGSTOP) until `seconds` have passed or this is dropped, then
/// continued (SIGCONT).
pub struct Freeze(Option<Injector>);

impl Freeze {
    /// Freezes `pid`; returns once it is stopped.
    pub fn start(pid: u32, seconds: f64) -> Result<Freeze, ProcError> {
        let args = [pid.to_string(), seconds.to_string()];
        Injector::start("freeze.sh", &args, "the process frozen").map(|i| Freeze(Some(i)))
    }

    /// Waits for the freeze to end by itself (at most its length and a margin), and for the
    /// process to be continued.
    pub fn wait(mut self, seconds: f64) -> Result<(), ProcError> {
        let mut i = self.0.take().expect("present until waited for");
        i.0.wait(Duration::from_secs_f64(seconds) + SETUP)?;
        Ok(())
    }
}

/// Every UDP datagram to process `pid`'s unicast ports of ROS domain `domain` dropped, until
/// stopped or `limit`: the process runs on but hears nothing, and what reliable writers sent it
/// meanwhile is repaired, in order, once the block ends.
pub struct Block(Option<Injector>);

impl Block {
    /// Starts the block and returns once the rule is in place.
    pub fn start(pid: u32, domain: u16, limit: Duration) -> Result<Block, ProcError> {
        let args = [
            pid.to_string(),
            limit.as_secs().max(1).to_string(),
            "--domain".into(),
            domain.to_string(),
        ];
        Injector::start("block.sh", &args, "the block rule in place").map(|i| Block(Some(i)))
    }

    /// Ends the block; how many datagrams it dropped.
    pub fn stop(mut self) -> Result<u64, ProcError> {
        let last = self.0.take().expect("present until stopped").stop()?;
        Ok(last["dropped"].as_u64().unwrap_or(0))
    }
}
