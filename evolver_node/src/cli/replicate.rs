//! `evolver_node replicate`: the paper's whole study (§9), every (task, synapse, repeat) run
//! on its own thread, one run per core, with a resumable checkpoint per run.
//!
//! Layout of `--out DIR`:
//! - `replication.json`: the [`ReplicationConfig`], written first; a later command with a
//!   different config is refused;
//! - `runs/<task>-<synapse>-<rr>/`: what `evolve` writes (`generations.csv`,
//!   `best_genome.json`, `population.json`, `summary.json`) plus `timing.json` (wall time
//!   and robot steps). `summary.json` is written last, atomically: a run is complete when it
//!   exists. On resume complete runs are skipped and incomplete directories redone;
//! - `sessions.jsonl`: per invocation (`session` = its start time and pid), a line after each
//!   run it finishes and a final one (`final: true`), each with the runs done, the wall
//!   seconds so far and the robot steps: a session that is killed still counts up to its
//!   last finished run (`report` takes each session's last line).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Instant;

use anyhow::{bail, Context};
use arena_sim_node::Task;
use clap::Args;
use evolver_node::ga::Ga;
use evolver_node::mutation::NodeRule;
use evolver_node::replicate::{CountingEvaluator, ReplicationConfig, RunSpec, SerialEvaluator};
use indicatif::{ProgressBar, ProgressStyle};
use snn_controller_node::genome::SynapseType;

use super::evolve::write_results;
use super::files::write_atomic;
use super::ReadingArgs;

/// The manifest's file name.
pub const MANIFEST: &str = "replication.json";

/// Arguments of `replicate`.
#[derive(Debug, Args)]
pub struct ReplicateArgs {
    /// Tasks, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [Task::Phototaxis, Task::TMaze])]
    pub tasks: Vec<Task>,
    /// Synapse types, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = SynapseType::ALL)]
    pub synapses: Vec<SynapseType>,
    /// Repeats per (task, synapse) (default 30; --quick 3).
    #[arg(long)]
    pub repeats: Option<u32>,
    /// Population size (default 100; --quick 20).
    #[arg(long)]
    pub population: Option<usize>,
    /// Phototaxis generations (default 1000; --quick 20).
    #[arg(long)]
    pub phototaxis_generations: Option<u64>,
    /// T-maze generations (default 500; --quick 10).
    #[arg(long)]
    pub tmaze_generations: Option<u64>,
    /// Node event rule (§8a).
    #[arg(long, default_value_t = NodeRule::Text)]
    pub node_rule: NodeRule,
    /// Replication seed; each run's seed is derived from it (see `run_seed`).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Runs at a time (default: the number of cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// A small preset (3 repeats, population 20, 20/10 generations) that runs in minutes.
    #[arg(long)]
    pub quick: bool,
    /// Output directory (new, empty, or a replication of the same config to resume).
    #[arg(long)]
    pub out: PathBuf,
    /// The reading of the paper's open choices (a resume under another one is refused).
    #[command(flatten)]
    pub reading: ReadingArgs,
}

/// A validated `replicate`.
#[derive(Debug)]
pub struct ReplicateConfig {
    config: ReplicationConfig,
    jobs: usize,
    out: PathBuf,
}

impl ReplicateArgs {
    /// Builds the replication config (preset, then explicit options) and checks it.
    pub fn validate(self) -> anyhow::Result<ReplicateConfig> {
        let base = if self.quick {
            ReplicationConfig::quick(self.seed)
        } else {
            ReplicationConfig::paper(self.seed)
        };
        let config = ReplicationConfig {
            tasks: self.tasks.iter().map(Task::to_string).collect(),
            synapses: self.synapses,
            repeats: self.repeats.unwrap_or(base.repeats),
            population: self.population.unwrap_or(base.population),
            phototaxis_generations: self
                .phototaxis_generations
                .unwrap_or(base.phototaxis_generations),
            tmaze_generations: self.tmaze_generations.unwrap_or(base.tmaze_generations),
            node_rule: self.node_rule,
            reading: self.reading.reading,
            ..base
        };
        config.validate()?;
        let cores = std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1);
        let jobs = self.jobs.unwrap_or(cores);
        if jobs == 0 {
            bail!("--jobs must be at least 1");
        }
        Ok(ReplicateConfig {
            config,
            jobs,
            out: self.out,
        })
    }
}

/// Creates `out` with its manifest, or checks that the manifest there is this config.
fn open_replication(out: &Path, config: &ReplicationConfig) -> anyhow::Result<()> {
    let manifest = out.join(MANIFEST);
    if manifest.exists() {
        let text = fs::read_to_string(&manifest)
            .with_context(|| format!("cannot read {}", manifest.display()))?;
        let existing: ReplicationConfig = serde_json::from_str(&text)
            .with_context(|| format!("{} is not a replication manifest", manifest.display()))?;
        if existing.reading != config.reading {
            bail!(
                "{} holds a replication under the reading `{}`; asked for `{}`: resume it with \
                 --reading {}, or choose another --out",
                out.display(),
                existing.reading,
                config.reading,
                existing.reading
            );
        }
        if &existing != config {
            bail!(
                "{} holds a replication with a different config; resume it with the command that \
                 started it, or choose another --out.\n  there: {}\n  asked: {}",
                out.display(),
                serde_json::to_string(&existing)?,
                serde_json::to_string(config)?
            );
        }
        return Ok(());
    }
    if out.exists() {
        if !out.is_dir() {
            bail!("--out {} exists and is not a directory", out.display());
        }
        if fs::read_dir(out)?.next().is_some() {
            bail!(
                "--out {} is not empty and holds no {MANIFEST}; choose a new or empty directory",
                out.display()
            );
        }
    }
    fs::create_dir_all(out.join("runs"))
        .with_context(|| format!("cannot create {}", out.display()))?;
    write_atomic(
        &manifest,
        (serde_json::to_string_pretty(config)? + "\n").as_bytes(),
    )
}

/// The runs still to do; incomplete run directories (no `summary.json`) are deleted.
fn pending_runs(out: &Path, plan: Vec<RunSpec>) -> anyhow::Result<Vec<RunSpec>> {
    let mut pending = Vec::new();
    for run in plan {
        let dir = out.join("runs").join(run.name());
        if dir.join("summary.json").exists() {
            continue;
        }
        if dir.exists() {
            fs::remove_dir_all(&dir)
                .with_context(|| format!("cannot remove incomplete run {}", dir.display()))?;
        }
        pending.push(run);
    }
    Ok(pending)
}

/// The relative cost of one evaluation, for the progress bar and ETA only: a T-maze
/// controller that reaches R1 takes up to six 8000-step runs, a phototaxis one a single run
/// that usually stops at the goal.
fn cost(run: &RunSpec) -> u64 {
    let per_evaluation = match run.task {
        Task::Phototaxis => 1,
        Task::TMaze => 6,
    };
    run.evaluations() * per_evaluation
}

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
    Failed {
        name: String,
        error: String,
    },
}

/// Runs the replication (or resumes it).
pub fn run(config: ReplicateConfig) -> anyhow::Result<()> {
    let started = Instant::now();
    let out = config.out.clone();
    open_replication(&out, &config.config)?;
    let plan = config.config.plan();
    let total = plan.len();
    let pending = pending_runs(&out, plan)?;
    let already = total - pending.len();
    eprintln!(
        "replicate: {total} runs in {}, {already} already complete, {} to do on {} threads",
        out.display(),
        pending.len(),
        config.jobs
    );
    let total_cost: u64 = pending.iter().map(cost).sum();
    let pending = Arc::new(pending);
    let next = Arc::new(AtomicUsize::new(0));
    let (tx, rx) = mpsc::channel::<Event>();
    let workers: Vec<_> = (0..config.jobs.min(pending.len()))
        .map(|_| {
            let (pending, next, tx, out) = (
                Arc::clone(&pending),
                Arc::clone(&next),
                tx.clone(),
                out.clone(),
            );
            std::thread::spawn(move || loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some(run) = pending.get(k) else { break };
                let _ = tx.send(Event::Started);
                let result = run_one(&out, run, &tx);
                let event = match result {
                    Ok((line, steps)) => Event::Finished {
                        name: run.name(),
                        line,
                        steps,
                    },
                    Err(e) => Event::Failed {
                        name: run.name(),
                        error: format!("{e:#}"),
                    },
                };
                let _ = tx.send(event);
            })
        })
        .collect();
    drop(tx);
    let session_id = format!(
        "{}-{}",
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs()),
        std::process::id()
    );
    let log_session = |done: usize, steps: u64, last: bool| -> anyhow::Result<()> {
        let line = serde_json::json!({
            "session": session_id, "final": last,
            "runs_total": total, "runs_complete_before": already, "runs_complete_after": done,
            "jobs": config.jobs, "wall_seconds": started.elapsed().as_secs_f64(), "robot_steps": steps,
        });
        let mut log = fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(out.join("sessions.jsonl"))?;
        writeln!(log, "{line}")?;
        Ok(())
    };
    let bar = ProgressBar::new(total_cost.max(1));
    let style = ProgressStyle::with_template(
        "{elapsed_precise} [{bar:30}] {percent}% ETA {eta_precise} {msg}",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar())
    .progress_chars("=> ");
    bar.set_style(style);
    let (mut done, mut running, mut failed, mut steps, mut progress) =
        (already, 0usize, Vec::new(), 0u64, 0u64);
    let status =
        |done: usize, running: usize| format!("runs done {done}/{total}, running {running}");
    bar.set_message(status(done, running));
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
                bar.suspend(|| {
                    eprintln!("[{elapsed:>7.0} s] {done}/{total} done, {running} running, ETA {eta:.0} s: {name} {line}")
                });
                log_session(done, steps, false)?;
            }
            Event::Failed { name, error } => {
                running -= 1;
                bar.suspend(|| eprintln!("run {name} failed: {error}"));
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
    eprintln!("replicate: {done}/{total} runs complete in {}; this session {wall:.1} s, {steps} robot steps", out.display());
    if !failed.is_empty() {
        bail!("{} runs failed: {}", failed.len(), failed.join(", "));
    }
    Ok(())
}

/// One GA run into `out/runs/<name>/`, writing what `evolve` writes; returns a one-line
/// summary and the robot steps it took.
fn run_one(out: &Path, run: &RunSpec, tx: &mpsc::Sender<Event>) -> anyhow::Result<(String, u64)> {
    let started = Instant::now();
    let dir = out.join("runs").join(run.name());
    fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let per_evaluation = cost(run) / run.evaluations().max(1);
    let evaluator = CountingEvaluator::new(SerialEvaluator::new(run.ga.reading));
    let counts = evaluator.counts();
    let mut ga = Ga::new(run.ga.clone(), evaluator)?;
    let _ = tx.send(Event::Generation {
        cost: run.ga.population as u64 * per_evaluation,
    });
    let mut rows = vec![ga.stats().csv_row()];
    while ga.generation() < run.ga.generations {
        rows.push(ga.step()?.csv_row());
        let _ = tx.send(Event::Generation {
            cost: 2 * per_evaluation,
        });
    }
    let stats = ga.stats();
    let steps = counts.robot_steps();
    let wall = started.elapsed().as_secs_f64();
    let timing = serde_json::json!({ "wall_seconds": wall, "robot_steps": steps, "steps_per_second": steps as f64 / wall.max(1e-9) });
    write_results(&dir, &ga, &rows, &[("timing.json", timing)])?;
    let first = ga
        .first_solved()
        .map(|g| g.to_string())
        .unwrap_or_else(|| "never".into());
    Ok((
        format!("{wall:.0} s, best {:.1}, first solved {first}", stats.best),
        steps,
    ))
}

#[cfg(test)]
mod tests {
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

    /// Complete runs (summary.json present) are kept, incomplete directories deleted.
    #[test]
    fn incomplete_runs_are_redone() {
        let dir = tempfile::tempdir().unwrap();
        let config = ReplicationConfig {
            repeats: 1,
            tasks: vec!["tmaze".into()],
            ..ReplicationConfig::quick(1)
        };
        let plan = config.plan();
        let runs = dir.path().join("runs");
        fs::create_dir_all(runs.join(plan[0].name())).unwrap();
        fs::write(runs.join(plan[0].name()).join("summary.json"), "{}").unwrap();
        fs::create_dir_all(runs.join(plan[1].name())).unwrap();
        fs::write(runs.join(plan[1].name()).join("generations.csv"), "partial").unwrap();
        let pending = pending_runs(dir.path(), plan.clone()).unwrap();
        assert_eq!(pending, plan[1..].to_vec());
        assert!(!runs.join(plan[1].name()).exists());
    }
}
