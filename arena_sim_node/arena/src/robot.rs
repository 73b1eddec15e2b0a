//! The e-puck-like differential-drive robot (MODEL.md §5): body constants, pose, wheel
//! speeds and the exact kinematics of one sub-step.

use std::f64::consts::PI;

use parry2d_f64::na::{Isometry2, Point2, Vector2};

/// Body disc radius, m (§5).
pub const BODY_RADIUS: f64 = 0.037;
/// Wheel radius and distance between the wheels, m (§5): one definition, in `snn_msgs::units`,
/// which also turns wheel speeds into `cmd_vel` and `odom` twists.
pub use snn_msgs::units::{AXLE_LENGTH, WHEEL_RADIUS};
/// One robot step of simulated time, s (§5).
pub const ROBOT_STEP_SECONDS: f64 = 0.064;
/// Sub-steps per robot step for collision checks. At [`WHEEL_SPEED_LIMIT`] one sub-step
/// moves the body at most 2.1 mm, far below the 74 mm needed to jump a wall.
pub const SUB_STEPS: u32 = 4;
/// Wheel speeds are clamped to ±this, rad/s: one turn per second, the e-puck's top speed
/// (Webots' `maxVelocity` 6.28).
pub const WHEEL_SPEED_LIMIT: f64 = std::f64::consts::TAU;
/// Robot steps of reversing after a bump (§5).
pub const REVERSE_STEPS: u8 = 10;
/// Distance reversed per robot step after a bump, m (§5).
pub const REVERSE_PER_STEP: f64 = 0.01;
/// The drive's wheel speed v_max, rad/s (MODEL.md §5, calibrated): one definition, in
/// `snn_msgs::units`, which the controller's actions also use.
pub use snn_msgs::units::WHEEL_SPEED_MAX;
/// Distance reversed per robot step after a bump under the reading `reverse=vmax`, m: the
/// body's speed at v_max on both wheels for one robot step,
/// `WHEEL_RADIUS · WHEEL_SPEED_MAX · ROBOT_STEP_SECONDS` = 0.0205 · 2.85 · 0.064 = 3.739 2 mm
/// (37.4 mm over the [`REVERSE_STEPS`]).
pub const REVERSE_PER_STEP_VMAX: f64 = WHEEL_RADIUS * WHEEL_SPEED_MAX * ROBOT_STEP_SECONDS;

/// Position (m) and heading (rad, counter-clockwise from +x, kept in (−π, π]).
///
/// ```
/// use snn_arena::Pose;
/// let p = Pose::new(0.0, 0.0, std::f64::consts::FRAC_PI_2); // facing North
/// let q = p.to_world(0.03, -0.01); // a point 3 cm ahead, 1 cm to the right
/// assert!((q.x - 0.01).abs() < 1e-12 && (q.y - 0.03).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading, rad, counter-clockwise from +x.
    pub heading: f64,
}

/// Wraps an angle into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let mut w = a % (2.0 * PI);
    if w > PI {
        w -= 2.0 * PI;
    } else if w <= -PI {
        w += 2.0 * PI;
    }
    w
}

impl Pose {
    /// A pose; the heading is wrapped into (−π, π].
    pub fn new(x: f64, y: f64, heading: f64) -> Pose {
        Pose {
            x,
            y,
            heading: wrap_angle(heading),
        }
    }

    /// The position as a point.
    pub fn position(&self) -> Point2<f64> {
        Point2::new(self.x, self.y)
    }

    /// The robot frame (x forward, y left) as an isometry into the world.
    pub fn isometry(&self) -> Isometry2<f64> {
        Isometry2::new(Vector2::new(self.x, self.y), self.heading)
    }

    /// A point given in the robot frame, in world coordinates.
    pub fn to_world(&self, fx: f64, fy: f64) -> Point2<f64> {
        self.isometry() * Point2::new(fx, fy)
    }

    /// The unit vector of the heading.
    pub fn forward(&self) -> Vector2<f64> {
        Vector2::new(self.heading.cos(), self.heading.sin())
    }
}

/// Wheel angular speeds, rad/s (positive drives forward).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelSpeeds {
    /// Left wheel, rad/s.
    pub left: f64,
    /// Right wheel, rad/s.
    pub right: f64,
}

impl WheelSpeeds {
    /// Both wheels.
    pub fn new(left: f64, right: f64) -> WheelSpeeds {
        WheelSpeeds { left, right }
    }

    /// The speeds the motors can actually run: NaN becomes 0, the rest is clamped to
    /// ±[`WHEEL_SPEED_LIMIT`].
    pub fn sanitised(self) -> WheelSpeeds {
        let f = |w: f64| {
            if w.is_nan() {
                0.0
            } else {
                w.clamp(-WHEEL_SPEED_LIMIT, WHEEL_SPEED_LIMIT)
            }
        };
        WheelSpeeds {
            left: f(self.left),
            right: f(self.right),
        }
    }

    /// Body velocity `(linear m/s, angular rad/s)` of a differential drive:
    /// v = r(ωl + ωr)/2, ω = r(ωr − ωl)/L.
    pub fn body_velocity(self) -> (f64, f64) {
        let v = WHEEL_RADIUS * (self.left + self.right) / 2.0;
        let w = WHEEL_RADIUS * (self.right - self.left) / AXLE_LENGTH;
        (v, w)
    }
}

/// The pose after moving for `dt` seconds at constant linear speed `v` and angular speed
/// `w` (exact arc, so the sub-step count does not change the path, only the collision
/// checks).
pub fn integrate(pose: Pose, v: f64, w: f64, dt: f64) -> Pose {
    integrate_from(pose, pose.heading.sin_cos(), v, w, dt).0
}

/// [`integrate`] given `(sin, cos)` of the pose's heading; also returns the heading the
/// arc ends at before it is wrapped, with its `(sin, cos)`, so that a following step
/// from there (the usual case: no wrap) need not compute them again.
pub(crate) fn integrate_from(
    pose: Pose,
    (sin_th, cos_th): (f64, f64),
    v: f64,
    w: f64,
    dt: f64,
) -> (Pose, (f64, (f64, f64))) {
    let th = pose.heading;
    let dth = w * dt;
    if dth.abs() < 1e-12 {
        let next = Pose {
            x: pose.x + v * dt * cos_th,
            y: pose.y + v * dt * sin_th,
            heading: th,
        };
        return (next, (th, (sin_th, cos_th)));
    }
    let r = v / w;
    let th2 = th + dth;
    let (sin_th2, cos_th2) = th2.sin_cos();
    let next = Pose::new(
        pose.x + r * (sin_th2 - sin_th),
        pose.y - r * (cos_th2 - cos_th),
        th2,
    );
    (next, (th2, (sin_th2, cos_th2)))
}
