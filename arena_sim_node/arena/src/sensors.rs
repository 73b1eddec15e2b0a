//! Light and IR sensors at e-puck positions 0, 2 and 5 (MODEL.md §5): geometry, the IR
//! response curve, the light irradiance and its map to [0, 1], and the sensor noise.

use std::f64::consts::PI;
use std::sync::LazyLock;

use parry2d_f64::na::Vector2;
use rand::Rng;

use crate::geometry::Arena;
use crate::reading::{ArenaReading, IrRange, LightMap, NoiseModel, Occlusion};
use crate::robot::{Pose, BODY_RADIUS};

/// IR range along the sensor axis, measured from the body shell, m (§5).
pub const IR_RANGE: f64 = 0.07;
/// IR range under the reading `ir=4cm`, m.
pub const IR_RANGE_SHORT: f64 = 0.04;
/// Uniform IR noise half-width on the scaled value (§5).
pub const IR_NOISE: f64 = 0.02;
/// Uniform light noise half-width on the scaled value (§5).
pub const LIGHT_NOISE: f64 = 0.10;
/// Bulb power, W (§6, §7).
pub const BULB_WATTS: f64 = 15.0;
/// Distance whose irradiance maps to light 0 (just beyond the arena diagonal), m.
pub const LIGHT_FAR: f64 = 2.9;
/// Distance whose irradiance maps to light 1 (about the closest a sensor gets), m.
pub const LIGHT_NEAR: f64 = 0.05;

/// The Webots-e-puck-shaped IR table: (distance from the shell in m, raw value). Defined once
/// in `snn_msgs::units`, which the controller's standard mode also inverts.
pub use snn_msgs::units::IR_TABLE;

/// Where a sensor sits: robot frame (x forward, y left) and its axis from the heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorMount {
    /// Forward offset, m.
    pub x: f64,
    /// Leftward offset, m.
    pub y: f64,
    /// Axis angle from the heading, rad, counter-clockwise positive.
    pub axis: f64,
}

/// The three mounts in network order: e-puck positions 0, 2, 5 (§5's table).
pub const MOUNTS: [SensorMount; 3] = [
    SensorMount {
        x: 0.030,
        y: -0.010,
        axis: -17.2 * PI / 180.0,
    },
    SensorMount {
        x: 0.000,
        y: -0.031,
        axis: -PI / 2.0,
    },
    SensorMount {
        x: 0.000,
        y: 0.031,
        axis: PI / 2.0,
    },
];

impl SensorMount {
    /// Distance along the axis from the sensor to the body shell (radius
    /// [`BODY_RADIUS`]); the IR ray starts there, so IR 1 means touching.
    pub fn shell_offset(&self) -> f64 {
        let (ux, uy) = (self.axis.cos(), self.axis.sin());
        let pu = self.x * ux + self.y * uy;
        let pp = self.x * self.x + self.y * self.y;
        -pu + (pu * pu - pp + BODY_RADIUS * BODY_RADIUS).sqrt()
    }
}

/// [`SensorMount::shell_offset`] of each of [`MOUNTS`], computed once (sensing needs them
/// at every robot step; the same values bit for bit).
static SHELL_OFFSETS: LazyLock<[f64; 3]> = LazyLock::new(|| MOUNTS.map(|m| m.shell_offset()));

/// Sensor values scaled to [0, 1] as fed to the network, plus the bump flags.
///
/// ```
/// use snn_arena::SensorValues;
/// let r = SensorValues { light: [0.1, 0.2, 0.3], ir: [0.4, 0.5, 0.6], bump_left: false, bump_right: false };
/// assert_eq!(r.network_inputs(), [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorValues {
    /// Light at positions 0, 2, 5.
    pub light: [f64; 3],
    /// IR at positions 0, 2, 5.
    pub ir: [f64; 3],
    /// Front-left bump sensor fired this step.
    pub bump_left: bool,
    /// Front-right bump sensor fired this step.
    pub bump_right: bool,
}

impl SensorValues {
    /// The six network inputs in §1 order: light 0, 2, 5, then IR 0, 2, 5.
    pub fn network_inputs(&self) -> [f64; 6] {
        let (l, i) = (self.light, self.ir);
        [l[0], l[1], l[2], i[0], i[1], i[2]]
    }
}

/// Raw IR value for an obstacle `distance` m from the shell (linear interpolation of
/// [`IR_TABLE`]); `None` or beyond range reads like the range end.
pub fn ir_raw(distance: Option<f64>) -> f64 {
    let last = IR_TABLE[IR_TABLE.len() - 1];
    let Some(d) = distance else { return last.1 };
    if d <= 0.0 {
        return IR_TABLE[0].1;
    }
    for pair in IR_TABLE.windows(2) {
        let ((d0, r0), (d1, r1)) = (pair[0], pair[1]);
        if d <= d1 {
            return r0 + (r1 - r0) * (d - d0) / (d1 - d0);
        }
    }
    last.1
}

/// IR scaled to [0, 1] before noise: 0 = nothing within [`IR_RANGE`], 1 = touching.
pub fn ir_scaled(distance: Option<f64>) -> f64 {
    let (floor, top) = (IR_TABLE[IR_TABLE.len() - 1].1, IR_TABLE[0].1);
    (ir_raw(distance) - floor) / (top - floor)
}

/// The IR range of a reading, m: [`IR_RANGE`] or [`IR_RANGE_SHORT`].
pub fn ir_range(range: IrRange) -> f64 {
    match range {
        IrRange::Cm7 => IR_RANGE,
        IrRange::Cm4 => IR_RANGE_SHORT,
    }
}

/// IR scaled to [0, 1] before noise under an IR-range reading: [`ir_scaled`] for 7 cm; for
/// 4 cm the same table rescaled so that 4 cm (and anything farther) reads 0.
pub fn ir_scaled_in(range: IrRange, distance: Option<f64>) -> f64 {
    match range {
        IrRange::Cm7 => ir_scaled(distance),
        IrRange::Cm4 => {
            let (floor, top) = (ir_raw(Some(IR_RANGE_SHORT)), IR_TABLE[0].1);
            match distance {
                Some(d) if d < IR_RANGE_SHORT => (ir_raw(Some(d)) - floor) / (top - floor),
                _ => 0.0,
            }
        }
    }
}

/// Irradiance of the bulb, W/m²: E = P·max(0, cos φ)/(4π d²).
pub fn irradiance(distance: f64, cos_phi: f64) -> f64 {
    BULB_WATTS * cos_phi.max(0.0) / (4.0 * PI * distance * distance)
}

/// Light scaled to [0, 1] before noise: logarithmic between the irradiance at
/// [`LIGHT_FAR`] (→ 0) and at [`LIGHT_NEAR`] (→ 1), clamped; no light reads 0.
pub fn light_scaled(e: f64) -> f64 {
    if e <= 0.0 {
        return 0.0;
    }
    let lo = irradiance(LIGHT_FAR, 1.0);
    let hi = irradiance(LIGHT_NEAR, 1.0);
    ((e / lo).ln() / (hi / lo).ln()).clamp(0.0, 1.0)
}

/// Light scaled to [0, 1] before noise under a light-map reading, `e` the irradiance (0
/// when the bulb is behind the sensor or occluded):
/// - `log` (MODEL.md): [`light_scaled`];
/// - `inverted`: 1 − [`light_scaled`], so no light reads 1 and the bulb at
///   [`LIGHT_NEAR`] reads 0;
/// - `linear`: (E − E_far) / (E_near − E_far), clamped to [0, 1], with E_far and E_near
///   the irradiance head-on at [`LIGHT_FAR`] and [`LIGHT_NEAR`] (the log map's ends).
///
/// ```
/// use snn_arena::reading::LightMap;
/// use snn_arena::sensors::{irradiance, light_scaled_in, LIGHT_NEAR};
/// let e = irradiance(1.0, 1.0);
/// assert_eq!(light_scaled_in(LightMap::Inverted, 0.0), 1.0);
/// assert_eq!(light_scaled_in(LightMap::Linear, irradiance(LIGHT_NEAR, 1.0)), 1.0);
/// assert!(light_scaled_in(LightMap::Linear, e) < light_scaled_in(LightMap::Log, e));
/// ```
pub fn light_scaled_in(map: LightMap, e: f64) -> f64 {
    match map {
        LightMap::Log => light_scaled(e),
        LightMap::Inverted => 1.0 - light_scaled(e),
        LightMap::Linear => {
            let lo = irradiance(LIGHT_FAR, 1.0);
            let hi = irradiance(LIGHT_NEAR, 1.0);
            ((e - lo) / (hi - lo)).clamp(0.0, 1.0)
        }
    }
}

/// Uniform noise in [−amp, amp), one draw.
fn noise<R: Rng>(rng: &mut R, amp: f64) -> f64 {
    amp * (2.0 * rng.random::<f64>() - 1.0)
}

/// `value` with one noise draw of half-width `amp` under `model`, clamped to [0, 1]:
/// `value + u` (additive) or `value · (1 + u)` (relative), u uniform in [−amp, amp).
pub fn noisy<R: Rng>(model: NoiseModel, value: f64, amp: f64, rng: &mut R) -> f64 {
    let u = noise(rng, amp);
    match model {
        NoiseModel::Additive => (value + u).clamp(0.0, 1.0),
        NoiseModel::Relative => (value + value * u).clamp(0.0, 1.0),
    }
}

/// Noise-free light and IR values at `pose` (MODEL.md's reading): `(light, ir)` in network
/// order.
pub fn sense_clean(arena: &Arena, pose: &Pose) -> ([f64; 3], [f64; 3]) {
    sense_clean_in(arena, pose, &ArenaReading::spec())
}

/// Noise-free light and IR values at `pose` under `reading` (its light occlusion, light
/// map and IR range): `(light, ir)` in network order.
pub fn sense_clean_in(arena: &Arena, pose: &Pose, reading: &ArenaReading) -> ([f64; 3], [f64; 3]) {
    let axes = sensor_axes(pose.heading);
    sense_clean_with(arena, pose, pose.heading.sin_cos(), &axes, reading)
}

/// The unit axis of each of [`MOUNTS`] at `heading`: (cos, sin) of heading + axis.
pub(crate) fn sensor_axes(heading: f64) -> [Vector2<f64>; 3] {
    MOUNTS.map(|m| {
        let a = heading + m.axis;
        Vector2::new(a.cos(), a.sin())
    })
}

/// [`sense_clean_in`] given `(sin, cos)` of the pose's heading and the [`sensor_axes`]
/// at it.
fn sense_clean_with(
    arena: &Arena,
    pose: &Pose,
    (s, c): (f64, f64),
    axes: &[Vector2<f64>; 3],
    reading: &ArenaReading,
) -> ([f64; 3], [f64; 3]) {
    let occluded = reading.light == Occlusion::Occluded;
    let range = ir_range(reading.ir_range);
    let bulb = arena.bulb();
    let mut light = [0.0; 3];
    let mut ir = [0.0; 3];
    let shells = &*SHELL_OFFSETS;
    for (k, ((m, &shell), &u)) in MOUNTS.iter().zip(shells).zip(axes).enumerate() {
        let p = pose.position() + Vector2::new(c * m.x - s * m.y, s * m.x + c * m.y);
        let to_bulb = bulb - p;
        let d = to_bulb.norm();
        let cos_phi = if d > 0.0 { u.dot(&to_bulb) / d } else { 1.0 };
        let lit = cos_phi > 0.0 && !(occluded && arena.line_blocked(p, bulb));
        let e = if lit { irradiance(d, cos_phi) } else { 0.0 };
        light[k] = light_scaled_in(reading.light_map, e);
        let hit = arena.ray_distance(p + u * shell, u, range);
        ir[k] = ir_scaled_in(reading.ir_range, hit);
    }
    (light, ir)
}

/// Full sensing at `pose` with noise: six draws from `rng` in the fixed order light 0, 2,
/// 5, IR 0, 2, 5; each noisy value is clamped to [0, 1]. Bump flags are left false.
pub fn sense<R: Rng>(arena: &Arena, pose: &Pose, rng: &mut R) -> SensorValues {
    sense_in(arena, pose, &ArenaReading::spec(), rng)
}

/// [`sense`] under `reading` (light occlusion and map, IR range, noise model); the same six draws
/// in the same order under every reading.
pub fn sense_in<R: Rng>(
    arena: &Arena,
    pose: &Pose,
    reading: &ArenaReading,
    rng: &mut R,
) -> SensorValues {
    let axes = sensor_axes(pose.heading);
    sense_with(arena, pose, pose.heading.sin_cos(), &axes, reading, rng)
}

/// [`sense_in`] given `(sin, cos)` of the pose's heading and the [`sensor_axes`] at it.
pub(crate) fn sense_with<R: Rng>(
    arena: &Arena,
    pose: &Pose,
    heading_trig: (f64, f64),
    axes: &[Vector2<f64>; 3],
    reading: &ArenaReading,
    rng: &mut R,
) -> SensorValues {
    let (mut light, mut ir) = sense_clean_with(arena, pose, heading_trig, axes, reading);
    for v in &mut light {
        *v = noisy(reading.noise, *v, LIGHT_NOISE, rng);
    }
    for v in &mut ir {
        *v = noisy(reading.noise, *v, IR_NOISE, rng);
    }
    SensorValues {
        light,
        ir,
        bump_left: false,
        bump_right: false,
    }
}
