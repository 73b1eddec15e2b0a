//! `evolve --record MODE`: which evaluations of a GA run become bags under `OUT/bags/`, and
//! when they are re-run ([`EvolveRecording`], [`RecordingEvaluator`]), on a [`Rerun`].

use std::path::PathBuf;
use std::str::FromStr;
use std::sync::Arc;

use evolver::evaluation::Evaluation;
use evolver::evaluator::{Evaluator, Job};
use evolver::ga::{better, Ga, GaConfig};
use evolver::reading::Reading;
use evolver::EvolverError;
use snn_arena::Task;
use snn_network::genome::Genome;

use super::{arm, evaluation_info, InProcessRerun, RecordingStop, Rerun};

/// Which evaluations `evolve` records.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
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

impl RecordMode {
    /// Every mode, in order.
    pub const ALL: [RecordMode; 4] = [
        RecordMode::None,
        RecordMode::Best,
        RecordMode::Improvements,
        RecordMode::All,
    ];

    /// What the mode records, for `--help`.
    pub fn describe(self) -> &'static str {
        match self {
            RecordMode::None => "No bags",
            RecordMode::Best => {
                "The final best individual's evaluation, re-run after the GA ends: `best_ind<ID>`"
            }
            RecordMode::Improvements => {
                "Each time the best-so-far improves (generation 0 included): `gen<G>_ind<ID>`"
            }
            RecordMode::All => {
                "Every evaluation, re-run after its batch: `ind<ID>` (big: a T-maze bag with \
                 retests is a few MB, and an experiment makes thousands of evaluations)"
            }
        }
    }

    /// The spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            RecordMode::None => "none",
            RecordMode::Best => "best",
            RecordMode::Improvements => "improvements",
            RecordMode::All => "all",
        }
    }
}

impl std::fmt::Display for RecordMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for RecordMode {
    type Err = EvolverError;
    fn from_str(text: &str) -> Result<RecordMode, EvolverError> {
        RecordMode::ALL
            .into_iter()
            .find(|m| m.as_str() == text)
            .ok_or_else(|| EvolverError::Parse {
                what: "record mode",
                text: text.to_string(),
                expected: "none, best, improvements or all",
            })
    }
}

/// What `evolve` records and where; see [`RecordMode`].
pub struct EvolveRecording {
    mode: RecordMode,
    dir: PathBuf,
    task: Task,
    seed: u64,
    reading: Reading,
    best_so_far: Option<f64>,
    stop: Option<Arc<dyn RecordingStop>>,
    rerun: Box<dyn Rerun>,
}

impl EvolveRecording {
    /// Prepares `bags` (the run folder's bags folder; unless `mode` is none); bags are re-run
    /// as `rerun` says, each under `stop` (armed for the recording).
    pub fn new(
        mode: RecordMode,
        bags: PathBuf,
        ga: &GaConfig,
        rerun: Box<dyn Rerun>,
        stop: Option<Arc<dyn RecordingStop>>,
    ) -> Result<EvolveRecording, EvolverError> {
        if mode != RecordMode::None {
            std::fs::create_dir_all(&bags).map_err(|source| EvolverError::Record {
                recorder: "bag",
                path: Some(bags.clone()),
                source,
            })?;
        }
        Ok(EvolveRecording {
            mode,
            dir: bags,
            task: ga.task,
            seed: ga.seed,
            reading: ga.reading,
            best_so_far: None,
            stop,
            rerun,
        })
    }

    fn record(&mut self, genome: &Genome, individual: u64, name: &str) -> Result<(), EvolverError> {
        let stop = self.stop.as_deref();
        let _armed = stop.map(arm);
        let source = self.rerun.evolve_source(self.mode.as_str());
        let info = evaluation_info(
            genome,
            self.task,
            self.seed,
            individual,
            &self.reading,
            source,
        );
        self.rerun
            .record_bag(info, &self.dir.join(name), stop)
            .map(|_| ())
    }

    /// Wraps the GA's evaluator so that `--record all` records every evaluation (the
    /// backend re-run, if any, moves into the wrapper).
    pub fn evaluator<E: Evaluator>(&mut self, inner: E) -> RecordingEvaluator<E> {
        let all = (self.mode == RecordMode::All).then(|| {
            let rerun = std::mem::replace(&mut self.rerun, Box::new(InProcessRerun));
            EveryJob {
                dir: self.dir.clone(),
                stop: self.stop.clone(),
                rerun,
                reading: self.reading,
            }
        });
        RecordingEvaluator { inner, all }
    }

    /// Call after generation 0 and after every step: records a new best-so-far.
    pub fn after_generation<E: Evaluator>(&mut self, ga: &Ga<E>) -> Result<(), EvolverError> {
        let best = ga.best();
        let improved = self
            .best_so_far
            .is_none_or(|b| better(self.task, best.evaluation.fitness, b));
        if improved {
            self.best_so_far = Some(best.evaluation.fitness);
            if self.mode == RecordMode::Improvements {
                let name = format!("gen{:05}_ind{}", ga.generation(), best.id);
                self.record(&best.genome, best.id, &name)?;
            }
        }
        Ok(())
    }

    /// Call after the GA ends: `--record best` records the final best.
    pub fn finish<E: Evaluator>(&mut self, ga: &Ga<E>) -> Result<(), EvolverError> {
        if self.mode == RecordMode::Best {
            let best = ga.best();
            self.record(&best.genome, best.id, &format!("best_ind{}", best.id))?;
        }
        Ok(())
    }
}

/// What `--record all` needs to record every job of a batch.
struct EveryJob {
    dir: PathBuf,
    stop: Option<Arc<dyn RecordingStop>>,
    rerun: Box<dyn Rerun>,
    reading: Reading,
}

/// An [`Evaluator`] that passes every batch to `inner` and, for `--record all`, then
/// re-runs each job into its own bag: in process in parallel, or one after another on a
/// backend.
pub struct RecordingEvaluator<E> {
    inner: E,
    all: Option<EveryJob>,
}

impl<E: Evaluator> RecordingEvaluator<E> {
    fn record(&mut self, jobs: &[Job<'_>], task: Task, seed: u64) -> Result<(), EvolverError> {
        let Some(every) = &mut self.all else {
            return Ok(());
        };
        let stop = every.stop.as_deref();
        let _armed = stop.map(arm);
        let source = every.rerun.evolve_source(RecordMode::All.as_str());
        let bags = jobs
            .iter()
            .map(|j| {
                let info = evaluation_info(
                    j.genome,
                    task,
                    seed,
                    j.individual,
                    &every.reading,
                    source.clone(),
                );
                (info, every.dir.join(format!("ind{:06}", j.individual)))
            })
            .collect();
        every.rerun.record_bags(bags, stop)
    }
}

impl<E: Evaluator> Evaluator for RecordingEvaluator<E> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn evaluate_job(
        &mut self,
        job: &Job<'_>,
        task: Task,
        seed: u64,
    ) -> Result<Evaluation, EvolverError> {
        let eval = self.inner.evaluate_job(job, task, seed)?;
        self.record(std::slice::from_ref(job), task, seed)?;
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
