//! The physical units of the standard ROS 2 topics (INTERFACES.md), in one place for both
//! sides of the graph: the simulator publishes them, the controller in `standard` input mode
//! maps them back to the scaled [0, 1] network inputs (MODEL.md §1, §5), and both convert
//! between wheel speeds and `cmd_vel` with the e-puck kinematics of §5.
//!
//! - **IR** (`ps0/2/5`, `sensor_msgs/Range`, metres from the body shell): the inverse of the
//!   IR response curve [`crate::sensors::ir_scaled`] (piecewise linear, strictly decreasing),
//!   so a range a real e-puck reports means what the evolved network saw in the simulator.
//!   Scaled 0 (nothing seen) is published as [`IR_MAX_RANGE`].
//! - **Light** (`ls0/2/5`, `sensor_msgs/Illuminance`, lux): scaled × [`LIGHT_FULL_SCALE_LUX`].
//!   The full scale is a power of two, so scaled → lux → scaled is exact in `f64`.
//! - **cmd_vel** (`geometry_msgs/Twist`): linear.x = r(ωl + ωr)/2, angular.z = r(ωr − ωl)/L
//!   ([`crate::WheelSpeeds::body_velocity`]) and its inverse [`wheels_from_twist`].
//!
//! Out-of-range or non-finite readings are clamped ([`Clamped::clamped`] says so, for a
//! warning); nothing here panics. Pure: no DDS, no clock, no I/O.
//!
//! ```
//! use arena_sim_node::units::{range_from_ir, ir_from_range, lux_from_light, light_from_lux};
//! let r = range_from_ir(0.347_201);
//! assert!((ir_from_range(r).value - 0.347_201).abs() < 1e-12);
//! assert_eq!(light_from_lux(lux_from_light(0.3)).value, 0.3);
//! ```

use crate::robot::{WheelSpeeds, AXLE_LENGTH, WHEEL_RADIUS};
use crate::sensors::{ir_scaled, IR_RANGE, IR_TABLE};

/// The range published when the IR sensor sees nothing (scaled 0), and `Range.max_range`, m.
pub const IR_MAX_RANGE: f64 = IR_RANGE;
/// `Range.field_of_view` of the e-puck IR sensors, rad (about 15°).
pub const IR_FIELD_OF_VIEW: f64 = 0.26;
/// Illuminance of a scaled light reading of 1, lux (a power of two: exact round trips).
pub const LIGHT_FULL_SCALE_LUX: f64 = 1024.0;

/// A scaled input and whether the reading had to be clamped into range to get it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clamped {
    /// The scaled value in [0, 1].
    pub value: f64,
    /// True when the reading was NaN, infinite or outside its physical range.
    pub clamped: bool,
}

/// The range (m from the shell) whose IR reading is `scaled` (clamped to [0, 1]; NaN → 0).
pub fn range_from_ir(scaled: f64) -> f64 {
    let s = if scaled.is_nan() { 0.0 } else { scaled.clamp(0.0, 1.0) };
    let (floor, top) = (IR_TABLE[IR_TABLE.len() - 1].1, IR_TABLE[0].1);
    let raw = floor + s * (top - floor);
    for pair in IR_TABLE.windows(2) {
        let ((d0, r0), (d1, r1)) = (pair[0], pair[1]);
        if raw >= r1 {
            return d0 + (d1 - d0) * (raw - r0) / (r1 - r0);
        }
    }
    IR_MAX_RANGE
}

/// The scaled IR input for a reported `range` (m). NaN and +∞ read as nothing seen, negative
/// ranges as touching, ranges beyond [`IR_MAX_RANGE`] as nothing seen; all but the last are
/// flagged as clamped.
pub fn ir_from_range(range: f64) -> Clamped {
    if range.is_nan() || range == f64::INFINITY {
        return Clamped { value: 0.0, clamped: true };
    }
    let clamped = range < 0.0;
    let value = ir_scaled(Some(range.max(0.0))).clamp(0.0, 1.0);
    Clamped { value, clamped }
}

/// The illuminance (lux) published for a scaled light reading.
pub fn lux_from_light(scaled: f64) -> f64 {
    scaled * LIGHT_FULL_SCALE_LUX
}

/// The scaled light input for a reported illuminance (lux): NaN → 0, clamped to [0, 1].
pub fn light_from_lux(lux: f64) -> Clamped {
    if lux.is_nan() {
        return Clamped { value: 0.0, clamped: true };
    }
    let s = lux / LIGHT_FULL_SCALE_LUX;
    Clamped { value: s.clamp(0.0, 1.0), clamped: !(0.0..=1.0).contains(&s) }
}

/// `cmd_vel` (linear.x m/s, angular.z rad/s) for two wheel speeds (rad/s), §5 kinematics.
pub fn twist_from_wheels(wheels: WheelSpeeds) -> (f64, f64) {
    wheels.body_velocity()
}

/// The wheel speeds (rad/s) that drive `linear` m/s and `angular` rad/s: the inverse of
/// [`twist_from_wheels`]. Non-finite input gives NaN wheels, which
/// [`WheelSpeeds::sanitised`] (applied by every robot step) turns into 0.
pub fn wheels_from_twist(linear: f64, angular: f64) -> WheelSpeeds {
    let half = angular * AXLE_LENGTH / 2.0;
    WheelSpeeds::new((linear - half) / WHEEL_RADIUS, (linear + half) / WHEEL_RADIUS)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// §5 IR table: at a table point the published range is the table distance, and the
    /// controller's mapping gives the scaled value back.
    #[test]
    fn ir_range_is_the_inverse_of_the_response_curve() {
        // 0.01 m from the shell reads raw 1465.73: scaled (1465.73 − 67.19)/(4095 − 67.19).
        let s = (1465.73 - 67.19) / (4095.0 - 67.19);
        assert!((range_from_ir(s) - 0.01).abs() < 1e-15);
        assert_eq!(range_from_ir(0.0), 0.07);
        assert_eq!(range_from_ir(1.0), 0.0);
        for k in 0..=1000 {
            let s = f64::from(k) / 1000.0;
            let back = ir_from_range(range_from_ir(s));
            assert!((back.value - s).abs() < 1e-12 && !back.clamped, "{s} → {back:?}");
            // through float32, as sensor_msgs/Range carries it
            let back32 = ir_from_range(f64::from(range_from_ir(s) as f32));
            assert!((back32.value - s).abs() < 2e-4, "{s} → {back32:?}");
        }
    }

    #[test]
    fn bad_ir_ranges_clamp_and_say_so() {
        assert_eq!(ir_from_range(f64::NAN), Clamped { value: 0.0, clamped: true });
        assert_eq!(ir_from_range(f64::INFINITY), Clamped { value: 0.0, clamped: true });
        assert_eq!(ir_from_range(-0.5), Clamped { value: 1.0, clamped: true });
        assert_eq!(ir_from_range(3.0), Clamped { value: 0.0, clamped: false });
    }

    #[test]
    fn light_round_trip_is_exact_and_bad_lux_clamps() {
        for k in 0..=1000 {
            let s = f64::from(k) / 1000.0;
            assert_eq!(light_from_lux(lux_from_light(s)), Clamped { value: s, clamped: false });
        }
        assert_eq!(lux_from_light(0.5), 512.0);
        assert_eq!(light_from_lux(f64::NAN), Clamped { value: 0.0, clamped: true });
        assert_eq!(light_from_lux(2048.0), Clamped { value: 1.0, clamped: true });
        assert_eq!(light_from_lux(-1.0), Clamped { value: 0.0, clamped: true });
    }

    /// §5: r = 0.0205 m, L = 0.052 m. Both wheels 2 rad/s → 0.041 m/s straight; left 0,
    /// right 2 → v = 0.0205, ω = 0.041/0.052.
    #[test]
    fn twist_follows_differential_drive_kinematics() {
        assert_eq!(twist_from_wheels(WheelSpeeds::new(2.0, 2.0)), (0.041, 0.0));
        let (v, w) = twist_from_wheels(WheelSpeeds::new(0.0, 2.0));
        assert!((v - 0.0205).abs() < 1e-15 && (w - 0.041 / 0.052).abs() < 1e-12);
        let back = wheels_from_twist(v, w);
        assert!(back.left.abs() < 1e-12 && (back.right - 2.0).abs() < 1e-12);
    }
}
