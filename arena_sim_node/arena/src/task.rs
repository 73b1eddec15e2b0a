//! The two tasks' rules (MODEL.md §6, §7): names, start zones, goal tests and the
//! fitness functions. Pure functions of positions and step counts.

use std::f64::consts::FRAC_PI_2;
use std::fmt;
use std::str::FromStr;

use rand::Rng;

use crate::error::ArenaError;
use crate::geometry::Arena;
use crate::reading::ArenaReading;
use crate::robot::{Pose, BODY_RADIUS};

/// Which task a trial runs.
///
/// ```
/// use snn_arena::Task;
/// assert_eq!("tmaze".parse::<Task>().unwrap(), Task::TMaze);
/// assert_eq!(Task::Phototaxis.to_string(), "phototaxis");
/// assert!("maze".parse::<Task>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Task {
    /// §6: reach the bulb corner around the central box.
    Phototaxis,
    /// §7: reach R1, then (after a reset to the start) R2.
    TMaze,
}

impl Task {
    /// The task's name: `phototaxis` or `tmaze`.
    pub fn as_str(self) -> &'static str {
        match self {
            Task::Phototaxis => "phototaxis",
            Task::TMaze => "tmaze",
        }
    }
}

impl fmt::Display for Task {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Task {
    type Err = ArenaError;
    fn from_str(s: &str) -> Result<Task, ArenaError> {
        match s {
            "phototaxis" => Ok(Task::Phototaxis),
            "tmaze" => Ok(Task::TMaze),
            _ => Err(ArenaError::UnknownTask {
                given: s.to_owned(),
            }),
        }
    }
}

/// The arena of each task. (Here, not in `geometry`, so that the geometry knows shapes only
/// and not which task uses them.)
impl Arena {
    /// The arena of `task`.
    pub fn for_task(task: Task) -> Arena {
        Arena::for_reading(task, &ArenaReading::spec())
    }

    /// The arena of `task` under `reading` (its T-maze bulb and cross-bar width).
    pub fn for_reading(task: Task, reading: &ArenaReading) -> Arena {
        match task {
            Task::Phototaxis => Arena::phototaxis(),
            Task::TMaze => Arena::tmaze_with(reading.crossbar_floor(), reading.tmaze_bulb_x()),
        }
    }
}

/// Phototaxis trial length, robot steps (§6).
pub const PHOTOTAXIS_MAX_STEPS: u64 = 8000;
/// Phototaxis goal: x + y above this (§6).
pub const PHOTOTAXIS_GOAL: f64 = 1.6;
/// Phototaxis start zone: x + y below this (§6).
pub const PHOTOTAXIS_START: f64 = -1.5;
/// Bonus added on the step the goal is reached (§6).
pub const GOAL_BONUS: f64 = 2500.0;
/// Cap of the distance term 1000/(1.6 − (x + y)) (§6).
pub const DISTANCE_TERM_CAP: f64 = 10000.0;
/// Steps per T-maze phase (§7).
pub const TMAZE_PHASE_STEPS: u64 = 4000;
/// Rejection-sampling attempts before falling back to a fixed start (never reached in
/// practice: acceptance is ≥ 50 %).
pub const MAX_START_TRIES: u32 = 10_000;

/// §6 fitness of one robot step: min(1000/(1.6 − (x+y)), 10000) − st, +2500 if the goal
/// is reached. A gap 1.6 − (x+y) ≤ 0.1 takes the cap, so it never divides by ≤ 0.
pub fn phototaxis_step_fitness(x_plus_y: f64, steps: u64, reached_goal: bool) -> f64 {
    let gap = PHOTOTAXIS_GOAL - x_plus_y;
    let term = if gap <= 1000.0 / DISTANCE_TERM_CAP {
        DISTANCE_TERM_CAP
    } else {
        1000.0 / gap
    };
    let bonus = if reached_goal { GOAL_BONUS } else { 0.0 };
    term - steps as f64 + bonus
}

/// Whether `pose` is in the phototaxis goal state x + y > 1.6.
pub fn in_phototaxis_goal(pose: &Pose) -> bool {
    pose.x + pose.y > PHOTOTAXIS_GOAL
}

/// R1, the left end of the cross-bar (§7), under `reading`'s zone size:
/// x < −[`ArenaReading::reward_zone_edge`] (MODEL.md 0.8, `zones=small` 0.9) and y > 0.2 (only
/// the cross-bar reaches |x| > 0.4).
pub fn in_r1(pose: &Pose, reading: &ArenaReading) -> bool {
    pose.x < -reading.reward_zone_edge() && pose.y > 0.2
}

/// R2, the right end of the cross-bar (§7), under `reading`'s zone size:
/// x > [`ArenaReading::reward_zone_edge`] and y > 0.2.
pub fn in_r2(pose: &Pose, reading: &ArenaReading) -> bool {
    pose.x > reading.reward_zone_edge() && pose.y > 0.2
}

/// §7 run fitness (lower is better) from the steps to R1 and to R2, when reached:
/// 8000, 4000 + st₁, or st₁ + st₂.
pub fn tmaze_fitness(steps_to_r1: Option<u64>, steps_to_r2: Option<u64>) -> f64 {
    match (steps_to_r1, steps_to_r2) {
        (None, _) => (2 * TMAZE_PHASE_STEPS) as f64,
        (Some(st1), None) => (TMAZE_PHASE_STEPS + st1) as f64,
        (Some(st1), Some(st2)) => (st1 + st2) as f64,
    }
}

/// A random start pose, heading North (§6, §7), by rejection sampling from `rng`:
/// x then y uniform in the zone's bounding box, kept when inside the zone with the body
/// clear of walls.
pub fn sample_start<R: Rng>(task: Task, arena: &Arena, rng: &mut R) -> Pose {
    let lo = -1.0 + BODY_RADIUS;
    let (xs, ys, fallback) = match task {
        // x + y < −1.5 with y ≥ −1 + r forces x < −0.5 − r (and the same for y).
        Task::Phototaxis => (
            (lo, -0.5 - BODY_RADIUS),
            (lo, -0.5 - BODY_RADIUS),
            (-0.85, -0.85),
        ),
        Task::TMaze => (
            (-0.4 + BODY_RADIUS, 0.4 - BODY_RADIUS),
            (lo, -0.4),
            (0.0, -0.7),
        ),
    };
    let in_zone = |x: f64, y: f64| match task {
        Task::Phototaxis => x + y < PHOTOTAXIS_START,
        Task::TMaze => x > -0.4 && x < 0.4 && y < -0.4,
    };
    for _ in 0..MAX_START_TRIES {
        let x = rng.random_range(xs.0..xs.1);
        let y = rng.random_range(ys.0..ys.1);
        if in_zone(x, y) && arena.disc_clear(parry2d_f64::na::Point2::new(x, y), BODY_RADIUS) {
            return Pose::new(x, y, FRAC_PI_2);
        }
    }
    Pose::new(fallback.0, fallback.1, FRAC_PI_2)
}
