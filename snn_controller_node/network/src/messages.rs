//! What the controller publishes for one robot step, as `snn_msgs` messages (INTERFACES.md,
//! CONTRACT.md "Message encoding"), and the `standard` input mode's map from the standard
//! e-puck topics back to the six scaled network inputs (MODEL.md §1). Written once here and
//! used both by the `snn_controller` node and by the evolver's in-process bag recorder.
//!
//! `cmd_vel` comes from the two wheel speeds by differential drive with the e-puck's wheel
//! radius 0.0205 m and axle 0.052 m ([`snn_msgs::units::twist_from_wheels`], the same float
//! operations as the simulator's kinematics). Pure: no DDS, no clock.
//!
//! ```
//! use snn_network::action::Action;
//! use snn_network::messages::{controller_messages, inputs_from_standard};
//! use snn_network::network::StepReport;
//! let report = StepReport { action: Action::Left, output_spikes: [3, 0], mean_weight: 0.5, weight_changes: 1, lrs_synapses: 2 };
//! let m = controller_messages(&report, 7, (1.0, 2.0), 448_000_000);
//! assert_eq!((m.wheel_cmd.step, m.wheel_cmd.action.as_str()), (7, "left"));
//! assert_eq!(m.cmd_vel.linear.x, 0.0205 * 3.0 / 2.0);
//! let (inputs, warnings) = inputs_from_standard([0.07, 0.07, 0.0], [512.0, 0.0, 1024.0]);
//! assert_eq!(inputs, [0.5, 0.0, 1.0, 0.0, 0.0, 1.0]);
//! assert!(warnings.is_empty());
//! ```

use std::fmt;

use snn_msgs::topics;
use snn_msgs::units::{ir_from_range, light_from_lux, twist_from_wheels, Clamped};
use snn_msgs::{Header, NetworkActivity, Time, Twist, Vector3, WheelCommand};

use crate::network::StepReport;

/// Every message the controller publishes answering one robot step.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerMessages {
    /// `wheel_cmd`: wheel speeds (rad/s), the action, the step answered.
    pub wheel_cmd: WheelCommand,
    /// `cmd_vel`: linear.x, angular.z of the same wheel speeds.
    pub cmd_vel: Twist,
    /// `network_activity`: output spikes, mean weight, weight changes, LRS synapses.
    pub network_activity: NetworkActivity,
}

/// The messages answering robot step `step` with `report` and wheel speeds `wheels`
/// (left, right rad/s), stamped `stamp_ns` (the sim time of the step answered).
pub fn controller_messages(
    report: &StepReport,
    step: u64,
    wheels: (f64, f64),
    stamp_ns: u64,
) -> ControllerMessages {
    let stamp = Time::from_nanos(stamp_ns);
    let header = Header {
        stamp,
        frame_id: String::new(),
    };
    let (left, right) = wheels;
    let (v, w) = twist_from_wheels(left, right);
    ControllerMessages {
        wheel_cmd: WheelCommand {
            header: header.clone(),
            step,
            left,
            right,
            action: report.action.as_str().to_string(),
        },
        cmd_vel: Twist {
            linear: Vector3 {
                x: v,
                y: 0.0,
                z: 0.0,
            },
            angular: Vector3 {
                x: 0.0,
                y: 0.0,
                z: w,
            },
        },
        network_activity: NetworkActivity {
            header,
            step,
            output_spikes: report.output_spikes,
            mean_weight: report.mean_weight,
            weight_changes: report.weight_changes,
            lrs_synapses: report.lrs_synapses,
        },
    }
}

/// Which standard reading a warning is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StandardInput {
    /// `ps0`, `ps2`, `ps5` by network index 0..3.
    Ir(u8),
    /// `ls0`, `ls2`, `ls5` by network index 0..3.
    Light(u8),
}

/// A standard reading that was NaN, infinite or out of its physical range and was clamped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputWarning {
    /// The reading.
    pub input: StandardInput,
    /// The value received (m or lux).
    pub received: f64,
    /// The scaled value used instead.
    pub used: f64,
}

impl fmt::Display for InputWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (topic, unit) = match self.input {
            StandardInput::Ir(k) => (topics::IR_TOPICS[usize::from(k.min(2))].name(), "m"),
            StandardInput::Light(k) => (topics::LIGHT_TOPICS[usize::from(k.min(2))].name(), "lux"),
        };
        write!(
            f,
            "{topic} reading {} {unit} is out of range; using scaled {}",
            self.received, self.used
        )
    }
}

/// The six network inputs (§1 order: light 0, 2, 5, IR 0, 2, 5) from the standard topics:
/// IR `ranges` (m from the shell, `ps0/2/5`) through the IR curve, illuminances `lux`
/// (`ls0/2/5`) ÷ 1024. NaN, infinite and out-of-range readings are clamped, each with a
/// warning; the inputs are always in [0, 1].
pub fn inputs_from_standard(ranges: [f64; 3], lux: [f64; 3]) -> ([f64; 6], Vec<InputWarning>) {
    let mut inputs = [0.0; 6];
    let mut warnings = Vec::new();
    let mut take = |slot: usize, input: StandardInput, received: f64, c: Clamped| {
        inputs[slot] = c.value;
        if c.clamped {
            warnings.push(InputWarning {
                input,
                received,
                used: c.value,
            });
        }
    };
    for (k, &l) in lux.iter().enumerate() {
        take(k, StandardInput::Light(k as u8), l, light_from_lux(l));
    }
    for (k, &r) in ranges.iter().enumerate() {
        take(3 + k, StandardInput::Ir(k as u8), r, ir_from_range(r));
    }
    (inputs, warnings)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::{Action, WHEEL_SPEED_MAX};

    /// §4 + §5: action right at v_max 2.85 → wheels (2.85, 1.425); v = 0.0205 · 4.275 / 2,
    /// ω = 0.0205 · (1.425 − 2.85) / 0.052 (turning clockwise, negative).
    #[test]
    fn commands_follow_the_action_and_the_kinematics() {
        let report = StepReport {
            action: Action::Right,
            output_spikes: [0, 4],
            mean_weight: 0.25,
            weight_changes: 3,
            lrs_synapses: 1,
        };
        let wheels = Action::Right.wheel_speeds(WHEEL_SPEED_MAX);
        let m = controller_messages(&report, 41, wheels, 2_624_000_000);
        assert_eq!(wheels, (2.85, 1.425));
        assert_eq!(
            (
                m.wheel_cmd.left,
                m.wheel_cmd.right,
                m.wheel_cmd.action.as_str()
            ),
            (2.85, 1.425, "right")
        );
        assert_eq!(
            m.wheel_cmd.header.stamp,
            Time {
                sec: 2,
                nanosec: 624_000_000
            }
        );
        assert_eq!(m.cmd_vel.linear.x, 0.0205 * (2.85 + 1.425) / 2.0);
        assert_eq!(m.cmd_vel.angular.z, 0.0205 * (1.425 - 2.85) / 0.052);
        assert!(m.cmd_vel.angular.z < 0.0);
        let a = &m.network_activity;
        assert_eq!(
            (
                a.step,
                a.output_spikes,
                a.mean_weight,
                a.weight_changes,
                a.lrs_synapses
            ),
            (41, [0, 4], 0.25, 3, 1)
        );
    }

    /// NaN IR reads as nothing seen, a negative range as touching, 2048 lux as full light,
    /// NaN lux as dark: four warnings, naming ps0, ps5, ls2 and ls5.
    #[test]
    fn bad_standard_readings_clamp_with_warnings() {
        let (inputs, warnings) =
            inputs_from_standard([f64::NAN, 0.07, -1.0], [0.0, 2048.0, f64::NAN]);
        assert_eq!(inputs, [0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        let names: Vec<String> = warnings
            .iter()
            .map(|w| w.to_string()[..3].to_string())
            .collect();
        assert_eq!(names, ["ls2", "ls5", "ps0", "ps5"]);
        assert!(warnings[0].to_string().contains("2048 lux"));
    }

    /// The standard map inverts what the simulator publishes: scaled → SI → scaled is exact
    /// for light and within 4 ε for IR carried in f64 (see `snn_msgs::units`).
    #[test]
    fn standard_inputs_invert_the_published_units() {
        use snn_msgs::units::{lux_from_light, range_from_ir};
        let want = [0.125, 0.7, 0.0, 0.347, 1.0, 0.0];
        let ranges = [
            range_from_ir(want[3]),
            range_from_ir(want[4]),
            range_from_ir(want[5]),
        ];
        let lux = [
            lux_from_light(want[0]),
            lux_from_light(want[1]),
            lux_from_light(want[2]),
        ];
        let (inputs, warnings) = inputs_from_standard(ranges, lux);
        assert!(warnings.is_empty());
        assert_eq!(inputs[..3], want[..3]);
        for k in 3..6 {
            assert!((inputs[k] - want[k]).abs() <= 4.0 * f64::EPSILON);
        }
    }
}
