//! A scripted reference controller (MODEL.md §5 calibration of v_max): follows waypoints
//! around the obstacles by proportional steering with the same three actions the spiking
//! network has — forward (v, v), left (v/2, v), right (v, v/2). It reads the true pose,
//! so it is a yardstick for "a good path", not a competitor to the evolved networks.

use parry2d_f64::na::Point2;

use crate::robot::{wrap_angle, Pose, WheelSpeeds};
use crate::task::Task;

/// Heading errors within ± this go straight, rad.
pub const DEADBAND: f64 = 0.05;
/// A waypoint counts as passed within this distance, m.
pub const WAYPOINT_RADIUS: f64 = 0.06;

/// Waypoint follower with three actions.
///
/// ```
/// use snn_arena::reference::ReferenceController;
/// use snn_arena::{Task, Trial};
/// let mut trial = Trial::new(Task::Phototaxis, 3);
/// let mut pilot = ReferenceController::new(Task::Phototaxis, 2.7);
/// while !trial.is_done() {
///     let obs = *trial.observation();
///     trial.step(pilot.wheels(&obs.pose, obs.phase));
/// }
/// assert!(trial.status().reached_goal);
/// ```
#[derive(Debug, Clone)]
pub struct ReferenceController {
    task: Task,
    wheel_speed: f64,
    waypoints: Vec<Point2<f64>>,
    next: usize,
    phase: u8,
}

impl ReferenceController {
    /// A controller for `task` driving at top wheel speed `wheel_speed` (rad/s).
    pub fn new(task: Task, wheel_speed: f64) -> ReferenceController {
        ReferenceController {
            task,
            wheel_speed,
            waypoints: Vec::new(),
            next: 0,
            phase: 0,
        }
    }

    /// The route for `phase` from `pose`: phototaxis goes round the nearer box corner
    /// (top-left when y ≥ x, else bottom-right) towards the bulb; the T-maze goes up the
    /// stem's middle and out along the cross-bar to R1 (phase 1) or R2 (phase 2).
    fn route(&self, pose: &Pose, phase: u8) -> Vec<Point2<f64>> {
        let p = Point2::new;
        match self.task {
            Task::Phototaxis if pose.y >= pose.x => vec![p(-0.5, 0.5), p(1.0, 1.0)],
            Task::Phototaxis => vec![p(0.5, -0.5), p(1.0, 1.0)],
            Task::TMaze if phase <= 1 => vec![p(0.0, 0.6), p(-0.95, 0.6)],
            Task::TMaze => vec![p(0.0, 0.6), p(0.95, 0.6)],
        }
    }

    /// The wheel speeds for the robot at `pose` in `phase`.
    pub fn wheels(&mut self, pose: &Pose, phase: u8) -> WheelSpeeds {
        if phase != self.phase {
            self.phase = phase;
            self.waypoints = self.route(pose, phase);
            self.next = 0;
        }
        let here = pose.position();
        while self.next + 1 < self.waypoints.len()
            && (self.waypoints[self.next] - here).norm() < WAYPOINT_RADIUS
        {
            self.next += 1;
        }
        let v = self.wheel_speed;
        let Some(target) = self.waypoints.get(self.next) else {
            return WheelSpeeds::new(v, v);
        };
        let d = target - here;
        let error = wrap_angle(d.y.atan2(d.x) - pose.heading);
        if error > DEADBAND {
            WheelSpeeds::new(v / 2.0, v)
        } else if error < -DEADBAND {
            WheelSpeeds::new(v, v / 2.0)
        } else {
            WheelSpeeds::new(v, v)
        }
    }
}
