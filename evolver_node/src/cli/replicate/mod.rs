//! `evolver_node replicate`: the paper's whole study (§9), every (task, synapse, repeat) run
//! on its own thread, one run per core, with a resumable checkpoint per run; many processes,
//! on one host or many sharing a filesystem, can fill one study together.
//!
//! Layout of `--out DIR`:
//! - `replication.json`: the [`ReplicationConfig`], written first (created atomically: of
//!   processes starting together on an empty folder one writes it, the others compare); a
//!   later command with a different config is refused;
//! - `runs/<task>-<synapse>-<rr>/`: what `evolve` writes (`generations.csv`,
//!   `best_genome.json`, `population.json`, `summary.json`) plus `timing.json` (wall time
//!   and robot steps). A run is made in `runs/.<name>.partial-<token>/` and renamed into
//!   place when all its files are written, so a run folder exists only when it is complete
//!   (`summary.json` present; folders of older versions without it are redone);
//! - `runs/<name>.claim`: while a process makes a run (see `claim.rs`; stale claims of killed
//!   processes are taken over after `--claim-stale`);
//! - `sessions.jsonl`: per invocation (`session` = its start time, pid and host), a line
//!   after each run it finishes and a final one (`final: true`), each with the runs done, the
//!   start (`started_unix`), the wall seconds so far and the robot steps: a session that is
//!   killed still counts up to its last finished run (`report` takes each session's last
//!   line, and the union of the sessions' intervals, as processes may run side by side).
//!
//! Which runs a process makes: all (default), `--runs LIST`, `--shard K/N`, or, with
//! `--array-task`, the block of runs of job-array task `$SLURM_ARRAY_TASK_ID` (M =
//! `--runs-per-task` runs each: task i makes runs i·M … i·M+M−1). Runs another process holds
//! are waited for until they are complete or their claim goes stale. SIGINT / SIGTERM stop
//! the process cleanly: nothing new is started, the runs in flight are dropped (their claims
//! released, their partial folders removed), and the exit status is 1.

mod claim;
mod run;

use std::fs;
use std::io::ErrorKind;
use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::{bail, Context};
use clap::Args;
use evolver::mutation::NodeRule;
use evolver::replicate::{ReplicationConfig, RunList, RunSpec, Selection, Shard};
use snn_arena::Task;
use snn_network::genome::SynapseType;

use super::files::temp_sibling;
use super::{say, ReadingArgs};
use claim::{claim_path, holder, ClaimTimes};

pub use run::run;

/// The manifest's file name.
pub use evolver::run_folder::MANIFEST;
use evolver::run_folder::{StudyFolder, RUNS};

/// The environment variable `--array-task` reads the array index from.
pub const ARRAY_TASK_VAR: &str = "SLURM_ARRAY_TASK_ID";

/// Arguments of `replicate`.
#[derive(Debug, Args)]
#[command(after_help = "\
Plan indices: runs are numbered in plan order, repeat-major (all cells of repeat 0, then \
repeat 1, ...); `--list` prints them. Many processes (threads, hosts, job-array tasks) may \
fill one --out on a shared filesystem: each run is claimed before it is made, a claim not \
refreshed for --claim-stale seconds (its process was killed) is taken over and the run made \
again, and a complete run is never redone. Run folders do not depend on which process made \
them. Slurm: scripts/slurm/README.md.")]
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
    /// Output directory (new, empty, or a replication of the same config to resume or to
    /// fill together with other processes).
    #[arg(long)]
    pub out: PathBuf,
    /// Print the plan (or the selected part), one run a line: index, task, synapse, repeat,
    /// folder name, state in --out (complete, todo, or claimed by HOST:PID), tab-separated;
    /// then exit. Creates nothing.
    #[arg(long)]
    pub list: bool,
    /// Make only these plan indices: a comma-separated list of indices and ranges, e.g.
    /// `0-9,20`.
    #[arg(long, conflicts_with_all = ["shard", "array_task"])]
    pub runs: Option<RunList>,
    /// Make only shard K of N (K from 0): the K-th of N contiguous, nearly equal blocks of
    /// the plan.
    #[arg(long, value_name = "K/N", conflicts_with = "array_task")]
    pub shard: Option<Shard>,
    /// This process is a job-array task: read its index i from $SLURM_ARRAY_TASK_ID and make
    /// runs i·M … i·M+M−1 (M = --runs-per-task), so that `sbatch --array=3,7` redoes exactly
    /// the blocks 3 and 7.
    #[arg(long)]
    pub array_task: bool,
    /// Runs per array task (with --array-task).
    #[arg(long, value_name = "M", default_value_t = 1, requires = "array_task")]
    pub runs_per_task: usize,
    /// Seconds after which a claim whose process stopped refreshing it (killed, node lost)
    /// is taken over and its run made again; the holder refreshes it every tenth of this
    /// (1 to 60 s). Hosts' clocks must agree to well within it.
    #[arg(long, value_name = "SECS", default_value_t = 600)]
    pub claim_stale: u64,
    /// Where each run's evaluations are made: in-process (one scalar evaluation after
    /// another) or lanes (`evolver::lanes`: four at a time in the lane kernel, the same
    /// results bit for bit).
    #[arg(long, value_enum, default_value_t = RunEvaluator::InProcess)]
    pub evaluator: RunEvaluator,
    /// The reading of the paper's open choices (a resume under another one is refused).
    #[command(flatten)]
    pub reading: ReadingArgs,
}

/// The evaluators a run of `replicate` can take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RunEvaluator {
    /// `evolver::evaluator::InProcess`, serial.
    InProcess,
    /// `evolver::lanes::LaneEvaluator`.
    Lanes,
}

/// A validated `replicate`.
#[derive(Debug)]
pub struct ReplicateConfig {
    evaluator: RunEvaluator,
    config: ReplicationConfig,
    jobs: usize,
    out: PathBuf,
    /// The selected runs (plan indices ascending) and the selection as text, for the log.
    selected: Vec<(usize, RunSpec)>,
    selection: String,
    list: bool,
    claims: ClaimTimes,
}

impl ReplicateArgs {
    /// Builds the replication config (preset, then explicit options) and checks it, with
    /// the run selection.
    pub fn validate(self) -> anyhow::Result<ReplicateConfig> {
        let index = std::env::var(ARRAY_TASK_VAR).ok();
        self.validate_with(index.as_deref())
    }

    /// [`ReplicateArgs::validate`] with the array index given (`None`: not set).
    fn validate_with(self, array_index: Option<&str>) -> anyhow::Result<ReplicateConfig> {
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
        if self.claim_stale == 0 {
            bail!("--claim-stale must be at least 1 second");
        }
        let (selection, text) = if let Some(list) = self.runs {
            let text = format!("--runs {list}");
            (Selection::Runs(list), text)
        } else if let Some(shard) = self.shard {
            (
                Selection::Shard(shard),
                format!("--shard {}/{}", shard.k, shard.n),
            )
        } else if self.array_task {
            let Some(text) = array_index else {
                bail!("--array-task: ${ARRAY_TASK_VAR} is not set (is this a job-array task?)");
            };
            let index = text.trim().parse::<usize>().map_err(|_| {
                anyhow::anyhow!("--array-task: ${ARRAY_TASK_VAR} is `{text}`, not an index")
            })?;
            let per = self.runs_per_task;
            let selection = Selection::Block { index, per };
            (selection, format!("array task {index} of {per} runs"))
        } else {
            (Selection::All, "all".to_owned())
        };
        let plan = config.plan();
        let indices = selection.indices(plan.len())?;
        let selected = indices.into_iter().map(|k| (k, plan[k].clone())).collect();
        Ok(ReplicateConfig {
            evaluator: self.evaluator,
            config,
            jobs,
            out: self.out,
            selected,
            selection: text,
            list: self.list,
            claims: ClaimTimes::new(Duration::from_secs(self.claim_stale)),
        })
    }
}

/// Reads the manifest in `out`, if there is one, and refuses one of another config.
fn check_manifest(out: &Path, config: &ReplicationConfig) -> anyhow::Result<bool> {
    let manifest = out.join(MANIFEST);
    let text = match fs::read_to_string(&manifest) {
        Ok(text) => text,
        Err(e) if e.kind() == ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", manifest.display())),
    };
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
    Ok(true)
}

/// Creates `out` with its manifest, or checks that the manifest there is this config. Safe
/// when several processes start on one empty folder together: the manifest is linked into
/// place (which fails when one exists), so exactly one writes it and the others compare.
fn open_replication(out: &Path, config: &ReplicationConfig) -> anyhow::Result<()> {
    if !check_manifest(out, config)? {
        if out.exists() && !out.is_dir() {
            bail!("--out {} exists and is not a directory", out.display());
        }
        fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
        // Another process's manifest (or its temporary file) may appear at any time here.
        let foreign = fs::read_dir(out)?.filter_map(Result::ok).any(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            !(name == MANIFEST || name == RUNS || name.starts_with(&format!(".{MANIFEST}.")))
        });
        if foreign && !out.join(MANIFEST).exists() {
            bail!(
                "--out {} is not empty and holds no {MANIFEST}; choose a new or empty directory",
                out.display()
            );
        }
        let manifest = out.join(MANIFEST);
        let tmp = temp_sibling(&manifest);
        fs::write(&tmp, serde_json::to_string_pretty(config)? + "\n")
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        let linked = fs::hard_link(&tmp, &manifest);
        let _ = fs::remove_file(&tmp);
        match linked {
            Ok(()) => {}
            Err(e) if e.kind() == ErrorKind::AlreadyExists => {
                check_manifest(out, config)?;
            }
            Err(e) => {
                return Err(e).with_context(|| format!("cannot create {}", manifest.display()))
            }
        }
    }
    let runs = StudyFolder::new(out).runs();
    fs::create_dir_all(&runs).with_context(|| format!("cannot create {}", runs.display()))
}

/// A run is complete when its folder holds `summary.json` (written last).
fn is_complete(out: &Path, run: &RunSpec) -> bool {
    StudyFolder::new(out).run(&run.name()).is_complete()
}

/// The state of a run in `out`, as `--list` prints it.
fn state(out: &Path, run: &RunSpec) -> anyhow::Result<String> {
    if is_complete(out, run) {
        return Ok("complete".into());
    }
    Ok(
        match holder(&claim_path(&StudyFolder::new(out).runs(), &run.name()))? {
            Some(h) => format!("claimed by {} ({} s ago)", h.by, h.age.as_secs()),
            None => "todo".into(),
        },
    )
}

/// `--list`: the selected part of the plan with each run's state; creates nothing.
fn list(config: &ReplicateConfig) -> anyhow::Result<()> {
    check_manifest(&config.out, &config.config)?;
    for (k, run) in &config.selected {
        say(format_args!(
            "{k}\t{}\t{}\t{}\t{}\t{}",
            run.task,
            run.synapse,
            run.repeat,
            run.name(),
            state(&config.out, run)?
        ));
    }
    Ok(())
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

#[cfg(test)]
mod tests;
