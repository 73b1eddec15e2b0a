//! The project's own interfaces, ROS package `snn_msgs`: the Rust twins of `msg/*.msg` and
//! `srv/*.srv` (the files are the definition texts, included verbatim).

use serde::{Deserialize, Serialize};

use crate::message::{ros_message, ros_service};
use crate::standard::Header;

/// `snn_msgs/msg/SensorFrame`: one robot step's six network inputs (scaled to [0, 1]) plus
/// bump flags, step index, trial id and phase (MODEL.md §1).
///
/// ```
/// use snn_msgs::SensorFrame;
/// let f = SensorFrame { light: [0.1, 0.2, 0.3], ir: [0.4, 0.5, 0.6], ..Default::default() };
/// assert_eq!(f.network_inputs(), [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SensorFrame {
    /// Sim time of the robot step.
    pub header: Header,
    /// Robot step index within the trial.
    pub step: u64,
    /// Trial this frame belongs to.
    pub trial_id: u32,
    /// Task phase (1 or 2 in the T-maze, 1 in phototaxis).
    pub phase: u8,
    /// Light sensors at e-puck positions 0, 2, 5, scaled.
    pub light: [f64; 3],
    /// IR proximity sensors at e-puck positions 0, 2, 5, scaled.
    pub ir: [f64; 3],
    /// Left bumper touching.
    pub bump_left: bool,
    /// Right bumper touching.
    pub bump_right: bool,
}

impl SensorFrame {
    /// The six inputs in MODEL.md §1 order: light0, light2, light5, ir0, ir2, ir5.
    pub fn network_inputs(&self) -> [f64; 6] {
        let [l0, l2, l5] = self.light;
        let [i0, i2, i5] = self.ir;
        [l0, l2, l5, i0, i2, i5]
    }
}
ros_message!(
    SensorFrame,
    "snn_msgs",
    "msg",
    "SensorFrame",
    include_str!("../msg/SensorFrame.msg"),
    [Header]
);

/// `snn_msgs/msg/WheelCommand`: wheel speeds (rad/s) answering robot step `step` (MODEL.md §4).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct WheelCommand {
    /// Time the command was made.
    pub header: Header,
    /// Robot step index this command answers.
    pub step: u64,
    /// Left wheel speed, rad/s.
    pub left: f64,
    /// Right wheel speed, rad/s.
    pub right: f64,
    /// Action name: `"forward"`, `"left"` or `"right"`.
    pub action: String,
}
ros_message!(
    WheelCommand,
    "snn_msgs",
    "msg",
    "WheelCommand",
    include_str!("../msg/WheelCommand.msg"),
    [Header]
);

/// `snn_msgs/msg/Bumper`: bump sensors (not a network input).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Bumper {
    /// Sim time of the reading.
    pub header: Header,
    /// Left bumper touching.
    pub left: bool,
    /// Right bumper touching.
    pub right: bool,
}
ros_message!(
    Bumper,
    "snn_msgs",
    "msg",
    "Bumper",
    include_str!("../msg/Bumper.msg"),
    [Header]
);

/// `snn_msgs/msg/TrialStatus`: progress of the running trial (MODEL.md §6, §7).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TrialStatus {
    /// Sim time of the status.
    pub header: Header,
    /// Trial id given to `start_trial`.
    pub trial_id: u32,
    /// `"phototaxis"` or `"tmaze"`.
    pub task: String,
    /// Task phase.
    pub phase: u8,
    /// Robot step index.
    pub step: u64,
    /// Fitness so far.
    pub fitness: f64,
    /// The robot has reached R1.
    pub reached_r1: bool,
    /// The robot has reached R2 (T-maze).
    pub reached_r2: bool,
    /// The robot has reached the goal (phototaxis light, or T-maze R2).
    pub reached_goal: bool,
    /// The trial is over.
    pub done: bool,
}
ros_message!(
    TrialStatus,
    "snn_msgs",
    "msg",
    "TrialStatus",
    include_str!("../msg/TrialStatus.msg"),
    [Header]
);

/// `snn_msgs/msg/NetworkActivity`: one robot step of network activity (the paper's Figure 10).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct NetworkActivity {
    /// Sim time of the robot step.
    pub header: Header,
    /// Robot step index.
    pub step: u64,
    /// Spikes of output neurons 0 and 1 during the step.
    pub output_spikes: [u32; 2],
    /// Mean synaptic weight after the step.
    pub mean_weight: f64,
    /// Weight changes during the step.
    pub weight_changes: u32,
    /// Synapses in the low-resistance state after the step.
    pub lrs_synapses: u32,
}
ros_message!(
    NetworkActivity,
    "snn_msgs",
    "msg",
    "NetworkActivity",
    include_str!("../msg/NetworkActivity.msg"),
    [Header]
);

/// Request half of `srv/SetGenome.srv` (kept equal to the file by a test).
pub const SET_GENOME_REQUEST_DEFINITION: &str =
    "string genome_json\nstring synapse_type\nstring low_low\nstring reading\nbool for_trial\nuint32 trial_id\n";
/// Response half of `srv/SetGenome.srv`.
pub const SET_GENOME_RESPONSE_DEFINITION: &str =
    "bool accepted\nstring message\nstring genome_id\n";
/// Request half of `srv/StartTrial.srv`.
pub const START_TRIAL_REQUEST_DEFINITION: &str =
    "string task\nuint64 seed\nuint32 trial_id\nstring mode\nstring reading\nstring phases\nstring cutoff\n";
/// Response half of `srv/StartTrial.srv`.
pub const START_TRIAL_RESPONSE_DEFINITION: &str =
    "bool accepted\nstring message\nfloat64 start_x\nfloat64 start_y\nfloat64 start_theta\n";

/// `snn_msgs/srv/SetGenome` request: a genome as JSON and its synapse type.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct SetGenomeRequest {
    /// Genome JSON (the controller's `Genome::to_json` format).
    pub genome_json: String,
    /// `"unipolar"`, `"bipolar"` or `"constant"`.
    pub synapse_type: String,
    /// The §4 (low, low) reading: `""` or `"forward"` (MODEL.md), `"stop"`, `"keep"`,
    /// `"left"`, `"right"`.
    pub low_low: String,
    /// The network's reading of §3.1/§3.5 in the readings' text form: `""` or `"spec"`
    /// (MODEL.md), e.g. `"input=mean-in,coincidence=consecutive"`.
    pub reading: String,
    /// Whether the network is loaded for trial [`Self::trial_id`]: the controller then steps
    /// only that trial's frames, from step 0 on, each once and in order, then the next trial
    /// id's the same way (a retest on the network as it is), and drops every other frame until
    /// the next `set_genome` or `reset`. `false` (the default): frames of any trial, as before.
    pub for_trial: bool,
    /// The trial the network is loaded for, when [`Self::for_trial`].
    pub trial_id: u32,
}
ros_message!(
    SetGenomeRequest,
    "snn_msgs",
    "srv",
    "SetGenome_Request",
    SET_GENOME_REQUEST_DEFINITION,
    []
);

/// `snn_msgs/srv/SetGenome` response.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct SetGenomeResponse {
    /// Whether the genome replaced the old one.
    pub accepted: bool,
    /// Why it was refused, or a short confirmation.
    pub message: String,
    /// Identifier of the genome now running.
    pub genome_id: String,
}
ros_message!(
    SetGenomeResponse,
    "snn_msgs",
    "srv",
    "SetGenome_Response",
    SET_GENOME_RESPONSE_DEFINITION,
    []
);

/// Marker for the `snn_msgs/srv/SetGenome` service.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SetGenome;
ros_service!(
    SetGenome,
    "snn_msgs",
    "SetGenome",
    SetGenomeRequest,
    SetGenomeResponse
);

/// `snn_msgs/srv/StartTrial` request.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct StartTrialRequest {
    /// `"phototaxis"` or `"tmaze"`.
    pub task: String,
    /// Seed of the trial's RNG.
    pub seed: u64,
    /// Trial id echoed in `sensor_frame` and `trial_status`.
    pub trial_id: u32,
    /// `"realtime"` or `"lockstep"`.
    pub mode: String,
    /// The arena's reading (§5–§7): `""` or `"spec"` (MODEL.md), or `key=value` changes
    /// (`snn_arena::reading::ArenaReading`'s text form).
    pub reading: String,
    /// The phases the trial takes: `""` or `"whole"`, `"phase1"`, `"phase2"` (T-maze only;
    /// `snn_arena::TrialPhases`).
    pub phases: String,
    /// The evolver's cutoff of this run: `""` (the trial runs to its end), or a float64 in
    /// text (shortest round trip): the trial ends, cut short, after the first robot step that
    /// does not end it and whose fitness bound (`snn_arena::Trial::fitness_bound`) is strictly
    /// worse than it (`snn_arena::Trial::bound_is_worse`). Its last `trial_status` then says
    /// so in its frame id ([`TRIAL_CUT_FRAME`]).
    pub cutoff: String,
}

/// The `header.frame_id` prefix of the last `trial_status` of a trial ended at its cutoff
/// (`StartTrialRequest::cutoff`), followed by the run's fitness bound at that step as text
/// (shortest round trip, so it reads back to the same float64); every other status has an
/// empty frame id.
pub const TRIAL_CUT_FRAME: &str = "cutoff=";
ros_message!(
    StartTrialRequest,
    "snn_msgs",
    "srv",
    "StartTrial_Request",
    START_TRIAL_REQUEST_DEFINITION,
    []
);

/// `snn_msgs/srv/StartTrial` response with the robot's start pose.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StartTrialResponse {
    /// Whether the trial started.
    pub accepted: bool,
    /// Why it was refused, or a short confirmation.
    pub message: String,
    /// Start x, m.
    pub start_x: f64,
    /// Start y, m.
    pub start_y: f64,
    /// Start heading, rad, CCW from +x.
    pub start_theta: f64,
}
ros_message!(
    StartTrialResponse,
    "snn_msgs",
    "srv",
    "StartTrial_Response",
    START_TRIAL_RESPONSE_DEFINITION,
    []
);

/// Marker for the `snn_msgs/srv/StartTrial` service.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StartTrial;
ros_service!(
    StartTrial,
    "snn_msgs",
    "StartTrial",
    StartTrialRequest,
    StartTrialResponse
);
