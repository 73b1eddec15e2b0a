//! The physical units of the standard e-puck topics (INTERFACES.md), in the one crate both
//! sides of the graph depend on: the simulator publishes them (`snn_arena::messages`),
//! the controller's `standard` input mode maps them back to the scaled [0, 1] network inputs
//! (`snn_network::messages`), and both turn wheel speeds into `cmd_vel` with the
//! differential-drive kinematics of MODEL.md §5. `snn_network` must not depend on
//! `snn_arena`, so the robot constants these maps need are restated here; a test in
//! `snn_arena::messages` checks them against the simulator's, bit for bit.
//!
//! - **IR** (`ps0/2/5`, `sensor_msgs/Range.range`, metres from the body shell): what a real
//!   e-puck driver publishes — the distance its IR lookup table gives for the raw value.
//!   The table is the Webots e-puck table the simulator's IR curve uses ([`IR_TABLE`]), so
//!   [`range_from_ir`] is the exact inverse of the curve and [`ir_from_range`] is the curve
//!   itself (the same float operations as `snn_arena::sensors::ir_scaled`). Scaled 0
//!   (nothing seen) is published as [`IR_MAX_RANGE`].
//! - **Light** (`ls0/2/5`, `sensor_msgs/Illuminance`, lux): scaled × [`LIGHT_FULL_SCALE_LUX`].
//!   The full scale is a power of two, so scaled → lux → scaled is exact in `f64`.
//! - **cmd_vel** (`geometry_msgs/Twist`): linear.x = r(ωl + ωr)/2, angular.z = r(ωr − ωl)/L,
//!   [`twist_from_wheels`], and its inverse [`wheels_from_twist`].
//! - **v_max** ([`WHEEL_SPEED_MAX`]): the drive's calibrated wheel speed, which the
//!   controller drives at and the simulator reverses at under the reading `reverse=vmax`.
//!
//! Out-of-range or non-finite readings are clamped and flagged ([`Clamped::clamped`]) so the
//! caller can warn; nothing here panics.
//!
//! ```
//! use snn_msgs::units::{ir_from_range, light_from_lux, lux_from_light, range_from_ir};
//! let r = range_from_ir(0.25);
//! assert!((ir_from_range(r).value - 0.25).abs() < 1e-15);
//! assert_eq!(light_from_lux(lux_from_light(0.3)).value, 0.3);
//! ```

/// Wheel radius of the e-puck, m (MODEL.md §5).
pub const WHEEL_RADIUS: f64 = 0.0205;
/// Distance between the e-puck's wheels, m (MODEL.md §5).
pub const AXLE_LENGTH: f64 = 0.052;
/// Wheel speed v_max in rad/s (MODEL.md §5 decision): 2.85 rad/s = 0.0584 m/s with the
/// 0.0205 m wheel radius. Calibrated so that the scripted reference pilot, driving with the
/// network's three actions, needs 700 robot steps on average from the phototaxis start zone to
/// the goal, the paper's optimum (`cargo run --release -p snn_arena --example calibrate`;
/// docs/model-notes/arena.md, "Calibration of v_max"). Here because both sides use it: the
/// controller drives at it (`snn_network::action`), the simulator reverses at it
/// under the reading `reverse=vmax`.
pub const WHEEL_SPEED_MAX: f64 = 2.85;
/// The e-puck IR lookup table: (distance from the shell in m, raw value), decreasing raw.
pub const IR_TABLE: [(f64, f64); 10] = [
    (0.0, 4095.0),
    (0.005, 2133.33),
    (0.01, 1465.73),
    (0.015, 601.46),
    (0.02, 383.84),
    (0.03, 234.93),
    (0.04, 158.03),
    (0.05, 120.0),
    (0.06, 104.09),
    (0.07, 67.19),
];
/// The range published when the IR sensor sees nothing (scaled 0), and `Range.max_range`, m.
pub const IR_MAX_RANGE: f64 = 0.07;
/// `Range.field_of_view` of the e-puck IR sensors, rad (about 15°).
pub const IR_FIELD_OF_VIEW: f32 = 0.26;
/// Illuminance of a scaled light value of 1, lux (a power of two: exact round trips).
pub const LIGHT_FULL_SCALE_LUX: f64 = 1024.0;

/// A scaled input and whether the reading had to be clamped to get it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clamped {
    /// The scaled value in [0, 1].
    pub value: f64,
    /// True when the reading was NaN, infinite or outside its physical range.
    pub clamped: bool,
}

fn ir_floor_top() -> (f64, f64) {
    (IR_TABLE[IR_TABLE.len() - 1].1, IR_TABLE[0].1)
}

/// The range (m from the shell) whose scaled IR value is `scaled` (clamped to [0, 1];
/// NaN reads as 0): the inverse of the piecewise-linear table.
pub fn range_from_ir(scaled: f64) -> f64 {
    let s = if scaled.is_nan() {
        0.0
    } else {
        scaled.clamp(0.0, 1.0)
    };
    let (floor, top) = ir_floor_top();
    let raw = floor + s * (top - floor);
    for pair in IR_TABLE.windows(2) {
        let ((d0, r0), (d1, r1)) = (pair[0], pair[1]);
        if raw >= r1 {
            return d0 + (d1 - d0) * (raw - r0) / (r1 - r0);
        }
    }
    IR_MAX_RANGE
}

/// The scaled IR input for a reported `range` (m): the IR curve. NaN and +∞ read as nothing
/// seen, negative ranges as touching (both flagged); beyond [`IR_MAX_RANGE`] reads 0.
pub fn ir_from_range(range: f64) -> Clamped {
    if range.is_nan() || range == f64::INFINITY {
        return Clamped {
            value: 0.0,
            clamped: true,
        };
    }
    let (floor, top) = ir_floor_top();
    let raw = if range <= 0.0 {
        top
    } else {
        let mut raw = floor;
        for pair in IR_TABLE.windows(2) {
            let ((d0, r0), (d1, r1)) = (pair[0], pair[1]);
            if range <= d1 {
                raw = r0 + (r1 - r0) * (range - d0) / (d1 - d0);
                break;
            }
        }
        raw
    };
    let value = ((raw - floor) / (top - floor)).clamp(0.0, 1.0);
    Clamped {
        value,
        clamped: range < 0.0,
    }
}

/// The illuminance (lux) published for a scaled light value.
pub fn lux_from_light(scaled: f64) -> f64 {
    scaled * LIGHT_FULL_SCALE_LUX
}

/// The scaled light input for a reported illuminance (lux): NaN → 0; clamped to [0, 1].
pub fn light_from_lux(lux: f64) -> Clamped {
    if lux.is_nan() {
        return Clamped {
            value: 0.0,
            clamped: true,
        };
    }
    let s = lux / LIGHT_FULL_SCALE_LUX;
    Clamped {
        value: s.clamp(0.0, 1.0),
        clamped: !(0.0..=1.0).contains(&s),
    }
}

/// `cmd_vel` (linear.x m/s, angular.z rad/s) for wheel speeds `left`, `right` (rad/s):
/// the same operations as `snn_arena::WheelSpeeds::body_velocity`.
pub fn twist_from_wheels(left: f64, right: f64) -> (f64, f64) {
    let v = WHEEL_RADIUS * (left + right) / 2.0;
    let w = WHEEL_RADIUS * (right - left) / AXLE_LENGTH;
    (v, w)
}

/// The wheel speeds `(left, right)` (rad/s) that drive `linear` m/s and `angular` rad/s:
/// the inverse of [`twist_from_wheels`] (to rounding).
pub fn wheels_from_twist(linear: f64, angular: f64) -> (f64, f64) {
    let half = angular * AXLE_LENGTH / 2.0;
    (
        (linear - half) / WHEEL_RADIUS,
        (linear + half) / WHEEL_RADIUS,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// §5 IR table: 0.01 m from the shell reads raw 1465.73, scaled (1465.73 − 67.19) /
    /// (4095 − 67.19) = 0.347 201…; both ends map to 0.07 m and 0 m.
    #[test]
    fn ir_range_inverts_the_table() {
        let s = (1465.73 - 67.19) / (4095.0 - 67.19);
        assert!((range_from_ir(s) - 0.01).abs() < 1e-15);
        assert_eq!(ir_from_range(0.01).value, s);
        assert_eq!(range_from_ir(0.0), 0.07);
        assert_eq!(range_from_ir(1.0), 0.0);
        assert_eq!(ir_from_range(0.0).value, 1.0);
        assert_eq!(ir_from_range(0.07).value, 0.0);
    }

    /// scaled → metres → scaled in f64 is within 4 ε absolute (a few roundings each
    /// way through the table's divisions; not exact in general); through the f32 of `Range.range` the error is
    /// bounded by the steepest table segment: |ds/dd| ≤ 1961.67/0.005/4027.81 ≈ 97.4 per m
    /// times the f32 half-ulp at ≤ 0.07 m (3.7e-9 m) ≈ 3.6e-7.
    #[test]
    fn ir_round_trip_error_is_bounded() {
        let mut worst32 = 0.0f64;
        for k in 0..=100_000 {
            let s = f64::from(k) / 100_000.0;
            let back = ir_from_range(range_from_ir(s));
            assert!(!back.clamped);
            assert!(
                (back.value - s).abs() <= 4.0 * f64::EPSILON,
                "{s} → {back:?}"
            );
            let back32 = ir_from_range(f64::from(range_from_ir(s) as f32));
            worst32 = worst32.max((back32.value - s).abs());
        }
        assert!(worst32 < 3.7e-7, "through f32: {worst32}");
    }

    #[test]
    fn bad_ir_ranges_clamp_and_say_so() {
        assert_eq!(
            ir_from_range(f64::NAN),
            Clamped {
                value: 0.0,
                clamped: true
            }
        );
        assert_eq!(
            ir_from_range(f64::INFINITY),
            Clamped {
                value: 0.0,
                clamped: true
            }
        );
        assert_eq!(
            ir_from_range(-0.5),
            Clamped {
                value: 1.0,
                clamped: true
            }
        );
        assert_eq!(
            ir_from_range(3.0),
            Clamped {
                value: 0.0,
                clamped: false
            }
        );
        assert_eq!(range_from_ir(f64::NAN), 0.07);
        assert_eq!(range_from_ir(7.0), 0.0);
    }

    /// Light: × 1024 and ÷ 1024 are exact for every f64 in [0, 1] (power-of-two scaling).
    #[test]
    fn light_round_trip_is_exact_and_bad_lux_clamps() {
        for k in 0..=100_000 {
            let s = f64::from(k) / 100_000.0;
            assert_eq!(
                light_from_lux(lux_from_light(s)),
                Clamped {
                    value: s,
                    clamped: false
                }
            );
        }
        assert_eq!(lux_from_light(0.5), 512.0);
        assert_eq!(
            light_from_lux(f64::NAN),
            Clamped {
                value: 0.0,
                clamped: true
            }
        );
        assert_eq!(
            light_from_lux(2048.0),
            Clamped {
                value: 1.0,
                clamped: true
            }
        );
        assert_eq!(
            light_from_lux(-1.0),
            Clamped {
                value: 0.0,
                clamped: true
            }
        );
    }

    /// §5: r = 0.0205 m, L = 0.052 m. Both wheels 2 rad/s → 0.041 m/s straight; left 0,
    /// right 2 → v = 0.0205 m/s, ω = 0.041/0.052 rad/s; and back.
    #[test]
    fn twist_follows_differential_drive_kinematics() {
        assert_eq!(twist_from_wheels(2.0, 2.0), (0.041, 0.0));
        let (v, w) = twist_from_wheels(0.0, 2.0);
        assert!((v - 0.0205).abs() < 1e-15 && (w - 0.041 / 0.052).abs() < 1e-12);
        let (l, r) = wheels_from_twist(v, w);
        assert!(l.abs() < 1e-12 && (r - 2.0).abs() < 1e-12);
    }
}
