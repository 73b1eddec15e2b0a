//! Encoding one robot step of a [`Trial`] onto every topic of INTERFACES.md: decode nothing,
//! decide nothing; the message contents come from the core's `Observation` and `TrialStatus`
//! and the units of [`arena_sim_node::units`].

use anyhow::anyhow;
use arena_sim_node::units::{lux_from_light, range_from_ir, IR_FIELD_OF_VIEW, IR_MAX_RANGE};
use arena_sim_node::{Observation, Task, Trial, TrialStatus, ROBOT_STEP_SECONDS};
use graph_runtime::GraphNode;
use ros2_client::Publisher;
use snn_msgs::topics;
use snn_msgs::{
    Bumper, Clock, Header, Illuminance, Odometry, Point, Pose, PoseWithCovariance, Quaternion, Range, SensorFrame, Time,
    TrialStatus as StatusMsg, Twist, TwistWithCovariance, Vector3,
};

/// Nanoseconds of sim time per robot step (64 ms).
pub const STEP_NS: u64 = (ROBOT_STEP_SECONDS * 1e9 + 0.5) as u64;

/// Which topics a step is published on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TopicSet {
    /// Every sim topic of INTERFACES.md (ps*, ls*, bumper, sensor_frame, odom, clock, trial_status).
    All,
    /// Only sensor_frame and trial_status (the lock-step minimum; faster).
    Frame,
}

/// The sim's publishers. Fields drop before the node that owns their participant.
pub struct Outputs {
    ps: [Publisher<Range>; 3],
    ls: [Publisher<Illuminance>; 3],
    bumper: Publisher<Bumper>,
    frame: Publisher<SensorFrame>,
    odom: Publisher<Odometry>,
    clock: Publisher<Clock>,
    status: Publisher<StatusMsg>,
    set: TopicSet,
}

fn publish<M: serde::Serialize + std::fmt::Debug>(p: &Publisher<M>, m: M, topic: &str) -> anyhow::Result<()> {
    p.publish(m).map_err(|e| anyhow!("publishing {topic}: {e:?}"))
}

fn header(step: u64, frame_id: &str) -> Header {
    Header { stamp: Time::from_nanos(step * STEP_NS), frame_id: frame_id.to_owned() }
}

const IR_FRAMES: [&str; 3] = ["ps0", "ps2", "ps5"];
const LIGHT_FRAMES: [&str; 3] = ["ls0", "ls2", "ls5"];

/// The status message for `status` of trial `trial_id`.
pub fn status_message(trial_id: u32, status: &TrialStatus) -> StatusMsg {
    StatusMsg {
        header: header(status.step, "odom"),
        trial_id,
        task: status.task.as_str().to_owned(),
        phase: status.phase,
        step: status.step,
        fitness: status.fitness,
        reached_r1: status.reached_r1,
        reached_r2: status.task == Task::TMaze && status.reached_goal,
        reached_goal: status.reached_goal,
        done: status.done,
    }
}

/// The sensor frame of observation `obs` (scaled readings exactly as the network takes them).
pub fn frame_message(trial_id: u32, obs: &Observation) -> SensorFrame {
    SensorFrame {
        header: header(obs.step, "base_link"),
        step: obs.step,
        trial_id,
        phase: obs.phase,
        light: obs.sensors.light,
        ir: obs.sensors.ir,
        bump_left: obs.sensors.bump_left,
        bump_right: obs.sensors.bump_right,
    }
}

fn odom_message(obs: &Observation) -> Odometry {
    let position = Point { x: obs.pose.x, y: obs.pose.y, z: 0.0 };
    let pose = PoseWithCovariance { pose: Pose { position, orientation: Quaternion::from_yaw(obs.pose.heading) }, ..PoseWithCovariance::default() };
    let twist = Twist {
        linear: Vector3 { x: obs.velocity.0, ..Vector3::default() },
        angular: Vector3 { z: obs.velocity.1, ..Vector3::default() },
    };
    let twist = TwistWithCovariance { twist, ..TwistWithCovariance::default() };
    Odometry { header: header(obs.step, "odom"), child_frame_id: "base_link".into(), pose, twist }
}

impl Outputs {
    /// Creates every publisher on `node`.
    pub fn new(node: &mut GraphNode, set: TopicSet) -> anyhow::Result<Outputs> {
        let ps = [node.publish_to(&topics::PS0)?, node.publish_to(&topics::PS2)?, node.publish_to(&topics::PS5)?];
        let ls = [node.publish_to(&topics::LS0)?, node.publish_to(&topics::LS2)?, node.publish_to(&topics::LS5)?];
        Ok(Outputs {
            ps,
            ls,
            bumper: node.publish_to(&topics::BUMPER)?,
            frame: node.publish_to(&topics::SENSOR_FRAME)?,
            odom: node.publish_to(&topics::ODOM)?,
            clock: node.publish_to(&topics::CLOCK)?,
            status: node.publish_to(&topics::TRIAL_STATUS)?,
            set,
        })
    }

    /// Publishes the current step of `trial`: its sensors (unless the trial is over), pose,
    /// clock and status.
    pub fn step(&self, trial_id: u32, trial: &Trial) -> anyhow::Result<()> {
        let obs = trial.observation();
        let all = self.set == TopicSet::All;
        if all {
            publish(&self.clock, Clock { clock: Time::from_nanos(obs.step * STEP_NS) }, "clock")?;
            publish(&self.odom, odom_message(obs), "odom")?;
        }
        if !trial.is_done() {
            if all {
                self.sensors(obs)?;
            }
            publish(&self.frame, frame_message(trial_id, obs), "sensor_frame")?;
        }
        publish(&self.status, status_message(trial_id, &trial.status()), "trial_status")
    }

    /// Re-sends the sensor frame of the current step (lock-step, answer overdue).
    pub fn resend_frame(&self, trial_id: u32, trial: &Trial) -> anyhow::Result<()> {
        publish(&self.frame, frame_message(trial_id, trial.observation()), "sensor_frame")
    }

    fn sensors(&self, obs: &Observation) -> anyhow::Result<()> {
        for k in 0..3 {
            let range = Range {
                header: header(obs.step, IR_FRAMES[k]),
                radiation_type: Range::INFRARED,
                field_of_view: IR_FIELD_OF_VIEW as f32,
                min_range: 0.0,
                max_range: IR_MAX_RANGE as f32,
                range: range_from_ir(obs.sensors.ir[k]) as f32,
                ..Range::default()
            };
            publish(&self.ps[k], range, IR_FRAMES[k])?;
            let lux = Illuminance { header: header(obs.step, LIGHT_FRAMES[k]), illuminance: lux_from_light(obs.sensors.light[k]), variance: 0.0 };
            publish(&self.ls[k], lux, LIGHT_FRAMES[k])?;
        }
        let bump = Bumper { header: header(obs.step, "base_link"), left: obs.sensors.bump_left, right: obs.sensors.bump_right };
        publish(&self.bumper, bump, "bumper")
    }
}
