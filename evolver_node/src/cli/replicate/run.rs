//! The run loop of `replicate`: worker threads take the selected runs from one queue, claim
//! each, make it in a partial folder and rename that into place; the main thread shows the
//! progress and logs the session. A run another process holds goes back to the end of the
//! queue and is tried again two seconds later, until it is complete or its claim is stale.

use std::collections::VecDeque;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{mpsc, Arc, Mutex};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use anyhow::{bail, Context};
use evolver::evaluator::{Evaluator, InProcess};
use evolver::ga::Ga;
use evolver::lanes::LaneEvaluator;
use evolver::replicate::RunSpec;
use evolver::EvolverError;
use evolver_record::rerun::RecordingStop;

use super::super::evolve::write_results;
use super::super::record::SignalStop;
use super::claim::{claim_path, clear_left_over, try_claim, Attempt, Claim, ClaimTimes, Owner};
use super::{cost, is_complete, list, open_replication, ReplicateConfig, RunEvaluator};
use evolver::run_folder::{RunTiming, SessionLine, StudyFolder};

/// How often a run another process holds is looked at again (at most; the heartbeat when
/// that is shorter): a stat of two files.
const HELD_POLL: Duration = Duration::from_secs(2);

enum Event {
    Started,
    Generation {
        cost: u64,
    },
    Finished {
        name: String,
        line: String,
        steps: u64,
    },
    /// Complete when this process came to it: another process made it.
    MadeElsewhere,
    Held {
        name: String,
        by: String,
    },
    TookOver {
        name: String,
        from: String,
    },
    Dropped {
        name: String,
        why: String,
    },
    /// A run that failed; `started` when it failed after [`Event::Started`].
    Failed {
        name: String,
        error: String,
        started: bool,
    },
}

/// A run in the queue, and when it may next be tried.
struct Queued {
    run: RunSpec,
    not_before: Instant,
    announced: bool,
}

/// What the workers share.
struct Shared {
    out: PathBuf,
    queue: Mutex<VecDeque<Queued>>,
    owner: Owner,
    claims: ClaimTimes,
    signals: SignalStop,
    evaluator: RunEvaluator,
}

/// Runs the replication (or resumes it, or fills in the selected part of it).
pub fn run(config: ReplicateConfig) -> anyhow::Result<()> {
    if config.list {
        return list(&config);
    }
    let started = Instant::now();
    let out = config.out.clone();
    open_replication(&out, &config.config)?;
    let signals = SignalStop::install()?;
    let _stop_not_kill = signals.guard();
    let total = config.config.plan().len();
    let selected = config.selected.len();
    let todo: VecDeque<Queued> = config
        .selected
        .iter()
        .filter(|(_, run)| !is_complete(&out, run))
        .map(|(_, run)| Queued {
            run: run.clone(),
            not_before: Instant::now(),
            announced: false,
        })
        .collect();
    let already = selected - todo.len();
    let owner = Owner::this_process();
    for (_, run) in config
        .selected
        .iter()
        .filter(|(_, run)| is_complete(&out, run))
    {
        let path = claim_path(&out.join("runs"), &run.name());
        if let Some(h) = clear_left_over(&path, &owner, config.claims.stale)? {
            eprintln!(
                "replicate: run {} is complete; removed the claim {} left on it",
                run.name(),
                h.by
            );
        }
    }
    eprintln!(
        "replicate: {total} runs in {}; selected {selected} ({}), {already} of them complete, \
         {} to do on {} threads",
        out.display(),
        config.selection,
        todo.len(),
        config.jobs
    );
    let total_cost: u64 = todo.iter().map(|q| cost(&q.run)).sum();
    let threads = config.jobs.min(todo.len());
    let shared = Arc::new(Shared {
        out: out.clone(),
        queue: Mutex::new(todo),
        owner,
        claims: config.claims,
        signals: signals.clone(),
        evaluator: config.evaluator,
    });
    let (tx, rx) = mpsc::channel::<Event>();
    let workers: Vec<_> = (0..threads)
        .map(|_| {
            let (shared, tx) = (Arc::clone(&shared), tx.clone());
            std::thread::spawn(move || worker(&shared, &tx))
        })
        .collect();
    drop(tx);
    let since_epoch = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .unwrap_or_default();
    let owner = &shared.owner;
    let session_id = format!("{}-{}-{}", since_epoch.as_secs(), owner.pid, owner.host);
    let log_session = |done: usize, steps: u64, last: bool| -> anyhow::Result<()> {
        let line = SessionLine {
            last: Some(last),
            host: Some(owner.host.clone()),
            jobs: config.jobs,
            robot_steps: steps,
            runs: Some(config.selection.clone()),
            runs_complete_after: done,
            runs_complete_before: already,
            runs_selected: Some(selected),
            runs_total: total,
            session: Some(session_id.clone()),
            started_unix: Some(since_epoch.as_secs_f64()),
            wall_seconds: started.elapsed().as_secs_f64(),
        }
        .to_json();
        // One write of a whole line with O_APPEND: lines of processes sharing the log do
        // not interleave.
        let mut log = fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(StudyFolder::new(&out).sessions())?;
        log.write_all(format!("{line}\n").as_bytes())?;
        Ok(())
    };
    let bar = super::super::progress_bar(
        total_cost.max(1),
        "{elapsed_precise} [{bar:30}] {percent}% ETA {eta_precise} {msg}",
    );
    let (mut done, mut running, mut failed, mut steps, mut progress) =
        (already, 0usize, Vec::new(), 0u64, 0u64);
    let status =
        |done: usize, running: usize| format!("runs done {done}/{selected}, running {running}");
    bar.set_message(status(done, running));
    let say = |text: String| bar.suspend(|| eprintln!("{text}"));
    for event in rx {
        match event {
            Event::Started => running += 1,
            Event::Generation { cost } => {
                progress += cost;
                bar.set_position(progress);
            }
            Event::Finished {
                name,
                line,
                steps: s,
            } => {
                running -= 1;
                done += 1;
                steps += s;
                let elapsed = started.elapsed().as_secs_f64();
                let eta = if progress > 0 {
                    elapsed * (total_cost.saturating_sub(progress)) as f64 / progress as f64
                } else {
                    0.0
                };
                say(format!("[{elapsed:>7.0} s] {done}/{selected} done, {running} running, ETA {eta:.0} s: {name} {line}"));
                log_session(done, steps, false)?;
            }
            Event::MadeElsewhere => done += 1,
            Event::Held { name, by } => say(format!(
                "run {name} is being made by {by}: waiting until it is complete or its claim \
                 is {} s stale",
                shared.claims.stale.as_secs()
            )),
            Event::TookOver { name, from } => say(format!(
                "run {name}: took over the stale claim of {from}; making it again from its start"
            )),
            Event::Dropped { name, why } => {
                running -= 1;
                say(format!("run {name} dropped ({why}); its claim is released"));
            }
            Event::Failed {
                name,
                error,
                started,
            } => {
                running -= usize::from(started);
                say(format!("run {name} failed: {error}"));
                failed.push(name);
            }
        }
        bar.set_message(status(done, running));
    }
    for w in workers {
        w.join()
            .map_err(|_| anyhow::anyhow!("a worker thread panicked"))?;
    }
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    log_session(done, steps, true)?;
    eprintln!(
        "replicate: {done}/{selected} selected runs complete in {}; this session {wall:.1} s, \
         {steps} robot steps",
        out.display()
    );
    if let Some(signal) = signals.caught() {
        bail!(
            "stopped by {signal}: {done}/{selected} selected runs complete, the runs in flight \
             dropped; the same command continues"
        );
    }
    if !failed.is_empty() {
        bail!("{} runs failed: {}", failed.len(), failed.join(", "));
    }
    Ok(())
}

/// A worker: claims and makes runs from the queue until it is empty or a signal came.
fn worker(shared: &Shared, tx: &mpsc::Sender<Event>) {
    let stopped = || shared.signals.caught().is_some();
    loop {
        if stopped() {
            return;
        }
        let Some(mut item) = shared.queue.lock().map_or(None, |mut q| q.pop_front()) else {
            return;
        };
        while Instant::now() < item.not_before {
            if stopped() {
                return;
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        let name = item.run.name();
        if is_complete(&shared.out, &item.run) {
            let _ = tx.send(Event::MadeElsewhere);
            continue;
        }
        let path = claim_path(&StudyFolder::new(&shared.out).runs(), &name);
        let mut took_over = |h: &super::claim::Holder| {
            let _ = tx.send(Event::TookOver {
                name: name.clone(),
                from: h.by.clone(),
            });
        };
        let claim = match try_claim(&path, &shared.owner, shared.claims, &mut took_over) {
            Ok(Attempt::Claimed(claim)) => claim,
            Ok(Attempt::Held(h)) => {
                if !item.announced {
                    let _ = tx.send(Event::Held { name, by: h.by });
                }
                item.announced = true;
                item.not_before = Instant::now() + shared.claims.heartbeat.min(HELD_POLL);
                if let Ok(mut q) = shared.queue.lock() {
                    q.push_back(item);
                }
                continue;
            }
            Err(e) => {
                let error = format!("{e:#}");
                let started = false;
                let _ = tx.send(Event::Failed {
                    name,
                    error,
                    started,
                });
                continue;
            }
        };
        // Made by another process between the check above and the claim.
        if is_complete(&shared.out, &item.run) {
            claim.release();
            let _ = tx.send(Event::MadeElsewhere);
            continue;
        }
        let _ = tx.send(Event::Started);
        let result = make_run(shared, &item.run, &claim, tx);
        claim.release();
        let _ = tx.send(match result {
            Ok(Made::Complete { line, steps }) => Event::Finished { name, line, steps },
            Ok(Made::Dropped(why)) => Event::Dropped { name, why },
            Err(e) => Event::Failed {
                name,
                error: format!("{e:#}"),
                started: true,
            },
        });
    }
}

/// What making a run gave.
enum Made {
    /// The run folder is in place: a one-line summary and the robot steps it took.
    Complete { line: String, steps: u64 },
    /// Stopped before the end (a signal, or the claim was taken over); nothing is left.
    Dropped(String),
}

/// Removes a partial run folder when dropped, unless it was renamed into place.
struct Partial(Option<PathBuf>);

impl Drop for Partial {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = fs::remove_dir_all(p);
        }
    }
}

/// One GA run under `claim`, written as `evolve` writes it into a partial folder that is
/// renamed to `runs/<name>/` once complete.
fn make_run(
    shared: &Shared,
    run: &RunSpec,
    claim: &Claim,
    tx: &mpsc::Sender<Event>,
) -> anyhow::Result<Made> {
    let started = Instant::now();
    let runs = StudyFolder::new(&shared.out).runs();
    let name = run.name();
    let dir = runs.join(&name);
    // What an earlier holder left: an incomplete folder (older versions), partial folders.
    if dir.exists() {
        fs::remove_dir_all(&dir)
            .with_context(|| format!("cannot remove incomplete run {}", dir.display()))?;
    }
    let prefix = format!(".{name}.partial-");
    for entry in fs::read_dir(&runs)?.filter_map(Result::ok) {
        if entry.file_name().to_string_lossy().starts_with(&prefix) {
            let _ = fs::remove_dir_all(entry.path());
        }
    }
    let nanos = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let partial = runs.join(format!("{prefix}{}-{nanos}", shared.owner.pid));
    fs::create_dir_all(&partial).with_context(|| format!("cannot create {}", partial.display()))?;
    let mut guard = Partial(Some(partial.clone()));
    let per_evaluation = cost(run) / run.evaluations().max(1);
    let stop = Arc::clone(shared.signals.flag());
    let evaluator: Box<dyn Evaluator> = match shared.evaluator {
        RunEvaluator::InProcess => {
            Box::new(InProcess::new(run.ga.reading).serial().with_stop(stop))
        }
        RunEvaluator::Lanes => Box::new(LaneEvaluator::new(run.ga.reading).with_stop(stop)),
    };
    let interrupted = || {
        if let Some(signal) = shared.signals.caught() {
            Some(format!("stopped by {signal}"))
        } else if claim.lost() {
            Some("its claim was taken over by another process".to_owned())
        } else {
            None
        }
    };
    // A signal fails the evaluation in progress (`InProcess::with_stop`): that error is the stop.
    let stopped = |e: EvolverError| match interrupted() {
        Some(why) => Ok(Made::Dropped(why)),
        None => Err(anyhow::Error::from(e)),
    };
    let mut ga = match Ga::new(run.ga.clone(), evaluator) {
        Ok(ga) => ga,
        Err(e) => return stopped(e),
    };
    let _ = tx.send(Event::Generation {
        cost: run.ga.population as u64 * per_evaluation,
    });
    let mut rows = vec![ga.stats()];
    while ga.generation() < run.ga.generations {
        match ga.step() {
            Ok(stats) => rows.push(stats),
            Err(e) => return stopped(e),
        }
        if let Some(why) = interrupted() {
            return Ok(Made::Dropped(why));
        }
        let _ = tx.send(Event::Generation {
            cost: 2 * per_evaluation,
        });
    }
    let stats = ga.stats();
    let steps = ga.robot_steps();
    let wall = started.elapsed().as_secs_f64();
    write_results(&partial, &ga, &rows, Some(&RunTiming::new(wall, steps)))?;
    if let Some(why) = interrupted() {
        return Ok(Made::Dropped(why));
    }
    fs::rename(&partial, &dir)
        .with_context(|| format!("cannot rename {} to {}", partial.display(), dir.display()))?;
    guard.0 = None;
    sync_dir(&runs);
    let first = ga
        .first_solved()
        .map(|g| g.to_string())
        .unwrap_or_else(|| "never".into());
    Ok(Made::Complete {
        line: format!("{wall:.0} s, best {:.1}, first solved {first}", stats.best),
        steps,
    })
}

/// Makes a rename in `dir` durable (best effort: not every filesystem syncs directories).
fn sync_dir(dir: &Path) {
    if let Ok(d) = fs::File::open(dir) {
        let _ = d.sync_all();
    }
}
