//! Trials as ROS 2 messages, and rosbag2 bags of them (INTERFACES.md "Bags").
//!
//! Three layers, so that a graph subscriber can feed the same writer as the runner:
//! - [`MessageSink`]: where messages go — a bag ([`TrialBag`]) or memory ([`VecSink`], for
//!   `replay --check`). A graph recorder (`ros2 bag record` style) calls
//!   [`MessageSink::message`] with what it receives, stamped with the message's sim time.
//! - [`TrialMessages`]: a [`Recorder`] that turns the runner's reports into exactly the
//!   messages the nodes publish, through `arena_sim_node::messages` and
//!   `snn_controller_node::messages`: the runner hands it each observation its trial made
//!   (the first at the run's start, then the one after every step, in the [`StepRecord`]),
//!   which is what the lock-step `arena_sim` node publishes; nothing is simulated again, so
//!   a bag is recorded under any reading the runner runs.
//! - [`BagRecorder`]: [`TrialMessages`] into a [`TrialBag`], plus the trial metadata
//!   ([`TrialInfo`], MCAP metadata records `trial` and `runs`) and the genome as the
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

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use arena_sim_node::messages::{sensor_messages, SimMessages};
use arena_sim_node::{Observation, Task, TrialStatus};
use snn_bag::{BagSummary, BagWriter, Channel};
use snn_controller_node::genome::Genome;
use snn_controller_node::messages::{controller_messages, ControllerMessages};
use snn_msgs::{topics, AnyMessage, RosMessage, Topic};

use evolver::reading::Reading;
use evolver::recorder::{Recorder, RunResult, RunStart, StepRecord};
use evolver::runner::ROBOT_STEP_NS;
use evolver::trial_record::{RunRecord, RunsRecord, TrialHeader, TrialRecord, RUNS, TRIAL};
use evolver::EvolverError;

/// Where trial messages go. `topic` is the relative name of the topic table
/// (`snn_msgs::topics`), `log_time_ns` the sim time the message belongs to.
pub trait MessageSink {
    /// Takes one message.
    fn message(
        &mut self,
        topic: &'static str,
        log_time_ns: u64,
        msg: AnyMessage,
    ) -> Result<(), EvolverError>;
}

/// Keeps messages in memory, in arrival order.
#[derive(Debug, Default, Clone)]
pub struct VecSink {
    /// `(topic, log time, message)`.
    pub messages: Vec<(&'static str, u64, AnyMessage)>,
}

impl MessageSink for VecSink {
    fn message(
        &mut self,
        topic: &'static str,
        log_time_ns: u64,
        msg: AnyMessage,
    ) -> Result<(), EvolverError> {
        self.messages.push((topic, log_time_ns, msg));
        Ok(())
    }
}

/// The simulator's topics of one observation, in the order [`emit_sim`] writes them. The
/// final observation of a run (`done`) has no sensor topics: the lock-step node publishes
/// only odom, clock and the final status then (nothing is left to answer).
pub fn sim_topics(done: bool) -> &'static [&'static str] {
    const ALL: [&str; 11] = [
        topics::IR_TOPICS[0].name(),
        topics::IR_TOPICS[1].name(),
        topics::IR_TOPICS[2].name(),
        topics::LIGHT_TOPICS[0].name(),
        topics::LIGHT_TOPICS[1].name(),
        topics::LIGHT_TOPICS[2].name(),
        topics::BUMPER.name(),
        topics::SENSOR_FRAME.name(),
        topics::ODOM.name(),
        topics::CLOCK.name(),
        topics::TRIAL_STATUS.name(),
    ];
    if done {
        &ALL[8..]
    } else {
        &ALL
    }
}

/// The controller's topics of one answer, in the order [`emit_controller`] writes them.
pub const CONTROLLER_TOPICS: [&str; 3] = [
    topics::WHEEL_CMD.name(),
    topics::CMD_VEL.name(),
    topics::NETWORK_ACTIVITY.name(),
];

/// Writes the simulator's messages of one observation in [`sim_topics`] order (`done`: the
/// run's final observation, without sensor topics).
pub fn emit_sim(
    sink: &mut dyn MessageSink,
    m: SimMessages,
    t: u64,
    done: bool,
) -> Result<(), EvolverError> {
    let [ps0, ps2, ps5] = m.ps;
    let [ls0, ls2, ls5] = m.ls;
    let all: [AnyMessage; 11] = [
        ps0.into(),
        ps2.into(),
        ps5.into(),
        ls0.into(),
        ls2.into(),
        ls5.into(),
        m.bumper.into(),
        m.sensor_frame.into(),
        m.odom.into(),
        m.clock.into(),
        m.trial_status.into(),
    ];
    let names = sim_topics(done);
    for (name, msg) in names.iter().zip(all.into_iter().skip(11 - names.len())) {
        sink.message(name, t, msg)?;
    }
    Ok(())
}

/// Writes the controller's messages of one answer in [`CONTROLLER_TOPICS`] order.
pub fn emit_controller(
    sink: &mut dyn MessageSink,
    m: ControllerMessages,
    t: u64,
) -> Result<(), EvolverError> {
    let all: [AnyMessage; 3] = [
        m.wheel_cmd.into(),
        m.cmd_vel.into(),
        m.network_activity.into(),
    ];
    for (name, msg) in CONTROLLER_TOPICS.iter().zip(all) {
        sink.message(name, t, msg)?;
    }
    Ok(())
}

fn mismatch(what: String) -> EvolverError {
    EvolverError::Mismatch { what }
}

/// One finished run as the messages placed it in time.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpan {
    /// The run's result.
    pub result: RunResult,
    /// Log time of its first observation, ns.
    pub start_ns: u64,
}

/// The run a recording was stopped in: what of it the messages hold.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PartialRun {
    /// Run index.
    pub run: u32,
    /// Its trial seed.
    pub seed: u64,
    /// Robot steps recorded (answered observations).
    pub steps: u64,
    /// Log time of its first observation, ns.
    pub start_ns: u64,
}

/// A [`Recorder`] that emits the nodes' messages into a [`MessageSink`] (see module docs).
pub struct TrialMessages<S: MessageSink> {
    sink: S,
    /// The trial id (= run index) of the run under way.
    trial_id: Option<u32>,
    next_start_ns: u64,
    start_ns: u64,
    runs: Vec<RunSpan>,
    current: Option<PartialRun>,
}

impl<S: MessageSink> TrialMessages<S> {
    /// Emits into `sink`; the first run starts at sim time 0.
    pub fn new(sink: S) -> Self {
        TrialMessages {
            sink,
            trial_id: None,
            next_start_ns: 0,
            start_ns: 0,
            runs: Vec::new(),
            current: None,
        }
    }
    /// The run started and not yet ended, if any (a recording stopped inside it).
    pub fn current_run(&self) -> Option<&PartialRun> {
        self.current.as_ref()
    }
    /// The runs finished so far.
    pub fn runs(&self) -> &[RunSpan] {
        &self.runs
    }
    /// The sink, e.g. to finish it.
    pub fn into_parts(self) -> (S, Vec<RunSpan>) {
        (self.sink, self.runs)
    }
    fn publish_observation(
        &mut self,
        obs: &Observation,
        status: &TrialStatus,
    ) -> Result<(), EvolverError> {
        let Some(id) = self.trial_id else {
            return Err(mismatch("a step came before run_start".into()));
        };
        let stamp = obs.step * ROBOT_STEP_NS;
        let m = sensor_messages(obs, status, id, stamp);
        emit_sim(&mut self.sink, m, self.start_ns + stamp, status.done)
    }
}

impl<S: MessageSink> Recorder for TrialMessages<S> {
    fn run_start(
        &mut self,
        start: &RunStart,
        first: &Observation,
        status: &TrialStatus,
    ) -> Result<(), EvolverError> {
        self.start_ns = self.next_start_ns;
        self.trial_id = Some(start.run);
        self.current = Some(PartialRun {
            run: start.run,
            seed: start.seed,
            steps: 0,
            start_ns: self.start_ns,
        });
        self.publish_observation(first, status)
    }

    fn step(&mut self, r: &StepRecord) -> Result<(), EvolverError> {
        if self.trial_id != Some(r.run) {
            return Err(mismatch(format!(
                "run {} step {}: a step outside its run",
                r.run, r.step
            )));
        }
        let stamp = r.step * ROBOT_STEP_NS;
        let wheels = (r.wheels.left, r.wheels.right);
        emit_controller(
            &mut self.sink,
            controller_messages(&r.report, r.step, wheels, stamp),
            self.start_ns + stamp,
        )?;
        if let Some(c) = &mut self.current {
            c.steps = r.step + 1;
        }
        self.publish_observation(&r.observation, &r.status)
    }

    fn run_end(&mut self, result: &RunResult) -> Result<(), EvolverError> {
        self.runs.push(RunSpan {
            result: result.clone(),
            start_ns: self.start_ns,
        });
        self.next_start_ns = self.start_ns + (result.steps + 1) * ROBOT_STEP_NS;
        self.trial_id = None;
        self.current = None;
        Ok(())
    }
}

struct Channels {
    ps: [Channel<snn_msgs::Range>; 3],
    ls: [Channel<snn_msgs::Illuminance>; 3],
    bumper: Channel<snn_msgs::Bumper>,
    sensor_frame: Channel<snn_msgs::SensorFrame>,
    cmd_vel: Channel<snn_msgs::Twist>,
    wheel_cmd: Channel<snn_msgs::WheelCommand>,
    odom: Channel<snn_msgs::Odometry>,
    clock: Channel<snn_msgs::Clock>,
    trial_status: Channel<snn_msgs::TrialStatus>,
    network_activity: Channel<snn_msgs::NetworkActivity>,
}

/// A rosbag2 bag of one trial's topics (every topic of the table, in `namespace`).
pub struct TrialBag {
    writer: BagWriter,
    ch: Channels,
    dir: PathBuf,
}

fn bag_error(dir: &Path, e: snn_bag::BagError) -> EvolverError {
    EvolverError::Record {
        recorder: "bag",
        path: Some(dir.to_path_buf()),
        source: std::io::Error::other(e),
    }
}

impl TrialBag {
    /// Starts the bag folder `dir` (written as `<dir>.partial/` until [`TrialBag::finish`]).
    pub fn create(dir: &Path, namespace: &str) -> Result<TrialBag, EvolverError> {
        let err = |e| bag_error(dir, e);
        let mut w = BagWriter::create(dir).map_err(err)?;
        let add = |w: &mut BagWriter| -> Result<Channels, snn_bag::BagError> {
            fn one<T: RosMessage>(
                w: &mut BagWriter,
                t: &Topic<T>,
                ns: &str,
            ) -> Result<Channel<T>, snn_bag::BagError> {
                w.add_topic(t, ns)
            }
            let ns = namespace;
            Ok(Channels {
                ps: [
                    one(w, &topics::PS0, ns)?,
                    one(w, &topics::PS2, ns)?,
                    one(w, &topics::PS5, ns)?,
                ],
                ls: [
                    one(w, &topics::LS0, ns)?,
                    one(w, &topics::LS2, ns)?,
                    one(w, &topics::LS5, ns)?,
                ],
                bumper: one(w, &topics::BUMPER, ns)?,
                sensor_frame: one(w, &topics::SENSOR_FRAME, ns)?,
                cmd_vel: one(w, &topics::CMD_VEL, ns)?,
                wheel_cmd: one(w, &topics::WHEEL_CMD, ns)?,
                odom: one(w, &topics::ODOM, ns)?,
                clock: one(w, &topics::CLOCK, ns)?,
                trial_status: one(w, &topics::TRIAL_STATUS, ns)?,
                network_activity: one(w, &topics::NETWORK_ACTIVITY, ns)?,
            })
        };
        let ch = add(&mut w).map_err(err)?;
        Ok(TrialBag {
            writer: w,
            ch,
            dir: dir.to_path_buf(),
        })
    }

    /// Starts the bag `dir` of the evaluation `info` describes: [`TrialBag::create`], then
    /// the record [`TRIAL_HEADER`] and the genome attachment, flushed to the file, so that a
    /// recording killed at any later point leaves a bag `evolver_node bag reindex` recovers
    /// into a replayable one ([`crate::bag_recovery`]).
    pub fn start(dir: &Path, namespace: &str, info: &TrialInfo) -> Result<TrialBag, EvolverError> {
        let mut bag = TrialBag::create(dir, namespace)?;
        bag.add_metadata(TRIAL_HEADER, header_record(info).to_record())?;
        bag.add_attachment(
            GENOME_ATTACHMENT,
            "application/json",
            info.genome.to_json().as_bytes(),
        )?;
        bag.writer.flush().map_err(|e| bag_error(dir, e))?;
        Ok(bag)
    }

    /// Adds an MCAP metadata record.
    pub fn add_metadata(
        &mut self,
        name: &str,
        map: BTreeMap<String, String>,
    ) -> Result<(), EvolverError> {
        self.writer
            .add_metadata(name, map)
            .map_err(|e| bag_error(&self.dir, e))
    }

    /// Adds an MCAP attachment.
    pub fn add_attachment(
        &mut self,
        name: &str,
        media_type: &str,
        bytes: &[u8],
    ) -> Result<(), EvolverError> {
        self.writer
            .add_attachment(name, media_type, bytes)
            .map_err(|e| bag_error(&self.dir, e))
    }

    /// Completes the bag and renames it to its final name.
    pub fn finish(self) -> Result<BagSummary, EvolverError> {
        let dir = self.dir.clone();
        self.writer.finish().map_err(|e| bag_error(&dir, e))
    }
}

impl MessageSink for TrialBag {
    fn message(
        &mut self,
        topic: &'static str,
        t: u64,
        msg: AnyMessage,
    ) -> Result<(), EvolverError> {
        let index = |names: [&'static str; 3]| names.iter().position(|n| *n == topic);
        let ir = index(topics::IR_TOPICS.map(|t| t.name()));
        let light = index(topics::LIGHT_TOPICS.map(|t| t.name()));
        let (w, c) = (&mut self.writer, &self.ch);
        let done = match msg {
            AnyMessage::Range(m) if ir.is_some() => w.write(&c.ps[ir.unwrap_or(0)], t, &m),
            AnyMessage::Illuminance(m) if light.is_some() => {
                w.write(&c.ls[light.unwrap_or(0)], t, &m)
            }
            AnyMessage::Bumper(m) if topic == topics::BUMPER.name() => w.write(&c.bumper, t, &m),
            AnyMessage::SensorFrame(m) if topic == topics::SENSOR_FRAME.name() => {
                w.write(&c.sensor_frame, t, &m)
            }
            AnyMessage::Twist(m) if topic == topics::CMD_VEL.name() => w.write(&c.cmd_vel, t, &m),
            AnyMessage::WheelCommand(m) if topic == topics::WHEEL_CMD.name() => {
                w.write(&c.wheel_cmd, t, &m)
            }
            AnyMessage::Odometry(m) if topic == topics::ODOM.name() => w.write(&c.odom, t, &m),
            AnyMessage::Clock(m) if topic == topics::CLOCK.name() => w.write(&c.clock, t, &m),
            AnyMessage::TrialStatus(m) if topic == topics::TRIAL_STATUS.name() => {
                w.write(&c.trial_status, t, &m)
            }
            AnyMessage::NetworkActivity(m) if topic == topics::NETWORK_ACTIVITY.name() => {
                w.write(&c.network_activity, t, &m)
            }
            other => {
                return Err(mismatch(format!(
                    "{} is not the type of topic {topic}",
                    other.ros_type()
                )));
            }
        };
        done.map_err(|e| bag_error(&self.dir, e))
    }
}

/// What makes a bag self-contained: the evaluation it holds.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialInfo {
    /// The task.
    pub task: Task,
    /// The genome evaluated (its synapse type included).
    pub genome: Genome,
    /// Experiment seed (§10).
    pub experiment_seed: u64,
    /// Individual id (feeds the trial seeds, §10).
    pub individual: u64,
    /// How the bag was made, e.g. `"evolver_node trial (in process)"`.
    pub source: String,
    /// The reading of the paper's open choices the evaluation ran under (key `reading`,
    /// written only when it is not `spec`: a bag without it was recorded under `spec`).
    pub reading: Reading,
}

/// Name of the genome attachment.
pub const GENOME_ATTACHMENT: &str = "genome.json";

pub use evolver::trial_record::{READING as READING_KEY, TRIAL_HEADER};

/// The [`TRIAL_HEADER`] record of `info` (the reading only when it is not `spec`).
pub fn header_record(info: &TrialInfo) -> TrialHeader {
    TrialHeader {
        task: info.task,
        synapse: Some(info.genome.synapse),
        experiment_seed: info.experiment_seed,
        individual: info.individual,
        source: info.source.clone(),
        robot_step_ns: Some(ROBOT_STEP_NS),
        reading: (!info.reading.is_spec()).then(|| info.reading.to_string()),
    }
}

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
    info: &TrialInfo,
    runs: &[RunSpan],
    unrecorded: &[RunResult],
    completion: &Completion,
) -> (TrialRecord, RunsRecord) {
    let mut results: Vec<RunResult> = runs.iter().map(|r| r.result.clone()).collect();
    results.extend(unrecorded.iter().cloned());
    let (fitness, solved) = if results.is_empty() {
        (f64::NAN, false)
    } else {
        evolver::runner::combine_runs_in(info.task, &results, info.reading.evaluation.solved)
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

/// Finishes a bag begun by [`TrialBag::start`] (which wrote the genome): the metadata
/// records of [`metadata_records`]. Every recorder (in process, from the graph) ends its bag
/// here.
pub fn finish_bag(
    mut bag: TrialBag,
    info: &TrialInfo,
    runs: &[RunSpan],
    unrecorded: &[RunResult],
    completion: &Completion,
) -> Result<BagSummary, EvolverError> {
    let (trial, per_run) = metadata_records(info, runs, unrecorded, completion);
    bag.add_metadata(TRIAL, trial.to_record())?;
    bag.add_metadata(RUNS, per_run.to_record())?;
    bag.finish()
}

/// Records one evaluation into one bag (see module docs). Call [`BagRecorder::finish`] after
/// the evaluation; a recorder dropped unfinished leaves only `<dir>.partial/`.
///
/// With [`BagRecorder::with_stop`], the recorder refuses the next step once the flag is set
/// (the runner then stops with [`EvolverError::Stopped`]); [`BagRecorder::finish_stopped`] then
/// completes a valid bag marked `complete = false`.
pub struct BagRecorder {
    inner: TrialMessages<TrialBag>,
    info: TrialInfo,
    stop: Option<Arc<AtomicBool>>,
    keep_runs: u32,
    skipping: bool,
    unrecorded: Vec<RunResult>,
}

impl BagRecorder {
    /// Starts the bag `dir` for the evaluation described by `info`.
    pub fn create(dir: &Path, info: TrialInfo) -> Result<BagRecorder, EvolverError> {
        let inner = TrialMessages::new(TrialBag::start(dir, "/", &info)?);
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

impl Recorder for BagRecorder {
    fn run_start(
        &mut self,
        start: &RunStart,
        first: &Observation,
        status: &TrialStatus,
    ) -> Result<(), EvolverError> {
        self.check_stop()?;
        self.skipping = start.run >= self.keep_runs;
        if self.skipping {
            return Ok(());
        }
        self.inner.run_start(start, first, status)
    }
    fn step(&mut self, record: &StepRecord) -> Result<(), EvolverError> {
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
#[path = "bag_recorder_tests.rs"]
mod tests;
