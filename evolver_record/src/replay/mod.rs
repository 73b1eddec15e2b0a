//! Replaying a recorded trial bag without ROS (`evolver_node replay BAG`):
//! - [`check`]: re-run the recorded genome with the recorded task, seeds and reading in
//!   process and compare every message with the bag, keyed by (topic, log time); the first
//!   difference is reported by run, step, topic and field.
//! - [`drive`]: feed the bag's recorded sensor frames to a fresh controller (the shared
//!   `snn_network::controller::Controller`, with the recorded reading's (low, low)
//!   mapping) and compare its commands (wheel_cmd, cmd_vel, network_activity) with the
//!   recorded ones.
//!
//! The reading is the bag's `trial.reading` (a bag without it was recorded under `spec`).
//!
//! The bag must be self-contained (metadata `trial`, `runs`; attachment `genome.json`), as
//! [`crate::bag_recorder::BagRecorder`] writes it.
//!
//! ```no_run
//! use evolver_record::replay::{check, RecordedEvaluation};
//! let bag = RecordedEvaluation::load("bags/tmaze_unipolar".as_ref()).unwrap();
//! println!("{}", check(&bag).unwrap());
//! ```

mod compare;

use std::fmt;
use std::path::Path;

use snn_bag::{BagError, BagReader};
use snn_msgs::{topics, AnyMessage};
use snn_network::controller::Controller;
use snn_network::genome::{Genome, GenomeError};
use snn_network::messages::controller_messages;

use crate::bag_recorder::{
    EvaluationInfo, TrialMessages, VecSink, CONTROLLER_TOPICS, GENOME_ATTACHMENT,
};
use crate::run_status::run_result;
pub use compare::{first_difference, Difference};
use evolver::evaluation::Plan;
use evolver::evaluation::{evaluate, NetworkStart, RunFailure, RunMade, RunMaker, RunOrder};
use evolver::reading::Reading;
use evolver::runner::{evaluate_in_process, ROBOT_STEP_NS};
use evolver::trial_record::{
    MetadataError, Record, RunsRecord, TrialRecord, READING, RUNS, TRIAL, WEAR,
};
use evolver::wear::{evaluate_with_wear, Wear};
use evolver::EvolverError;

/// What can go wrong replaying a bag.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The bag could not be read.
    #[error("cannot read the bag")]
    Bag(#[from] BagError),
    /// A metadata value the replay needs is missing or malformed.
    #[error(transparent)]
    Metadata(#[from] MetadataError),
    /// The attached genome is invalid.
    #[error("the bag's genome.json is invalid")]
    Genome(#[from] GenomeError),
    /// The re-run failed.
    #[error("re-running the trial failed")]
    Run(#[from] EvolverError),
}

/// A recorded trial: what it was (from the metadata) and every message, in file order.
#[derive(Debug, Clone)]
pub struct RecordedEvaluation {
    /// Task, genome, seeds.
    pub info: EvaluationInfo,
    /// Start of each recorded run, ns, by run index (a bag may hold the first runs only).
    pub run_starts: Vec<u64>,
    /// Runs of the evaluation (recorded or not).
    pub total_runs: usize,
    /// Fitness recorded in the metadata (of the finished runs when the bag is incomplete).
    pub fitness: f64,
    /// Whether the bag holds the whole evaluation (`false`: the recording was stopped, e.g.
    /// by SIGINT, and the bag holds a prefix of it). Bags without the key are complete.
    pub complete: bool,
    /// The `wear` record, in a bag recorded with wear counted.
    pub wear: Option<Wear>,
    /// `(relative topic, log time, message)`; messages of unknown types are skipped.
    pub messages: Vec<(String, u64, AnyMessage)>,
}

impl RecordedEvaluation {
    /// Reads a bag folder or `.mcap` file.
    pub fn load(path: &Path) -> Result<RecordedEvaluation, ReplayError> {
        let reader = BagReader::open(path)?;
        let m = reader.metadata()?;
        let none = Record::new();
        let trial = TrialRecord::from_record(m.get(TRIAL).unwrap_or(&none))?;
        let run_starts =
            RunsRecord::from_record(m.get(RUNS).unwrap_or(&none))?.starts(trial.recorded_runs)?;
        let reading: Reading = match &trial.header.reading {
            Some(text) => text.parse().map_err(|e: EvolverError| MetadataError {
                record: TRIAL,
                key: READING.into(),
                reason: e.to_string(),
            })?,
            None => Reading::spec(),
        };
        let wear = m.get(WEAR).map(Wear::from_record).transpose()?;
        let attachments = reader.attachments()?;
        let genome_text = attachments
            .iter()
            .find(|a| a.name == GENOME_ATTACHMENT)
            .ok_or_else(|| MetadataError {
                record: "attachments",
                key: GENOME_ATTACHMENT.into(),
                reason: "missing".into(),
            })?;
        let genome = Genome::from_json(
            &String::from_utf8_lossy(&genome_text.data),
            reading.network.sites,
        )?;
        let mut messages = Vec::new();
        for msg in reader.messages()? {
            let msg = msg?;
            if let Some(any) = msg.decode_any()? {
                let topic = msg.topic.rsplit('/').next().unwrap_or("").to_string();
                messages.push((topic, msg.log_time, any));
            }
        }
        let info = EvaluationInfo {
            task: trial.header.task,
            genome,
            experiment_seed: trial.header.experiment_seed,
            individual: trial.header.individual,
            source: trial.header.source,
            reading,
            wear: wear.as_ref().map(|w| w.endurance),
        };
        Ok(RecordedEvaluation {
            info,
            run_starts,
            total_runs: trial.runs,
            fitness: trial.fitness,
            complete: trial.complete,
            wear,
            messages,
        })
    }

    /// (run, step) of a log time, from the run starts.
    pub fn run_step(&self, log_time: u64) -> (u32, u64) {
        let run = self
            .run_starts
            .iter()
            .rposition(|&s| s <= log_time)
            .unwrap_or(0);
        let start = self.run_starts.get(run).copied().unwrap_or(0);
        (run as u32, (log_time - start.min(log_time)) / ROBOT_STEP_NS)
    }
}

/// The outcome of a comparison.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Every message compared equal.
    Identical {
        /// Messages compared.
        compared: usize,
    },
    /// The first (in log time, then topic) message that differs.
    Differs {
        /// Run index.
        run: u32,
        /// Robot step within the run.
        step: u64,
        /// Where and how.
        difference: Difference,
    },
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Outcome::Identical { compared } => {
                write!(f, "identical ({compared} messages compared)")
            }
            Outcome::Differs {
                run,
                step,
                difference,
            } => write!(f, "differs at run {run} step {step}: {difference}"),
        }
    }
}

fn locate(bag: &RecordedEvaluation, found: Option<(u64, Difference)>, compared: usize) -> Outcome {
    match found {
        None => Outcome::Identical { compared },
        Some((t, difference)) => {
            let (run, step) = bag.run_step(t);
            Outcome::Differs {
                run,
                step,
                difference,
            }
        }
    }
}

/// For an incomplete bag (a stopped recording, or one recovered by `bag reindex`): keeps of
/// `msgs` only what lies up to the bag's last log time, and at that time only the topics the
/// bag holds (the stop may fall between an observation and its answer, or inside one).
fn trim_to_incomplete_bag(bag: &RecordedEvaluation, msgs: &mut Vec<(String, u64, AnyMessage)>) {
    if bag.complete {
        return;
    }
    let last = bag.messages.iter().map(|(_, l, _)| *l).max().unwrap_or(0);
    let at_last: std::collections::HashSet<&str> = bag
        .messages
        .iter()
        .filter(|(_, l, _)| *l == last)
        .map(|(t, _, _)| t.as_str())
        .collect();
    msgs.retain(|(t, l, _)| *l < last || (*l == last && at_last.contains(t.as_str())));
}

/// Re-runs the recorded genome, task and seeds in process under the recorded reading and
/// compares every message (and a bag's `wear` record, when it has one, with the re-run's
/// wear: a difference is [`EvolverError::Mismatch`]). A
/// bag of the first runs only is compared with the re-run's messages of those runs. An
/// incomplete bag (stopped recording) is compared with the re-run's messages up to its
/// last log time: at that time only the topics the bag holds (the stop may fall between
/// an observation and its answer).
pub fn check(bag: &RecordedEvaluation) -> Result<Outcome, ReplayError> {
    let i = &bag.info;
    if let Some(recorded) = &bag.wear {
        let plan = Plan::new(i.task, i.experiment_seed, i.individual).under(&i.reading);
        let (_, wear) = evaluate_with_wear(&i.genome, &plan, recorded.endurance)?;
        if wear != *recorded {
            let what = format!(
                "the bag's wear record (total {}) is not the re-run's (total {})",
                recorded.total, wear.total
            );
            return Err(EvolverError::Mismatch { what }.into());
        }
    }
    let mut msgs = TrialMessages::new(VecSink::default(), i.reading.arena);
    evaluate_in_process(
        &i.genome,
        &Plan::new(i.task, i.experiment_seed, i.individual).under(&i.reading),
        &mut msgs,
    )?;
    let (sink, spans) = msgs.into_parts();
    let mut rerun: Vec<(String, u64, AnyMessage)> = sink
        .messages
        .into_iter()
        .map(|(t, l, m)| (t.to_string(), l, m))
        .collect();
    if let Some(next) = spans
        .get(bag.run_starts.len())
        .filter(|_| bag.run_starts.len() < bag.total_runs)
    {
        rerun.retain(|(_, l, _)| *l < next.start_ns);
    }
    trim_to_incomplete_bag(bag, &mut rerun);
    let compared = bag.messages.len();
    Ok(locate(
        bag,
        first_difference(&bag.messages, &rerun),
        compared,
    ))
}

/// Feeds the recorded sensor frames to a fresh controller and compares its wheel_cmd,
/// cmd_vel and network_activity with the recorded ones. The runs are the evaluation seam's
/// (run 0, then the retests if the bag's run 0 reached R1), each started as the seam says: a
/// fresh network, or under `retests=kept-state` the network as the previous run left it
/// ([`DriveRuns`]). Only frames the bag holds an answer to are stepped.
pub fn drive(bag: &RecordedEvaluation) -> Result<Outcome, ReplayError> {
    let i = &bag.info;
    let plan = Plan::new(i.task, i.experiment_seed, i.individual).under(&i.reading);
    let mut runs = DriveRuns {
        bag,
        controller: Controller::try_new(&i.genome, plan.reading_with_devices().controller())?,
        answered: bag
            .messages
            .iter()
            .filter(|(t, _, _)| t == CONTROLLER_TOPICS[0])
            .map(|(_, l, _)| *l)
            .collect(),
        driven: Vec::new(),
    };
    match evaluate(&plan, &mut runs) {
        Ok(_) | Err(EvolverError::Stopped { .. }) => {}
        Err(e) => return Err(e.into()),
    }
    let mut driven = runs.driven;
    let recorded: Vec<(String, u64, AnyMessage)> = bag
        .messages
        .iter()
        .filter(|(t, _, _)| CONTROLLER_TOPICS.contains(&t.as_str()))
        .cloned()
        .collect();
    trim_to_incomplete_bag(bag, &mut driven);
    let compared = recorded.len();
    Ok(locate(bag, first_difference(&recorded, &driven), compared))
}

/// A bag's runs made again from its frames: each run's answered sensor frames stepped
/// through the controller, its result read from its last `trial_status`. A run the bag
/// does not hold ends the drive ([`EvolverError::Stopped`]: the bag holds the first runs, or
/// a stopped recording).
struct DriveRuns<'b> {
    bag: &'b RecordedEvaluation,
    controller: Controller,
    answered: std::collections::HashSet<u64>,
    driven: Vec<(String, u64, AnyMessage)>,
}

impl RunMaker for DriveRuns<'_> {
    fn make(&mut self, order: &RunOrder<'_>) -> Result<RunMade, RunFailure> {
        let bag = self.bag;
        let run = order.start.run;
        let of_run = |t: u64| (run as usize) < bag.run_starts.len() && bag.run_step(t).0 == run;
        match order.network {
            NetworkStart::Fresh => self.controller.reset(),
            NetworkStart::Carried => self.controller.new_trial(),
        }
        let [wheel_cmd, cmd_vel, network_activity] = CONTROLLER_TOPICS;
        let (mut last, mut phase2_from) = (None, None);
        for (topic, t, m) in bag.messages.iter().filter(|(_, t, _)| of_run(*t)) {
            match m {
                AnyMessage::TrialStatus(s) => {
                    if s.phase == 2 && phase2_from.is_none() {
                        phase2_from = Some(s.step);
                    }
                    last = Some(s);
                }
                AnyMessage::SensorFrame(frame)
                    if topic == topics::SENSOR_FRAME.name() && self.answered.contains(t) =>
                {
                    let s = self.controller.step(&frame.network_inputs());
                    let stamp = frame.header.stamp.to_nanos();
                    let c = controller_messages(&s.report, frame.step, s.wheels, stamp);
                    self.driven
                        .push((wheel_cmd.to_string(), *t, c.wheel_cmd.into()));
                    self.driven
                        .push((cmd_vel.to_string(), *t, c.cmd_vel.into()));
                    self.driven
                        .push((network_activity.to_string(), *t, c.network_activity.into()));
                }
                _ => {}
            }
        }
        last.and_then(|s| run_result(&order.start, order.phases, s, phase2_from))
            .map(RunMade::from)
            .ok_or_else(|| {
                EvolverError::Stopped {
                    what: "drive (the bag holds no more runs)",
                }
                .into()
            })
    }
}

#[cfg(test)]
mod tests;
