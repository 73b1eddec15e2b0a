//! A rosbag2 bag of one trial's topics ([`EvaluationBag`]) and what makes it self-contained: the
//! evaluation it holds ([`EvaluationInfo`]), written first as the `trial_header` record with the
//! genome attachment, so a killed recording is recoverable.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use snn_arena::Task;
use snn_bag::{BagSummary, BagWriter, Channel};
use snn_msgs::{topics, AnyMessage, RosMessage, Topic};
use snn_network::genome::Genome;

use evolver::reading::Reading;
use evolver::runner::ROBOT_STEP_NS;
use evolver::trial_record::TrialHeader;
use evolver::EvolverError;

use super::messages::{mismatch, MessageSink};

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
    tf: Channel<snn_msgs::TFMessage>,
    tf_static: Channel<snn_msgs::TFMessage>,
    arena_markers: Channel<snn_msgs::MarkerArray>,
    path: Channel<snn_msgs::Path>,
}

/// A rosbag2 bag of one trial's topics (every topic of the table, in `namespace`).
pub struct EvaluationBag {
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

impl EvaluationBag {
    /// Starts the bag folder `dir` (written as `<dir>.partial/` until [`EvaluationBag::finish`]).
    pub fn create(dir: &Path, namespace: &str) -> Result<EvaluationBag, EvolverError> {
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
                tf: one(w, &topics::TF, ns)?,
                tf_static: one(w, &topics::TF_STATIC, ns)?,
                arena_markers: one(w, &topics::ARENA_MARKERS, ns)?,
                path: one(w, &topics::PATH, ns)?,
            })
        };
        let ch = add(&mut w).map_err(err)?;
        Ok(EvaluationBag {
            writer: w,
            ch,
            dir: dir.to_path_buf(),
        })
    }

    /// Starts the bag `dir` of the evaluation `info` describes: [`EvaluationBag::create`], then
    /// the record [`TRIAL_HEADER`] and the genome attachment, flushed to the file, so that a
    /// recording killed at any later point leaves a bag `evolver_node bag reindex` recovers
    /// into a replayable one ([`crate::bag_recovery`]).
    pub fn start(
        dir: &Path,
        namespace: &str,
        info: &EvaluationInfo,
    ) -> Result<EvaluationBag, EvolverError> {
        let mut bag = EvaluationBag::create(dir, namespace)?;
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

impl MessageSink for EvaluationBag {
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
            AnyMessage::TFMessage(m) if topic == topics::TF.name() => w.write(&c.tf, t, &m),
            AnyMessage::TFMessage(m) if topic == topics::TF_STATIC.name() => {
                w.write(&c.tf_static, t, &m)
            }
            AnyMessage::MarkerArray(m) if topic == topics::ARENA_MARKERS.name() => {
                w.write(&c.arena_markers, t, &m)
            }
            AnyMessage::Path(m) if topic == topics::PATH.name() => w.write(&c.path, t, &m),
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
pub struct EvaluationInfo {
    /// The task.
    pub task: Task,
    /// The genome evaluated (its synapse type included).
    pub genome: Genome,
    /// Experiment seed (§10).
    pub experiment_seed: u64,
    /// Individual id (feeds the trial seeds, §10).
    pub individual: u64,
    /// How the bag was made, e.g. `"evolver_node record --runs all (in process)"`.
    pub source: String,
    /// The reading of the paper's open choices the evaluation ran under (key `reading`,
    /// written only when it is not `spec`: a bag without it was recorded under `spec`).
    pub reading: Reading,
    /// The device endurance (cycles) when the bag counts the network's wear (record
    /// `wear`, written when the evaluation is complete); `None`: no wear record.
    pub wear: Option<u64>,
}

/// Name of the genome attachment.
pub const GENOME_ATTACHMENT: &str = "genome.json";

pub use evolver::trial_record::{READING as READING_KEY, TRIAL_HEADER};

/// The [`TRIAL_HEADER`] record of `info` (the reading only when it is not `spec`).
pub fn header_record(info: &EvaluationInfo) -> TrialHeader {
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
