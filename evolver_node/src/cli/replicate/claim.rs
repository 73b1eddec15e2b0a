//! Claims: how many `replicate` processes, on one host or many sharing a filesystem, never
//! make the same run at once.
//!
//! A run `runs/<name>/` is claimed by creating `runs/<name>.claim` with `O_EXCL`
//! (`create_new`), which exactly one process can win, also over NFS v3+ and Lustre. The file
//! holds one JSON line (host, pid, a token unique to the claim, the claim time); while the
//! run is made a heartbeat thread sets the file's modification time every
//! [`ClaimTimes::heartbeat`]. A claim whose modification time is older than
//! [`ClaimTimes::stale`] was left by a process that died without releasing it (SIGKILL, a
//! lost node): another process takes it over by renaming it aside (atomic: one winner),
//! checking that what it moved is still stale, and claiming afresh; the run is then made
//! again from its start. The hosts' clocks must agree to well within `stale` (NTP).
//!
//! A holder whose claim was taken over (its heartbeats stopped for longer than `stale`, e.g.
//! a suspended job) notices at its next heartbeat ([`Claim::lost`]) and drops its run.

use std::fs;
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::thread::JoinHandle;
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use anyhow::Context;

/// How long a claim lives without a heartbeat, and how often the holder beats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ClaimTimes {
    /// A claim not refreshed for this long is stale and may be taken over.
    pub stale: Duration,
    /// The holder refreshes its claim this often (a tenth of `stale`, 1 s to 60 s).
    pub heartbeat: Duration,
}

impl ClaimTimes {
    /// Times for a staleness of `stale`.
    pub fn new(stale: Duration) -> ClaimTimes {
        ClaimTimes {
            stale,
            heartbeat: (stale / 10).clamp(Duration::from_secs(1), Duration::from_secs(60)),
        }
    }
}

/// This process, as it signs its claims.
#[derive(Debug, Clone)]
pub struct Owner {
    /// Host name.
    pub host: String,
    /// Process id.
    pub pid: u32,
}

impl Owner {
    /// This process.
    pub fn this_process() -> Owner {
        Owner {
            host: this_host().to_owned(),
            pid: std::process::id(),
        }
    }
}

/// This machine's host name, read once (`/proc/sys/kernel/hostname`, else `$HOSTNAME`).
fn this_host() -> &'static str {
    static HOST: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    HOST.get_or_init(|| {
        fs::read_to_string("/proc/sys/kernel/hostname")
            .ok()
            .or_else(|| std::env::var("HOSTNAME").ok())
            .map(|h| h.trim().to_owned())
            .filter(|h| !h.is_empty())
            .unwrap_or_else(|| "unknown-host".into())
    })
}

/// The claim file of run `name` in `runs`.
pub fn claim_path(runs: &Path, name: &str) -> PathBuf {
    runs.join(format!("{name}.claim"))
}

/// What trying to claim a run gave.
#[derive(Debug)]
pub enum Attempt {
    /// This process holds the run now.
    Claimed(Claim),
    /// Another process holds it, with a fresh claim.
    Held(Holder),
}

/// Who holds a claim, as its file says.
#[derive(Debug, Clone, PartialEq)]
pub struct Holder {
    /// `host:pid` (or `?` while the file is being written).
    pub by: String,
    /// Time since its last heartbeat.
    pub age: Duration,
    /// The holding process, when the file names it.
    pub process: Option<(String, u32)>,
}

impl Holder {
    /// Whether the claim may be taken over by `owner`: its heartbeat stopped for `stale`,
    /// or its holder is a process of `owner`'s own host that no longer exists (a
    /// `replicate` killed on this machine need not be waited out). A pid reused since reads
    /// as alive, so that case falls back to the staleness.
    pub fn may_be_taken_by(&self, owner: &Owner, stale: Duration) -> bool {
        self.age >= stale
            || self.process.as_ref().is_some_and(|(host, pid)| {
                *host == owner.host
                    && owner.host == this_host()
                    && *pid != owner.pid
                    && !Path::new("/proc").join(pid.to_string()).exists()
            })
    }
}

/// Reads who holds `path`, if it exists.
pub fn holder(path: &Path) -> anyhow::Result<Option<Holder>> {
    let modified = match fs::metadata(path) {
        Ok(m) => m.modified()?,
        Err(e) if e.kind() == ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    let text = fs::read_to_string(path).unwrap_or_default();
    let process = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| {
            Some((
                v["host"].as_str()?.to_owned(),
                u32::try_from(v["pid"].as_u64()?).ok()?,
            ))
        });
    let by = process
        .as_ref()
        .map_or_else(|| "?".into(), |(host, pid)| format!("{host}:{pid}"));
    let age = SystemTime::now()
        .duration_since(modified)
        .unwrap_or_default();
    Ok(Some(Holder { by, age, process }))
}

/// Claims `path` for `owner`, taking over a stale claim; `took_over` is told whose.
pub fn try_claim(
    path: &Path,
    owner: &Owner,
    times: ClaimTimes,
    took_over: &mut dyn FnMut(&Holder),
) -> anyhow::Result<Attempt> {
    let now = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap_or_default();
    let token = format!("{}-{}-{}", owner.host, owner.pid, now.as_nanos());
    // Up to three rounds: another after a stale claim was moved aside (or vanished).
    for _ in 0..3 {
        match fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(path)
        {
            Ok(mut file) => {
                let line = serde_json::json!({
                    "host": owner.host, "pid": owner.pid, "token": token,
                    "claimed_unix": now.as_secs(),
                });
                file.write_all(format!("{line}\n").as_bytes())
                    .and_then(|()| file.sync_all())
                    .with_context(|| format!("cannot write claim {}", path.display()))?;
                return Ok(Attempt::Claimed(Claim::start(path, token, times)));
            }
            Err(e) if e.kind() == ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e).with_context(|| format!("cannot create {}", path.display())),
        }
        let Some(held) = holder(path)? else { continue };
        if !held.may_be_taken_by(owner, times.stale) {
            return Ok(Attempt::Held(held));
        }
        // Stale: move it aside (one process wins the rename), then make sure what was moved
        // is the stale claim and not a fresh one made since.
        let aside = path.with_extension(format!("claim.stale-{token}"));
        match fs::rename(path, &aside) {
            Ok(()) => {}
            Err(e) if e.kind() == ErrorKind::NotFound => continue,
            Err(e) => return Err(e).with_context(|| format!("cannot move {}", path.display())),
        }
        let moved = holder(&aside)?;
        match moved {
            Some(m) if !m.may_be_taken_by(owner, times.stale) => {
                // A fresh claim: put it back (a link fails if a third process claimed since).
                let _ = fs::hard_link(&aside, path);
                let _ = fs::remove_file(&aside);
                return Ok(Attempt::Held(m));
            }
            Some(m) => {
                let _ = fs::remove_file(&aside);
                took_over(&m);
            }
            None => {}
        }
    }
    // Three rounds lost to other processes: report whoever holds it now.
    let by = holder(path)?.unwrap_or(Holder {
        by: "?".into(),
        age: Duration::ZERO,
        process: None,
    });
    Ok(Attempt::Held(by))
}

/// Removes the claim left on a run that is already complete, when its holder died between
/// renaming the run into place and releasing the claim (a SIGKILL at that instant): nothing
/// would ever release it. A claim that may not be taken over (its holder is alive, or of
/// another host and still fresh) is left alone: that holder releases it itself. Returns
/// whose claim was removed.
pub fn clear_left_over(
    path: &Path,
    owner: &Owner,
    stale: Duration,
) -> anyhow::Result<Option<Holder>> {
    let Some(held) = holder(path)? else {
        return Ok(None);
    };
    if !held.may_be_taken_by(owner, stale) {
        return Ok(None);
    }
    match fs::remove_file(path) {
        Ok(()) => Ok(Some(held)),
        Err(e) if e.kind() == ErrorKind::NotFound => Ok(None),
        Err(e) => Err(e).with_context(|| format!("cannot remove {}", path.display())),
    }
}

/// A held claim; its heartbeat runs until it is released (or dropped, which releases it).
#[derive(Debug)]
pub struct Claim {
    path: PathBuf,
    token: String,
    lost: Arc<AtomicBool>,
    stop: Option<mpsc::Sender<()>>,
    heartbeat: Option<JoinHandle<()>>,
}

impl Claim {
    fn start(path: &Path, token: String, times: ClaimTimes) -> Claim {
        let lost = Arc::new(AtomicBool::new(false));
        let (stop, stopped) = mpsc::channel::<()>();
        let heartbeat = {
            let (path, token, lost) = (path.to_owned(), token.clone(), Arc::clone(&lost));
            std::thread::spawn(move || {
                while let Err(mpsc::RecvTimeoutError::Timeout) =
                    stopped.recv_timeout(times.heartbeat)
                {
                    if !beat(&path, &token) {
                        lost.store(true, Ordering::SeqCst);
                        break;
                    }
                }
            })
        };
        Claim {
            path: path.to_owned(),
            token,
            lost,
            stop: Some(stop),
            heartbeat: Some(heartbeat),
        }
    }

    /// Whether another process has taken the claim over (the run must be dropped).
    pub fn lost(&self) -> bool {
        self.lost.load(Ordering::SeqCst)
    }

    /// Stops the heartbeat and removes the claim file if it is still this claim's.
    pub fn release(mut self) {
        self.release_now();
    }

    fn release_now(&mut self) {
        drop(self.stop.take());
        if let Some(h) = self.heartbeat.take() {
            let _ = h.join();
        }
        if is_ours(&self.path, &self.token) {
            let _ = fs::remove_file(&self.path);
        }
    }
}

impl Drop for Claim {
    fn drop(&mut self) {
        self.release_now();
    }
}

fn is_ours(path: &Path, token: &str) -> bool {
    fs::read_to_string(path).is_ok_and(|t| t.contains(&format!("\"token\":\"{token}\"")))
}

/// One heartbeat: the claim is still ours, and its modification time is now.
fn beat(path: &Path, token: &str) -> bool {
    is_ours(path, token)
        && fs::OpenOptions::new()
            .write(true)
            .open(path)
            .and_then(|f| f.set_modified(SystemTime::now()))
            .is_ok()
}

#[cfg(test)]
mod tests;
