//! What the simulator publishes for one observation, as `snn_msgs` messages (INTERFACES.md,
//! CONTRACT.md "Message encoding"): written once here and used both by the `arena_sim` node
//! and by the evolver's in-process bag recorder, so a bag recorded either way holds the same
//! messages.
//!
//! Units (see [`snn_msgs::units`]): `ps*` ranges in metres from the body shell through the
//! exact inverse of the IR curve (carried as `f32` by `sensor_msgs/Range`); `ls*` in lux,
//! scaled × 1024 (exact); `sensor_frame` carries the scaled values themselves (`f64`, what
//! the lock-step controller feeds the network bit for bit); `odom` is the ground-truth pose
//! in frame `odom`, child `base_link`, with the twist of the last motion in `base_link`.
//! Every header stamp is `stamp_ns` (sim time of the robot step). Pure: no DDS, no clock.
//!
//! ```
//! use snn_arena::{messages::sensor_messages, Task, Trial};
//! let trial = Trial::new(Task::TMaze, 3);
//! let m = sensor_messages(trial.observation(), &trial.status(), 0, 0);
//! assert_eq!(m.sensor_frame.step, 0);
//! assert_eq!(m.trial_status.task, "tmaze");
//! assert_eq!(m.odom.child_frame_id, "base_link");
//! ```

use snn_msgs::units::{lux_from_light, range_from_ir, IR_FIELD_OF_VIEW, IR_MAX_RANGE};
use snn_msgs::{
    Bumper, Clock, Header, Illuminance, Odometry, Point, Pose as PoseMsg, PoseWithCovariance,
    Quaternion, Range, SensorFrame, Time, TrialStatus, Twist, TwistWithCovariance, Vector3,
};

use crate::task::Task;
use crate::trial::{Observation, TrialProgress};

/// Frame of the robot body (`sensor_frame`, `bumper`, `odom`'s child).
pub const BASE_FRAME: &str = "base_link";
/// Frame of the odometry (the arena's fixed frame).
// names-once: a TF frame id, which REP 105 names like the odom topic
pub const ODOM_FRAME: &str = "odom";
/// Frames of the IR sensors, in network order (e-puck positions 0, 2, 5).
// names-once: TF frame ids, named like each sensor's topic
pub const IR_FRAMES: [&str; 3] = ["ps0", "ps2", "ps5"];
/// Frames of the light sensors, in network order (e-puck positions 0, 2, 5).
// names-once: TF frame ids, named like each sensor's topic
pub const LIGHT_FRAMES: [&str; 3] = ["ls0", "ls2", "ls5"];

/// Every message the simulator publishes for one observation.
#[derive(Debug, Clone, PartialEq)]
pub struct SimMessages {
    /// `ps0`, `ps2`, `ps5`.
    pub ps: [Range; 3],
    /// `ls0`, `ls2`, `ls5`.
    pub ls: [Illuminance; 3],
    /// `sensor_frame`.
    pub sensor_frame: SensorFrame,
    /// `bumper`.
    pub bumper: Bumper,
    /// `odom`.
    pub odom: Odometry,
    /// `clock`.
    pub clock: Clock,
    /// `trial_status`.
    pub trial_status: TrialStatus,
}

fn header(stamp: Time, frame: &str) -> Header {
    Header {
        stamp,
        frame_id: frame.to_string(),
    }
}

/// The `sensor_msgs/Range` of one IR value (scaled `ir`).
pub fn range_message(ir: f64, frame: &str, stamp: Time) -> Range {
    Range {
        header: header(stamp, frame),
        radiation_type: Range::INFRARED,
        field_of_view: IR_FIELD_OF_VIEW,
        min_range: 0.0,
        max_range: IR_MAX_RANGE as f32,
        range: range_from_ir(ir) as f32,
        ..Default::default()
    }
}

/// The `sensor_msgs/Illuminance` of one light value (scaled `light`); variance 0 (unknown).
pub fn illuminance_message(light: f64, frame: &str, stamp: Time) -> Illuminance {
    Illuminance {
        header: header(stamp, frame),
        illuminance: lux_from_light(light),
        variance: 0.0,
    }
}

/// The `snn_msgs/TrialStatus` of `status` for trial `trial_id`. `reached_r2` is the T-maze's
/// goal; `reached_goal` is the goal of either task.
pub fn trial_status_message(status: &TrialProgress, trial_id: u32, stamp: Time) -> TrialStatus {
    TrialStatus {
        header: header(stamp, ""),
        trial_id,
        task: status.task.as_str().to_string(),
        phase: status.phase,
        step: status.step,
        fitness: status.fitness,
        reached_r1: status.reached_r1,
        reached_r2: status.task == Task::TMaze && status.reached_goal,
        reached_goal: status.reached_goal,
        done: status.done,
    }
}

/// Every message the simulator publishes for observation `obs` of trial `trial_id` with run
/// status `status`, stamped `stamp_ns` (sim time, ns).
pub fn sensor_messages(
    obs: &Observation,
    status: &TrialProgress,
    trial_id: u32,
    stamp_ns: u64,
) -> SimMessages {
    let stamp = Time::from_nanos(stamp_ns);
    let s = &obs.sensors;
    let ps = std::array::from_fn(|k| range_message(s.ir[k], IR_FRAMES[k], stamp));
    let ls = std::array::from_fn(|k| illuminance_message(s.light[k], LIGHT_FRAMES[k], stamp));
    let sensor_frame = SensorFrame {
        header: header(stamp, BASE_FRAME),
        step: obs.step,
        trial_id,
        phase: obs.phase,
        light: s.light,
        ir: s.ir,
        bump_left: s.bump_left,
        bump_right: s.bump_right,
    };
    let bumper = Bumper {
        header: header(stamp, BASE_FRAME),
        left: s.bump_left,
        right: s.bump_right,
    };
    let (linear, angular) = obs.velocity;
    let odom = Odometry {
        header: header(stamp, ODOM_FRAME),
        child_frame_id: BASE_FRAME.to_string(),
        pose: PoseWithCovariance {
            pose: PoseMsg {
                position: Point {
                    x: obs.pose.x,
                    y: obs.pose.y,
                    z: 0.0,
                },
                orientation: Quaternion::from_yaw(obs.pose.heading),
            },
            covariance: [0.0; 36],
        },
        twist: TwistWithCovariance {
            twist: Twist {
                linear: Vector3 {
                    x: linear,
                    y: 0.0,
                    z: 0.0,
                },
                angular: Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: angular,
                },
            },
            covariance: [0.0; 36],
        },
    };
    SimMessages {
        ps,
        ls,
        sensor_frame,
        bumper,
        odom,
        clock: Clock { clock: stamp },
        trial_status: trial_status_message(status, trial_id, stamp),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Pose;
    use crate::sensors::SensorValues;

    fn obs() -> Observation {
        Observation {
            step: 12,
            phase: 2,
            pose: Pose::new(0.25, -0.5, std::f64::consts::FRAC_PI_2),
            velocity: (0.05, -0.25),
            sensors: SensorValues {
                light: [0.5, 0.25, 0.0],
                ir: [1.0, 0.0, 0.5],
                bump_left: true,
                bump_right: false,
            },
            reversing: false,
        }
    }

    fn status() -> TrialProgress {
        TrialProgress {
            task: Task::TMaze,
            step: 12,
            phase: 2,
            fitness: 4006.0,
            reached_r1: true,
            reached_goal: false,
            done: false,
            steps_phase1: 6,
            steps_phase2: 6,
        }
    }

    /// Hand-worked: 0.768 s = 12 × 64 ms; heading π/2 → q = (0, 0, sin π/4, cos π/4);
    /// light 0.5 → 512 lux, 0.25 → 256 lux; IR 1 → 0 m, 0 → 0.07 m (§5 table ends).
    #[test]
    fn every_field_follows_the_observation() {
        let m = sensor_messages(&obs(), &status(), 3, 768_000_000);
        let t = Time {
            sec: 0,
            nanosec: 768_000_000,
        };
        assert_eq!(m.clock.clock, t);
        assert_eq!(
            [
                m.ls[0].illuminance,
                m.ls[1].illuminance,
                m.ls[2].illuminance
            ],
            [512.0, 256.0, 0.0]
        );
        assert_eq!((m.ps[0].range, m.ps[1].range), (0.0, 0.07));
        assert_eq!(m.ps[2].header.frame_id, "ps5");
        assert_eq!(m.ps[1].radiation_type, Range::INFRARED);
        assert!(m.ps.iter().chain([&m.ps[0]]).all(|r| r.header.stamp == t));
        assert_eq!(
            m.sensor_frame.network_inputs(),
            [0.5, 0.25, 0.0, 1.0, 0.0, 0.5]
        );
        assert_eq!(
            (
                m.sensor_frame.step,
                m.sensor_frame.trial_id,
                m.sensor_frame.phase
            ),
            (12, 3, 2)
        );
        assert_eq!((m.bumper.left, m.bumper.right), (true, false));
        let q = m.odom.pose.pose.orientation;
        let h = std::f64::consts::FRAC_PI_4;
        assert!((q.z - h.sin()).abs() < 1e-15 && (q.w - h.cos()).abs() < 1e-15 && q.x == 0.0);
        assert!((q.yaw() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(
            m.odom.pose.pose.position,
            Point {
                x: 0.25,
                y: -0.5,
                z: 0.0
            }
        );
        assert_eq!(
            (m.odom.twist.twist.linear.x, m.odom.twist.twist.angular.z),
            (0.05, -0.25)
        );
        assert_eq!(
            (
                m.odom.header.frame_id.as_str(),
                m.odom.child_frame_id.as_str()
            ),
            ("odom", "base_link")
        );
        let s = &m.trial_status;
        assert_eq!(
            (s.trial_id, s.task.as_str(), s.phase, s.step, s.fitness),
            (3, "tmaze", 2, 12, 4006.0)
        );
        assert!(s.reached_r1 && !s.reached_r2 && !s.reached_goal && !s.done);
    }

    /// reached_r2 only for the T-maze: a phototaxis goal is not an R2.
    #[test]
    fn reached_r2_is_the_tmaze_goal_only() {
        let mut st = status();
        st.reached_goal = true;
        assert!(trial_status_message(&st, 0, Time::default()).reached_r2);
        st.task = Task::Phototaxis;
        let m = trial_status_message(&st, 0, Time::default());
        assert!(m.reached_goal && !m.reached_r2 && m.task == "phototaxis");
    }
    /// The robot constants `snn_msgs::units` restates (so the controller needs no simulator)
    /// are the simulator's bit for bit (§5); its IR map is `sensors::ir_scaled` bit for bit
    /// from touching to beyond the range, and its twist the kinematics of `WheelSpeeds`.
    #[test]
    fn units_restate_the_simulator_exactly() {
        use crate::robot::{WheelSpeeds, AXLE_LENGTH, WHEEL_RADIUS};
        use crate::sensors::{ir_scaled, IR_RANGE, IR_TABLE};
        use snn_msgs::units;
        assert_eq!(units::IR_TABLE, IR_TABLE);
        assert_eq!(units::IR_MAX_RANGE, IR_RANGE);
        assert_eq!(
            (units::WHEEL_RADIUS, units::AXLE_LENGTH),
            (WHEEL_RADIUS, AXLE_LENGTH)
        );
        for k in 0..=10_000 {
            let d = f64::from(k) * 1e-5 - 0.001; // −1 mm … 99 mm
            let want = ir_scaled(Some(d));
            assert_eq!(
                units::ir_from_range(d).value.to_bits(),
                want.to_bits(),
                "d = {d}"
            );
            let (l, r) = (f64::from(k) * 6e-4 - 3.0, 3.0 - f64::from(k) * 5e-4);
            assert_eq!(
                units::twist_from_wheels(l, r),
                WheelSpeeds::new(l, r).body_velocity()
            );
        }
    }
}
