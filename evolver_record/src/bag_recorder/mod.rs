//! Trials as ROS 2 messages, and rosbag2 bags of them (INTERFACES.md "Bags").
//!
//! Three layers, so that a graph subscriber can feed the same writer as the runner:
//! - [`MessageSink`]: where messages go — a bag ([`EvaluationBag`]) or memory ([`VecSink`], for
//!   `replay --check`). A graph recorder (`ros2 bag record` style) calls
//!   [`MessageSink::message`] with what it receives, stamped with the message's sim time.
//! - [`TrialMessages`]: an [`Observer`] that turns the runner's reports into exactly the
//!   messages the nodes publish, through `snn_arena::messages` and
//!   `snn_network::messages`: the runner hands it each observation its trial made
//!   (the first at the run's start, then the one after every step, in the [`ObservedStep`]),
//!   which is what the lock-step `arena_sim` node publishes; nothing is simulated again, so
//!   a bag is recorded under any reading the runner runs.
//! - [`BagRecorder`]: [`TrialMessages`] into an [`EvaluationBag`], plus the trial metadata
//!   ([`EvaluationInfo`], MCAP metadata records `trial` and `runs`) and the genome as the
//!   attachment `genome.json`, so the bag is self-contained. What the evaluation is (the
//!   record `trial_header`) and the genome are written and flushed *first*, so that a
//!   recording killed by SIGKILL can be recovered (`evolver_node bag reindex`).
//!
//! Timing (CONTRACT.md "Message encoding"): each run is one `start_trial` of the lock-step
//! `arena_sim` node, so the messages of a run are stamped as that node stamps them: observation
//! k carries `header.stamp` (and `clock`) = k·64 ms from the run's start, the controller's
//! answer to it the same stamp, and `trial_id` = the run index (the graph recorder starts each
//! run with that id). The final observation (trial done) is odom, clock and the final status
//! only, as the node publishes it: no sensors, so nothing answers it.
//! The bag's *log time* runs on across the runs of one evaluation, so a bag plays in order:
//! run r's messages are logged at `run_start_ns(r) + stamp`, and run r+1 starts one tick after
//! run r's final observation.

mod messages;
mod trial_bag;

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use snn_arena::{Observation, TrialProgress};
use snn_bag::BagSummary;

use evolver::evaluation::Plan;
use evolver::observer::{ObservedStep, Observer, RunResult, RunStart};
use evolver::trial_record::{RunRecord, RunsRecord, TrialRecord, RUNS, TRIAL, WEAR};
use evolver::wear::evaluate_with_wear;
use evolver::EvolverError;

pub use messages::{
    emit_controller, emit_sim, sim_topics, MessageSink, PartialRun, RunSpan, TrialMessages,
    VecSink, CONTROLLER_TOPICS, LIVE_VIEW_TOPICS,
};
pub use trial_bag::{
    header_record, EvaluationBag, EvaluationInfo, GENOME_ATTACHMENT, READING_KEY, TRIAL_HEADER,
};

/// How a recording ended: the whole evaluation, or stopped (by a signal) inside a run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Completion {
    /// Every run of the evaluation is in the bag.
    Complete,
    /// Stopped: `reason` (e.g. `"SIGINT"`) and the run it was stopped in, if any.
    Stopped {
        /// Why (a signal name).
        reason: String,
        /// The run under way, recorded up to `steps`.
        partial: Option<PartialRun>,
    },
}

/// The MCAP metadata records of an evaluation ([`evolver::trial_record`]): `trial` (task, synapse, seeds, fitness,
/// solved, run count, `complete`, and `stopped_by` when stopped) and `runs` (`<r>.<field>`
/// per run: seed, fitness, steps, phase steps, reached_r1, reached_goal, start_ns). A run a
/// recording was stopped in is counted in `runs` with its seed, steps so far, start_ns and
/// `<r>.complete = false`; the fitness and solved then cover the finished runs only ("NaN"
/// when there are none). `unrecorded` are runs evaluated but not recorded (a bag of the
/// first runs only): they count in `runs` and the fitness, `recorded_runs` says how many
/// the messages hold, and they have no `start_ns`.
pub fn metadata_records(
    info: &EvaluationInfo,
    runs: &[RunSpan],
    unrecorded: &[RunResult],
    completion: &Completion,
) -> (TrialRecord, RunsRecord) {
    let mut results: Vec<RunResult> = runs.iter().map(|r| r.result.clone()).collect();
    results.extend(unrecorded.iter().cloned());
    let (fitness, solved) = if results.is_empty() {
        (f64::NAN, false)
    } else {
        evolver::evaluation::combine_runs(info.task, &results, &info.reading.evaluation)
    };
    let partial = match completion {
        Completion::Stopped {
            partial: Some(p), ..
        } => Some(p),
        _ => None,
    };
    let trial = TrialRecord {
        header: header_record(info),
        fitness,
        solved,
        runs: results.len() + usize::from(partial.is_some()),
        recorded_runs: runs.len() + usize::from(partial.is_some()),
        complete: *completion == Completion::Complete,
        stopped_by: match completion {
            Completion::Stopped { reason, .. } => Some(reason.clone()),
            Completion::Complete => None,
        },
    };
    let mut per_run = RunsRecord::default();
    let spans = runs
        .iter()
        .map(|s| (&s.result, Some(s.start_ns)))
        .chain(unrecorded.iter().map(|r| (r, None)));
    for (r, start_ns) in spans {
        per_run.runs.insert(
            r.run,
            RunRecord {
                seed: Some(r.seed),
                fitness: Some(r.fitness),
                steps: r.steps,
                steps_phase1: Some(r.steps_phase1),
                steps_phase2: Some(r.steps_phase2),
                reached_r1: Some(r.reached_r1),
                reached_goal: Some(r.reached_goal),
                start_ns,
                complete: true,
            },
        );
    }
    if let Some(p) = partial {
        per_run.runs.insert(
            p.run,
            RunRecord {
                seed: Some(p.seed),
                steps: p.steps,
                start_ns: Some(p.start_ns),
                complete: false,
                ..RunRecord::default()
            },
        );
    }
    (trial, per_run)
}

/// Finishes a bag begun by [`EvaluationBag::start`] (which wrote the genome): the metadata
/// records of [`metadata_records`], and, when `info` asks for wear and the evaluation is
/// complete, the `wear` record: the evaluation made again in process on the device kernel
/// ([`evaluate_with_wear`], the same evaluation bit for bit, which is checked against the
/// recorded fitness), so a bag from the graph carries the same wear as one made in process.
/// Every recorder (in process, from the graph) ends its bag here.
pub fn finish_bag(
    mut bag: EvaluationBag,
    info: &EvaluationInfo,
    runs: &[RunSpan],
    unrecorded: &[RunResult],
    completion: &Completion,
) -> Result<BagSummary, EvolverError> {
    let (trial, per_run) = metadata_records(info, runs, unrecorded, completion);
    let wear = match (info.wear, completion) {
        (Some(endurance), Completion::Complete) => {
            let plan = Plan::new(info.task, info.experiment_seed, info.individual);
            let (again, wear) =
                evaluate_with_wear(&info.genome, &plan.under(&info.reading), endurance)?;
            if again.fitness.to_bits() != trial.fitness.to_bits() {
                return Err(EvolverError::Mismatch {
                    what: format!(
                        "wear: the device kernel's evaluation has fitness {}, the recorded one {}",
                        again.fitness, trial.fitness
                    ),
                });
            }
            Some(wear)
        }
        _ => None,
    };
    bag.add_metadata(TRIAL, trial.to_record())?;
    bag.add_metadata(RUNS, per_run.to_record())?;
    if let Some(wear) = wear {
        bag.add_metadata(WEAR, wear.to_record())?;
    }
    bag.finish()
}

/// Records one evaluation into one bag (see module docs). Call [`BagRecorder::finish`] after
/// the evaluation; a recorder dropped unfinished leaves only `<dir>.partial/`.
///
/// With [`BagRecorder::with_stop`], the recorder refuses the next step once the flag is set
/// (the runner then stops with [`EvolverError::Stopped`]); [`BagRecorder::finish_stopped`] then
/// completes a valid bag marked `complete = false`.
pub struct BagRecorder {
    inner: TrialMessages<EvaluationBag>,
    info: EvaluationInfo,
    stop: Option<Arc<AtomicBool>>,
    keep_runs: u32,
    skipping: bool,
    unrecorded: Vec<RunResult>,
}

impl BagRecorder {
    /// Starts the bag `dir` for the evaluation described by `info`.
    pub fn create(dir: &Path, info: EvaluationInfo) -> Result<BagRecorder, EvolverError> {
        let bag = EvaluationBag::start(dir, "/", &info)?;
        let inner = TrialMessages::new(bag, info.reading.arena);
        Ok(BagRecorder {
            inner,
            info,
            stop: None,
            keep_runs: u32::MAX,
            skipping: false,
            unrecorded: Vec::new(),
        })
    }

    /// Records the messages of runs `0..n` only (`n = 1`: run 0, without the T-maze
    /// retests); later runs are still evaluated and listed in the metadata.
    pub fn first_runs(mut self, n: u32) -> Self {
        self.keep_runs = n;
        self
    }

    /// Makes the recorder stop (error) at the next run start or step after `stop` is set.
    pub fn with_stop(mut self, stop: Arc<AtomicBool>) -> Self {
        self.stop = Some(stop);
        self
    }

    fn check_stop(&self) -> Result<(), EvolverError> {
        match &self.stop {
            Some(flag) if flag.load(Ordering::SeqCst) => {
                Err(EvolverError::Stopped { what: "recording" })
            }
            _ => Ok(()),
        }
    }

    /// Writes the metadata and the genome, completes the bag and gives it its final name.
    pub fn finish(self) -> Result<BagSummary, EvolverError> {
        self.finish_as(Completion::Complete)
    }

    /// Completes a bag whose evaluation was stopped (by `reason`, e.g. `"SIGTERM"`): every
    /// message written so far, the metadata marked `complete = false`, the genome.
    pub fn finish_stopped(self, reason: &str) -> Result<BagSummary, EvolverError> {
        let partial = self.inner.current_run().cloned();
        self.finish_as(Completion::Stopped {
            reason: reason.to_string(),
            partial,
        })
    }

    fn finish_as(self, completion: Completion) -> Result<BagSummary, EvolverError> {
        let (bag, runs) = self.inner.into_parts();
        finish_bag(bag, &self.info, &runs, &self.unrecorded, &completion)
    }
}

impl Observer for BagRecorder {
    fn run_start(
        &mut self,
        start: &RunStart,
        first: &Observation,
        status: &TrialProgress,
    ) -> Result<(), EvolverError> {
        self.check_stop()?;
        self.skipping = start.run >= self.keep_runs;
        if self.skipping {
            return Ok(());
        }
        self.inner.run_start(start, first, status)
    }
    fn step(&mut self, record: &ObservedStep) -> Result<(), EvolverError> {
        self.check_stop()?;
        if self.skipping {
            return Ok(());
        }
        self.inner.step(record)
    }
    fn run_end(&mut self, result: &RunResult) -> Result<(), EvolverError> {
        if self.skipping {
            self.unrecorded.push(result.clone());
            return Ok(());
        }
        self.inner.run_end(result)
    }
}

#[cfg(test)]
mod tests;
