//! Re-running an evaluation into a bag (to *record*, in this project, is to write a bag):
//! `record` (one evaluation) and `evolve --record` (the GA's).
//!
//! An evaluation is a pure function of (genome, task, experiment seed, individual id)
//! (MODEL.md §10), so a re-run with a [`BagRecorder`] is the trial the GA made, and the GA
//! itself never pays for recording. A re-run happens in process ([`record_in_process`]) or
//! over the graph (a [`Rerun`] backend: `evolver_graph`'s worker pair, recorded from its
//! topics).
//!
//! Stopping: a [`RecordingStop`] (the binary's SIGINT/SIGTERM flags) is armed around each
//! recording; once its flag is set the recorder refuses the next step, the runner stops, and
//! the bag is finished as a valid bag marked `complete = false` ([`EvolverError::BagStopped`]).
//! This crate installs no signal handler: what sets the flag, and what a second signal does,
//! is the binary's.
//!
//! [`evolve`] holds what `evolve --record best|improvements|all` records and when.

pub mod evolve;

use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use evolver::evaluation::{Evaluation, Plan};
use evolver::reading::Reading;
use evolver::runner::evaluate_in_process;
use evolver::EvolverError;
use rayon::prelude::*;
use snn_arena::Task;
use snn_network::genome::Genome;

use crate::bag_recorder::{BagRecorder, EvaluationInfo};

/// What stops a recording early, and says what did.
pub trait RecordingStop: Send + Sync {
    /// The flag the recorder polls at every step.
    fn flag(&self) -> &Arc<AtomicBool>;
    /// What set the flag (`"SIGINT"`), once it is set.
    fn caught(&self) -> Option<&'static str>;
    /// Arms (`true`) or disarms the stop: while armed, what sets the flag stops the recording
    /// instead of, say, the process. Use [`arm`].
    fn set_armed(&self, armed: bool);
}

/// What stopped a recording under `stop`, for the bag and the error: the caught signal's
/// name, or "signal" when the flag was set otherwise.
pub fn stop_reason(stop: Option<&dyn RecordingStop>) -> &'static str {
    stop.and_then(|s| s.caught()).unwrap_or("signal")
}

/// Arms `stop` until the returned guard is dropped.
pub fn arm(stop: &dyn RecordingStop) -> Armed<'_> {
    stop.set_armed(true);
    Armed(stop)
}

/// While alive, its [`RecordingStop`] is armed (see [`arm`]).
pub struct Armed<'a>(&'a dyn RecordingStop);

impl Drop for Armed<'_> {
    fn drop(&mut self) {
        self.0.set_armed(false);
    }
}

/// Which runs of an evaluation a bag holds the messages of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RecordRuns {
    /// Every run (T-maze: run 0 and its retests).
    #[default]
    All,
    /// Run 0 only; the retests are still evaluated and listed in the metadata.
    First,
}

impl RecordRuns {
    /// Every choice, in order.
    pub const ALL: [RecordRuns; 2] = [RecordRuns::All, RecordRuns::First];

    /// The spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            RecordRuns::All => "all",
            RecordRuns::First => "first",
        }
    }

    /// What the choice records, for `--help`.
    pub fn describe(self) -> &'static str {
        match self {
            RecordRuns::All => "Every run (T-maze: run 0 and its retests)",
            RecordRuns::First => {
                "Run 0 only; the retests are still evaluated and listed in the metadata"
            }
        }
    }
}

impl std::fmt::Display for RecordRuns {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for RecordRuns {
    type Err = EvolverError;
    fn from_str(text: &str) -> Result<RecordRuns, EvolverError> {
        RecordRuns::ALL
            .into_iter()
            .find(|r| r.as_str() == text)
            .ok_or_else(|| EvolverError::Parse {
                what: "choice of recorded runs",
                text: text.to_string(),
                expected: "all or first",
            })
    }
}

/// A finished bag and the evaluation it recorded.
#[derive(Debug, Clone)]
pub struct RecordedBag {
    /// The evaluation (the same as an unrecorded one of the same job).
    pub evaluation: Evaluation,
    /// Messages in the bag.
    pub message_count: u64,
}

/// Evaluates `info`'s job as [`evaluate_in_process`] does under `info.reading` and records every
/// message of the runs `runs` chooses into the bag folder `dir` (written as `<dir>.partial/`
/// and renamed when complete). With `stop` (armed by the caller), a set flag finishes the bag
/// as incomplete and returns [`EvolverError::BagStopped`].
pub fn record_in_process(
    info: EvaluationInfo,
    dir: &Path,
    stop: Option<&dyn RecordingStop>,
    runs: RecordRuns,
) -> Result<RecordedBag, EvolverError> {
    let about = |action| move |e| in_bag(action, dir, e);
    let (genome, task, seed, individual, reading) = (
        info.genome.clone(),
        info.task,
        info.experiment_seed,
        info.individual,
        info.reading,
    );
    let mut recorder = BagRecorder::create(dir, info).map_err(about("cannot start"))?;
    if runs == RecordRuns::First {
        recorder = recorder.first_runs(1);
    }
    if let Some(s) = stop {
        recorder = recorder.with_stop(Arc::clone(s.flag()));
    }
    let plan = Plan::new(task, seed, individual).under(&reading);
    match evaluate_in_process(&genome, &plan, &mut recorder) {
        Ok(evaluation) => {
            let summary = recorder.finish().map_err(about("cannot finish"))?;
            Ok(RecordedBag {
                evaluation,
                message_count: summary.message_count,
            })
        }
        Err(EvolverError::Stopped { .. }) => {
            let reason = stop_reason(stop);
            let summary = recorder
                .finish_stopped(reason)
                .map_err(about("cannot finish"))?;
            Err(EvolverError::BagStopped {
                reason: reason.to_string(),
                dir: summary.dir,
                messages: summary.message_count,
            })
        }
        Err(e) => Err(in_bag("while recording", dir, e)),
    }
}

/// `error` while doing `action` to the bag `dir`.
pub fn in_bag(action: &'static str, dir: &Path, error: EvolverError) -> EvolverError {
    EvolverError::InBag {
        action,
        dir: dir.to_path_buf(),
        source: Box::new(error),
    }
}

/// Where an evaluation is re-run into a bag: in this process ([`InProcessRerun`]) or on a
/// backend that records what it publishes (`evolver_graph`'s worker pair).
pub trait Rerun: Send {
    /// Re-runs `info`'s job and records it into `dir`, as [`record_in_process`] does (its
    /// stop, its errors); `info.source` says how the bag was asked for.
    fn record_bag(
        &mut self,
        info: EvaluationInfo,
        dir: &Path,
        stop: Option<&dyn RecordingStop>,
    ) -> Result<RecordedBag, EvolverError>;
    /// Re-runs every job of a batch, each into its own bag folder; one after another unless
    /// the backend can do better.
    fn record_bags(
        &mut self,
        bags: Vec<(EvaluationInfo, PathBuf)>,
        stop: Option<&dyn RecordingStop>,
    ) -> Result<(), EvolverError> {
        bags.into_iter()
            .try_for_each(|(info, dir)| self.record_bag(info, &dir, stop).map(|_| ()))
    }
    /// The bag source `evolve --record MODE` writes for re-runs made here.
    fn evolve_source(&self, mode: &str) -> String;
    /// What the re-runs happen on, for logs (`Graph(/pair0)`).
    fn describe(&self) -> String;
}

/// Re-runs in this process ([`record_in_process`], every run); a batch in parallel.
#[derive(Debug, Clone, Copy, Default)]
pub struct InProcessRerun;

impl Rerun for InProcessRerun {
    fn record_bag(
        &mut self,
        info: EvaluationInfo,
        dir: &Path,
        stop: Option<&dyn RecordingStop>,
    ) -> Result<RecordedBag, EvolverError> {
        record_in_process(info, dir, stop, RecordRuns::All)
    }
    fn record_bags(
        &mut self,
        bags: Vec<(EvaluationInfo, PathBuf)>,
        stop: Option<&dyn RecordingStop>,
    ) -> Result<(), EvolverError> {
        bags.into_par_iter().try_for_each(|(info, dir)| {
            record_in_process(info, &dir, stop, RecordRuns::All).map(|_| ())
        })
    }
    fn evolve_source(&self, mode: &str) -> String {
        format!("evolver_node evolve --record {mode} (in process, re-run)")
    }
    fn describe(&self) -> String {
        "InProcess".into()
    }
}

/// The description of a bag's job: `genome` on `task` with experiment seed `seed`, as
/// individual `individual`, under `reading`, made as `source` says (wear not counted: set
/// [`EvaluationInfo::wear`] for it).
pub fn evaluation_info(
    genome: &Genome,
    task: Task,
    seed: u64,
    individual: u64,
    reading: &Reading,
    source: String,
) -> EvaluationInfo {
    EvaluationInfo {
        task,
        genome: genome.clone(),
        experiment_seed: seed,
        individual,
        source,
        reading: *reading,
        wear: None,
    }
}
