//! `--record`: recording evaluations as rosbag2 bags (`trial --record DIR` and
//! `evolve --record best|improvements|all`).
//!
//! Recording re-runs an evaluation in process with a [`BagRecorder`]: an evaluation is a
//! pure function of (genome, task, experiment seed, individual id) (§10), so the re-run is
//! the trial the GA made, and the GA itself never pays for recording.
//!
//! Signals: while a bag is being written, SIGINT and SIGTERM only set flags (signal-hook,
//! no logic in the handler); the recorder sees the flag at its next step, the runner stops,
//! and the bag is finished as a valid bag marked `complete = false` (`stopped_by`). A
//! second signal exits at once (the bag stays `.partial`). Outside a recording (`evolve`
//! between recordings) the signals keep their default action. SIGKILL cannot be caught: the
//! bag being written stays under `<name>.partial/`; finished bags are never touched.

mod signals;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{bail, Context};
use arena_sim_node::Task;
use evolver::evaluator::{Evaluator, Job};
use evolver::ga::{better, Ga, GaConfig};
use evolver::reading::Reading;
use evolver::runner::{evaluate_in, Evaluation};
use evolver::EvolverError;
use evolver_record::bag_recorder::{BagRecorder, TrialInfo};
use rayon::prelude::*;
use snn_controller_node::genome::Genome;

pub use signals::SignalStop;

/// `trial --record DIR`: [`evaluate_recorded_with`] with SIGINT / SIGTERM handled for the
/// whole recording.
#[allow(clippy::too_many_arguments)]
pub fn evaluate_recorded(
    genome: &Genome,
    task: Task,
    experiment_seed: u64,
    individual: u64,
    reading: &Reading,
    dir: &Path,
    source: &str,
) -> anyhow::Result<(Evaluation, u64)> {
    let signals = SignalStop::install()?;
    let _recording = signals.guard();
    evaluate_recorded_with(
        genome,
        task,
        experiment_seed,
        individual,
        reading,
        dir,
        source,
        Some(&signals),
        RecordRuns::All,
    )
}

/// Evaluates `genome` as [`evaluate_in`] does under `reading` (written into the bag's
/// metadata) and records every message into the bag folder
/// `dir` (written as `<dir>.partial/` and renamed when complete). With `signals` (inside a
/// [`SignalStop::guard`]), a SIGINT or SIGTERM finishes the bag as incomplete and returns an
/// error naming the signal. `runs` chooses the runs whose messages are written. Returns the
/// evaluation and the finished bag's message count.
#[allow(clippy::too_many_arguments)]
pub fn evaluate_recorded_with(
    genome: &Genome,
    task: Task,
    experiment_seed: u64,
    individual: u64,
    reading: &Reading,
    dir: &Path,
    source: &str,
    signals: Option<&SignalStop>,
    runs: RecordRuns,
) -> anyhow::Result<(Evaluation, u64)> {
    let info = TrialInfo {
        task,
        genome: genome.clone(),
        experiment_seed,
        individual,
        source: source.to_string(),
        reading: *reading,
    };
    let mut recorder = BagRecorder::create(dir, info)
        .with_context(|| format!("cannot start bag {}", dir.display()))?;
    if runs == RecordRuns::First {
        recorder = recorder.first_runs(1);
    }
    if let Some(s) = signals {
        recorder = recorder.with_stop(Arc::clone(&s.stop));
    }
    match evaluate_in(
        genome,
        task,
        experiment_seed,
        individual,
        reading,
        &mut recorder,
    ) {
        Ok(eval) => {
            let summary = recorder
                .finish()
                .with_context(|| format!("cannot finish bag {}", dir.display()))?;
            Ok((eval, summary.message_count))
        }
        Err(EvolverError::Stopped { .. }) => {
            let reason = signals.and_then(SignalStop::caught).unwrap_or("signal");
            let summary = recorder
                .finish_stopped(reason)
                .with_context(|| format!("cannot finish bag {}", dir.display()))?;
            bail!(
                "stopped by {reason}: bag {} finished with {} messages, marked incomplete",
                summary.dir.display(),
                summary.message_count
            )
        }
        Err(e) => Err(e).with_context(|| format!("while recording bag {}", dir.display())),
    }
}

/// Records the evaluation of `genome` from `worker`'s pair into the bag folder `dir` (see
/// `evolver_graph::record`). With `signals` (inside a [`SignalStop::guard`]), a SIGINT
/// or SIGTERM finishes the bag, incomplete, after the run under way, and returns an error
/// naming the signal. Returns the evaluation and the bag's message count.
#[allow(clippy::too_many_arguments)]
pub fn record_from_graph(
    worker: &mut evolver_graph::Worker,
    genome: &Genome,
    task: Task,
    experiment_seed: u64,
    individual: u64,
    reading: &Reading,
    dir: &Path,
    source: &str,
    signals: Option<&SignalStop>,
) -> anyhow::Result<(Evaluation, u64)> {
    let info = TrialInfo {
        task,
        genome: genome.clone(),
        experiment_seed,
        individual,
        source: format!("{source} (from the graph, {})", worker.namespace()),
        reading: *reading,
    };
    let reason = || {
        signals
            .and_then(SignalStop::caught)
            .unwrap_or("signal")
            .to_string()
    };
    let stop = signals.map(|s| s.stop.as_ref());
    let recording = evolver_graph::record_bag(worker, dir, &info, stop, reason)
        .with_context(|| format!("while recording bag {} from the graph", dir.display()))?;
    let summary = recording.summary;
    match recording.evaluation {
        Some(eval) => Ok((eval, summary.message_count)),
        None => bail!(
            "stopped by {}: bag {} finished with {} messages, marked incomplete",
            reason(),
            summary.dir.display(),
            summary.message_count
        ),
    }
}

/// Where `evolve --record` re-runs an evaluation into a bag: in process, or over the graph
/// (`--backend graph`: the first worker pair, recorded from its topics between batches, when
/// the pair is idle).
pub enum Rerun {
    /// Re-run in process ([`evaluate_recorded_with`]).
    InProcess,
    /// Re-run on this pair and record what it publishes ([`record_from_graph`]).
    Graph(Box<evolver_graph::Worker>),
}

impl std::fmt::Debug for Rerun {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Rerun::InProcess => f.write_str("InProcess"),
            Rerun::Graph(w) => write!(f, "Graph({})", w.namespace()),
        }
    }
}

impl Rerun {
    /// Records evaluation (`genome`, `task`, `seed`, `individual`) under `reading` into `dir`.
    #[allow(clippy::too_many_arguments)]
    fn record(
        &mut self,
        genome: &Genome,
        task: Task,
        seed: u64,
        individual: u64,
        reading: &Reading,
        dir: &Path,
        mode: RecordMode,
        signals: Option<&SignalStop>,
    ) -> anyhow::Result<()> {
        match self {
            Rerun::Graph(worker) => {
                let mode = format!("{mode:?}").to_lowercase();
                let source = format!("evolver_node evolve --backend graph --record {mode}");
                record_from_graph(
                    worker, genome, task, seed, individual, reading, dir, &source, signals,
                )?;
            }
            Rerun::InProcess => {
                record_in_process(genome, task, seed, individual, reading, dir, mode, signals)?;
            }
        }
        Ok(())
    }
}

/// `evolve --record MODE`'s in-process re-run of one evaluation into the bag `dir`.
#[allow(clippy::too_many_arguments)]
fn record_in_process(
    genome: &Genome,
    task: Task,
    seed: u64,
    individual: u64,
    reading: &Reading,
    dir: &Path,
    mode: RecordMode,
    signals: Option<&SignalStop>,
) -> anyhow::Result<()> {
    let mode = format!("{mode:?}").to_lowercase();
    let source = format!("evolver_node evolve --record {mode} (in process, re-run)");
    evaluate_recorded_with(
        genome,
        task,
        seed,
        individual,
        reading,
        dir,
        &source,
        signals,
        RecordRuns::All,
    )?;
    Ok(())
}

/// Which runs of an evaluation a bag holds the messages of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum RecordRuns {
    /// Every run (T-maze: run 0 and its retests).
    #[default]
    All,
    /// Run 0 only; the retests are still evaluated and listed in the metadata.
    First,
}

/// `evolver_node record`: one evaluation into a bag, as `trial --record`, with a choice of
/// runs (a T-maze bag of run 0 alone is a sixth of the whole evaluation's).
#[derive(Debug, clap::Args)]
pub struct RecordArgs {
    /// The task: phototaxis or tmaze.
    #[arg(long)]
    pub task: Task,
    /// Genome JSON file.
    #[arg(long)]
    pub genome: PathBuf,
    /// Experiment seed (with the individual id it sets every trial seed, §10).
    #[arg(long)]
    pub seed: u64,
    /// Individual id (as in the GA; feeds the trial seeds).
    #[arg(long, default_value_t = 0)]
    pub individual: u64,
    /// Runs whose messages are written: all, or first (run 0 only).
    #[arg(long, value_enum, default_value_t = RecordRuns::All)]
    pub runs: RecordRuns,
    /// The bag folder to write (must not exist).
    pub dir: PathBuf,
}

/// Runs `record`: prints the evaluation as `trial` does (JSON) after the bag is finished.
pub fn run(args: RecordArgs) -> anyhow::Result<()> {
    let genome = super::files::load_genome(&args.genome)?;
    let signals = SignalStop::install()?;
    let _recording = signals.guard();
    let source = format!("evolver_node record --runs {:?} (in process)", args.runs).to_lowercase();
    let (eval, messages) = evaluate_recorded_with(
        &genome,
        args.task,
        args.seed,
        args.individual,
        &Reading::spec(),
        &args.dir,
        &source,
        Some(&signals),
        args.runs,
    )?;
    eprintln!("recorded {messages} messages to {}", args.dir.display());
    let report = serde_json::json!({
        "task": args.task.as_str(), "synapse": genome.synapse.as_str(), "seed": args.seed,
        "individual": args.individual, "fitness": eval.fitness, "solved": eval.solved,
        "steps": eval.steps(), "runs": eval.runs,
    });
    super::say(format_args!("{}", serde_json::to_string_pretty(&report)?));
    Ok(())
}

/// `evolve --record`: which evaluations become bags under `OUT/bags/`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum RecordMode {
    /// No bags.
    #[default]
    None,
    /// The final best individual's evaluation, re-run after the GA ends: `best_ind<ID>`.
    Best,
    /// Each time the best-so-far improves (generation 0 included): `gen<G>_ind<ID>`.
    Improvements,
    /// Every evaluation, re-run after its batch: `ind<ID>` (big: a T-maze bag with retests
    /// is a few MB, and an experiment makes thousands of evaluations).
    All,
}

/// What `evolve` records and where; see [`RecordMode`].
#[derive(Debug)]
pub struct EvolveRecording {
    mode: RecordMode,
    dir: PathBuf,
    task: Task,
    seed: u64,
    reading: Reading,
    best_so_far: Option<f64>,
    signals: Option<SignalStop>,
    rerun: Rerun,
}

impl EvolveRecording {
    /// Prepares `out/bags/` (unless `mode` is none) and the signal flags; bags are re-run as
    /// `rerun` says.
    pub fn new(
        mode: RecordMode,
        out: &Path,
        ga: &GaConfig,
        rerun: Rerun,
    ) -> anyhow::Result<EvolveRecording> {
        let dir = evolver::run_folder::RunFolder::new(out).bags();
        let signals = if mode == RecordMode::None {
            None
        } else {
            std::fs::create_dir_all(&dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
            Some(SignalStop::install()?)
        };
        if mode == RecordMode::All {
            eprintln!("warning: --record all writes one bag per evaluation into {} (several GB for a full run)", dir.display());
        }
        Ok(EvolveRecording {
            mode,
            dir,
            task: ga.task,
            seed: ga.seed,
            reading: ga.reading,
            best_so_far: None,
            signals,
            rerun,
        })
    }

    fn record(&mut self, genome: &Genome, individual: u64, name: &str) -> anyhow::Result<()> {
        let _recording = self.signals.as_ref().map(SignalStop::guard);
        self.rerun.record(
            genome,
            self.task,
            self.seed,
            individual,
            &self.reading,
            &self.dir.join(name),
            self.mode,
            self.signals.as_ref(),
        )
    }

    /// Wraps the GA's evaluator so that `--record all` records every evaluation (the graph
    /// re-run, if any, moves into the wrapper).
    pub fn evaluator<E: Evaluator>(&mut self, inner: E) -> RecordingEvaluator<E> {
        let all = (self.mode == RecordMode::All).then(|| {
            let rerun = std::mem::replace(&mut self.rerun, Rerun::InProcess);
            (self.dir.clone(), self.signals.clone(), rerun, self.reading)
        });
        RecordingEvaluator { inner, all }
    }

    /// Call after generation 0 and after every step: records a new best-so-far.
    pub fn after_generation<E: Evaluator>(&mut self, ga: &Ga<E>) -> anyhow::Result<()> {
        let best = ga.best();
        let improved = self
            .best_so_far
            .is_none_or(|b| better(self.task, best.evaluation.fitness, b));
        if improved {
            self.best_so_far = Some(best.evaluation.fitness);
            if self.mode == RecordMode::Improvements {
                self.record(
                    &best.genome,
                    best.id,
                    &format!("gen{:05}_ind{}", ga.generation(), best.id),
                )?;
            }
        }
        Ok(())
    }

    /// Call after the GA ends: `--record best` records the final best.
    pub fn finish<E: Evaluator>(&mut self, ga: &Ga<E>) -> anyhow::Result<()> {
        if self.mode == RecordMode::Best {
            let best = ga.best();
            self.record(&best.genome, best.id, &format!("best_ind{}", best.id))?;
        }
        Ok(())
    }
}

/// An [`Evaluator`] that passes every batch to `inner` and, for `--record all`, then
/// re-runs each job into its own bag: in process in parallel, or one after another on the
/// graph pair.
pub struct RecordingEvaluator<E> {
    inner: E,
    all: Option<(PathBuf, Option<SignalStop>, Rerun, Reading)>,
}

impl<E: Evaluator> RecordingEvaluator<E> {
    fn record(&mut self, jobs: &[Job<'_>], task: Task, seed: u64) -> Result<(), EvolverError> {
        let Some((dir, signals, rerun, reading)) = &mut self.all else {
            return Ok(());
        };
        let _recording = signals.as_ref().map(SignalStop::guard);
        let bag = |j: &Job<'_>| dir.join(format!("ind{:06}", j.individual));
        let failed = match rerun {
            Rerun::InProcess => jobs.par_iter().find_map_any(|j| {
                record_in_process(
                    j.genome,
                    task,
                    seed,
                    j.individual,
                    reading,
                    &bag(j),
                    RecordMode::All,
                    signals.as_ref(),
                )
                .err()
            }),
            graph => jobs.iter().find_map(|j| {
                graph
                    .record(
                        j.genome,
                        task,
                        seed,
                        j.individual,
                        reading,
                        &bag(j),
                        RecordMode::All,
                        signals.as_ref(),
                    )
                    .err()
            }),
        };
        match failed {
            None => Ok(()),
            Some(e) => Err(EvolverError::Record {
                recorder: "bag",
                path: Some(dir.clone()),
                source: std::io::Error::other(format!("{e:#}")),
            }),
        }
    }
}

impl<E: Evaluator> Evaluator for RecordingEvaluator<E> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn evaluate(
        &mut self,
        genome: &Genome,
        task: Task,
        seed: u64,
        individual: u64,
    ) -> Result<Evaluation, EvolverError> {
        let eval = self.inner.evaluate(genome, task, seed, individual)?;
        self.record(&[Job { genome, individual }], task, seed)?;
        Ok(eval)
    }
    fn evaluate_batch(
        &mut self,
        jobs: &[Job<'_>],
        task: Task,
        seed: u64,
    ) -> Result<Vec<Evaluation>, EvolverError> {
        let evals = self.inner.evaluate_batch(jobs, task, seed)?;
        self.record(jobs, task, seed)?;
        Ok(evals)
    }
}
