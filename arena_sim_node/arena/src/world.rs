//! The physical world of one trial: an arena, the robot's pose, the bump-reversal state
//! and the trial's RNG (MODEL.md §5). Moves the robot one robot step at a time.

use parry2d_f64::na::{Point2, Vector2};
use rand_chacha::ChaCha8Rng;

use crate::geometry::Arena;
use crate::reading::{ArenaReading, BumpRule};
use crate::robot::{
    integrate_from, wrap_angle, Pose, WheelSpeeds, BODY_RADIUS, REVERSE_STEPS, ROBOT_STEP_SECONDS,
    SUB_STEPS, WHEEL_RADIUS, WHEEL_SPEED_LIMIT,
};
use crate::sensors::{sense_with, sensor_axes, SensorValues};
use crate::task::{sample_start, Task};

/// `(sin, cos)` of `heading`: `trig` if `bits` are the heading's (it was computed for
/// them), else anew.
fn sin_cos_reusing(heading: f64, (bits, trig): (u64, (f64, f64))) -> (f64, f64) {
    match bits == heading.to_bits() {
        true => trig,
        false => heading.sin_cos(),
    }
}

/// Contacts within this angle of dead ahead fire both bump sensors, rad.
pub const HEAD_ON_TOLERANCE: f64 = 1e-9;

/// What one robot step of motion did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MoveReport {
    /// Linear (m/s, along the heading) and angular (rad/s) velocity of the motion made.
    pub velocity: (f64, f64),
    /// The front-left bump sensor fired (the commanded move was refused).
    pub bump_left: bool,
    /// The front-right bump sensor fired (the commanded move was refused).
    pub bump_right: bool,
    /// This step was one of the 10 reversing steps after a bump (commands ignored).
    pub reversing: bool,
}

/// One robot in one arena, with the trial's RNG.
///
/// ```
/// use snn_arena::world::World;
/// use snn_arena::geometry::Arena;
/// use snn_arena::{Pose, WheelSpeeds};
/// use rand::SeedableRng;
///
/// let rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
/// let mut w = World::new(Arena::phototaxis(), Pose::new(-0.8, -0.8, 0.0), rng);
/// let r = w.step(WheelSpeeds::new(2.0, 2.0)); // straight East
/// assert!((w.pose().x - (-0.8 + 2.0 * 0.0205 * 0.064)).abs() < 1e-12);
/// assert!(!r.bump_left && !r.bump_right);
/// ```
#[derive(Debug, Clone)]
pub struct World {
    arena: Arena,
    pose: Pose,
    reverse_left: u8,
    reverse_blocked: bool,
    rng: ChaCha8Rng,
    reading: ArenaReading,
    /// The last heading whose `(sin, cos)` was computed (its bits) and those: a robot
    /// step ends where its last sub-step's arc ended, and sensing and the next step
    /// start there.
    trig: (u64, (f64, f64)),
    /// The last heading sensed at (its bits) and the sensor axes there: a robot that
    /// drives straight keeps its heading from one robot step to the next.
    axes: (u64, [Vector2<f64>; 3]),
}

impl World {
    /// A world with the robot at `pose` (the caller makes sure the body is clear).
    pub fn new(arena: Arena, pose: Pose, rng: ChaCha8Rng) -> World {
        World::with_reading(arena, pose, rng, ArenaReading::spec())
    }

    /// [`World::new`] whose sensing and bump rule follow `reading`.
    pub fn with_reading(arena: Arena, pose: Pose, rng: ChaCha8Rng, reading: ArenaReading) -> World {
        World {
            arena,
            pose,
            reverse_left: 0,
            reverse_blocked: false,
            rng,
            reading,
            trig: (pose.heading.to_bits(), pose.heading.sin_cos()),
            axes: (pose.heading.to_bits(), sensor_axes(pose.heading)),
        }
    }

    /// The farthest the robot's centre can move in one robot step, m, under this world's
    /// bump rule, with a margin for rounding: a driven step is an arc of at most
    /// `WHEEL_RADIUS · WHEEL_SPEED_LIMIT · ROBOT_STEP_SECONDS` (8.2 mm, and a chord is no
    /// longer than its arc), a reversing step backs off the reading's
    /// [`ArenaReading::reverse_per_step`] (MODEL.md: `REVERSE_PER_STEP`), and under
    /// `bump=reverse-at-once` a bumping step backs off all ten of them at once. A refused
    /// move does not move at all. (A T-maze phase switch, which puts the robot back at a
    /// start, is not a move.)
    ///
    /// ```
    /// use snn_arena::{Task, Trial, WheelSpeeds};
    /// let mut trial = Trial::new(Task::Phototaxis, 3);
    /// let before = trial.observation().pose;
    /// let after = trial.step(WheelSpeeds::new(9.0, 9.0)).pose;
    /// let moved = (after.x - before.x).hypot(after.y - before.y);
    /// assert!(moved > 0.008 && moved <= trial.max_move_per_step());
    /// ```
    pub fn max_move_per_step(&self) -> f64 {
        let driven = WHEEL_RADIUS * WHEEL_SPEED_LIMIT * ROBOT_STEP_SECONDS;
        let per_step = self.reading.reverse_per_step();
        let reversed = match self.reading.bump {
            BumpRule::ReverseAtOnce => f64::from(REVERSE_STEPS) * per_step,
            BumpRule::Reverse | BumpRule::Refuse => per_step,
        };
        driven.max(reversed) * (1.0 + 1e-9)
    }

    /// The reading the world follows.
    pub fn reading(&self) -> &ArenaReading {
        &self.reading
    }

    /// The arena.
    pub fn arena(&self) -> &Arena {
        &self.arena
    }

    /// The robot's pose.
    pub fn pose(&self) -> Pose {
        self.pose
    }

    /// Robot steps of reversing still to come.
    pub fn reverse_steps_left(&self) -> u8 {
        self.reverse_left
    }

    /// Puts the robot at `pose` and cancels any reversal.
    pub fn place(&mut self, pose: Pose) {
        self.pose = pose;
        self.reverse_left = 0;
        self.reverse_blocked = false;
    }

    /// Draws a new start pose of `task` from the RNG and puts the robot there (§7's phase
    /// switch); returns the pose.
    pub fn place_random_start(&mut self, task: Task) -> Pose {
        let pose = sample_start(task, &self.arena, &mut self.rng);
        self.place(pose);
        pose
    }

    /// `(sin, cos)` of the robot's heading: the last computed if it is still the heading.
    fn heading_trig(&self) -> (f64, f64) {
        sin_cos_reusing(self.pose.heading, self.trig)
    }

    /// Whether the body at `p` would overlap a wall.
    #[inline]
    fn overlaps(&self, p: &Pose) -> bool {
        self.arena.wall_within(Point2::new(p.x, p.y), BODY_RADIUS)
    }

    /// Senses at the current pose (six noise draws, §5).
    pub fn sense(&mut self) -> SensorValues {
        let trig = self.heading_trig();
        let heading = self.pose.heading;
        if self.axes.0 != heading.to_bits() {
            self.axes = (heading.to_bits(), sensor_axes(heading));
        }
        let axes = &self.axes.1;
        sense_with(
            &self.arena,
            &self.pose,
            trig,
            axes,
            &self.reading,
            &mut self.rng,
        )
    }

    /// Moves one robot step (64 ms in [`SUB_STEPS`] sub-steps), applying the bump rule.
    pub fn step(&mut self, wheels: WheelSpeeds) -> MoveReport {
        if self.reverse_left > 0 {
            return self.reverse_step();
        }
        let (v, w) = wheels.sanitised().body_velocity();
        let dt = ROBOT_STEP_SECONDS / f64::from(SUB_STEPS);
        let mut p = self.pose;
        let mut trig = self.heading_trig();
        for _ in 0..SUB_STEPS {
            let (next, (end, end_trig)) = integrate_from(p, trig, v, w, dt);
            if self.overlaps(&next) {
                return self.bump(&next);
            }
            // The next sub-step starts at the arc's end: its sine and cosine are known
            // unless the heading was wrapped there.
            trig = sin_cos_reusing(next.heading, (end.to_bits(), end_trig));
            p = next;
        }
        self.pose = p;
        self.trig = (p.heading.to_bits(), trig);
        MoveReport {
            velocity: (v, w),
            ..MoveReport::default()
        }
    }

    /// The commanded move would overlap a wall at `at`: refuse it and decide the side
    /// from the contact point's bearing. Front contacts start the reversal; rear
    /// contacts (only possible with negative wheel speeds) just refuse the move.
    fn bump(&mut self, at: &Pose) -> MoveReport {
        let (_, c) = self.arena.nearest_wall(at.position());
        let bearing = wrap_angle((c.y - at.y).atan2(c.x - at.x) - at.heading);
        let mut report = MoveReport::default();
        if bearing.abs() > std::f64::consts::FRAC_PI_2 {
            return report;
        }
        report.bump_left = bearing >= -HEAD_ON_TOLERANCE;
        report.bump_right = bearing <= HEAD_ON_TOLERANCE;
        match self.reading.bump {
            BumpRule::Reverse => {
                self.reverse_left = REVERSE_STEPS;
                self.reverse_blocked = false;
            }
            BumpRule::ReverseAtOnce => {
                let moved = self.back_off(u32::from(REVERSE_STEPS) * SUB_STEPS);
                self.reverse_blocked = false;
                report.velocity = (-moved / ROBOT_STEP_SECONDS, 0.0);
                report.reversing = true;
            }
            BumpRule::Refuse => {}
        }
        report
    }

    /// Straight back by up to `sub_steps` sub-steps of [`ArenaReading::reverse_per_step`] /
    /// `SUB_STEPS`, stopping for good at the first that would overlap a wall; returns the
    /// distance moved, m.
    fn back_off(&mut self, sub_steps: u32) -> f64 {
        let mut moved = 0.0;
        let sub_step = self.reading.reverse_per_step() / f64::from(SUB_STEPS);
        let back = -self.pose.forward() * sub_step;
        for _ in 0..sub_steps {
            let next = Pose {
                x: self.pose.x + back.x,
                y: self.pose.y + back.y,
                ..self.pose
            };
            if self.overlaps(&next) {
                self.reverse_blocked = true;
                break;
            }
            self.pose = next;
            moved += sub_step;
        }
        moved
    }

    /// One reversing step: straight back the reading's distance (MODEL.md 0.01 m), stopping
    /// at the last clear sub-step if the body would overlap; once stopped the robot stays
    /// put for the remaining steps.
    fn reverse_step(&mut self) -> MoveReport {
        self.reverse_left -= 1;
        let moved = if self.reverse_blocked {
            0.0
        } else {
            self.back_off(SUB_STEPS)
        };
        if self.reverse_left == 0 {
            self.reverse_blocked = false;
        }
        MoveReport {
            velocity: (-moved / ROBOT_STEP_SECONDS, 0.0),
            reversing: true,
            ..MoveReport::default()
        }
    }
}
