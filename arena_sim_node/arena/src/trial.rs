//! One run of a task (one `start_trial`): the phototaxis trial of §6 or the two-phase
//! T-maze run of §7. Seeded; owns its RNG; draws in a fixed order so a rerun with the
//! same seed is identical bit for bit.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::geometry::Arena;
use crate::reading::{ArenaReading, R1InPhase2};
use crate::robot::{Pose, WheelSpeeds};
use crate::sensors::SensorValues;
use crate::task::{
    in_phototaxis_goal, in_r1, in_r2, phototaxis_step_fitness, sample_start, tmaze_fitness, Task,
    DISTANCE_TERM_CAP, GOAL_BONUS, PHOTOTAXIS_GOAL, PHOTOTAXIS_MAX_STEPS, TMAZE_PHASE_STEPS,
};
use crate::world::World;

/// What the controller (and a recorder) sees after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Robot steps taken in this run (both phases together).
    pub step: u64,
    /// 1, or 2 in the T-maze after R1 (phototaxis is always 1).
    pub phase: u8,
    /// Pose after the step.
    pub pose: Pose,
    /// (linear m/s, angular rad/s) of the motion made in the last step (0 when refused).
    pub velocity: (f64, f64),
    /// Sensors at `pose` (already sensed, with noise) and the bump flags of the last step.
    pub sensors: SensorValues,
    /// The last step was a reversing step after a bump.
    pub reversing: bool,
}

/// A run's progress so far: its counters, phase, fitness and what it reached. (The
/// `snn_msgs::TrialStatus` message is made from it, with the run index and a stamp, by
/// `messages::trial_status_message`; the two were once both named `TrialStatus`.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialProgress {
    /// The task.
    pub task: Task,
    /// Robot steps taken (both phases).
    pub step: u64,
    /// Current phase (1 or 2).
    pub phase: u8,
    /// [`Trial::fitness`] now.
    pub fitness: f64,
    /// T-maze: R1 was reached.
    pub reached_r1: bool,
    /// Phototaxis goal or T-maze R2 reached.
    pub reached_goal: bool,
    /// The run is over.
    pub done: bool,
    /// Steps in phase 1 (phototaxis: all steps).
    pub steps_phase1: u64,
    /// Steps in phase 2.
    pub steps_phase2: u64,
}

/// The phases a T-maze run takes (phototaxis has one, and takes [`TrialPhases::Whole`]).
///
/// Under `retests=per-phase` (docs/model-notes/readings.md) the evolver retests each phase
/// on its own: a phase-1 run ends where a whole run would switch to phase 2, and a phase-2
/// run starts where phase 2 starts today, a start drawn in the start zone (heading North,
/// as the switch at R1 draws it), in phase 2 from its first step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TrialPhases {
    /// Phase 1 and, after R1, phase 2 (§6, §7): MODEL.md's every run.
    #[default]
    Whole,
    /// Phase 1 only: the run ends on entering R1 (the robot is not moved) or after 4000
    /// steps; its fitness is §7's without phase 2, 4000 + st₁ or 8000.
    Phase1Only,
    /// Phase 2 only: from a start-zone start, until R2 (or R1 under
    /// `r1-in-phase2=ends-run`) or 4000 steps; its fitness is the phase-2 term of §7, st₂
    /// or 4000 (`reached_r1` is false: this run did not seek R1).
    Phase2Only,
}

impl TrialPhases {
    /// Every value, in wire order.
    pub const ALL: [TrialPhases; 3] = [
        TrialPhases::Whole,
        TrialPhases::Phase1Only,
        TrialPhases::Phase2Only,
    ];

    /// The wire name (`StartTrial.phases`; `""` also reads as `whole`).
    pub fn name(self) -> &'static str {
        match self {
            TrialPhases::Whole => "whole",
            TrialPhases::Phase1Only => "phase1",
            TrialPhases::Phase2Only => "phase2",
        }
    }

    /// The value named `text` (`""` is `whole`), or the list of valid names.
    pub fn from_name(text: &str) -> Result<TrialPhases, String> {
        if text.is_empty() {
            return Ok(TrialPhases::Whole);
        }
        TrialPhases::ALL
            .into_iter()
            .find(|p| p.name() == text)
            .ok_or_else(|| {
                format!("unknown phases `{text}`: expected one of whole, phase1, phase2")
            })
    }

    /// Whether a run of `task` can take these phases (phototaxis: only whole runs).
    pub fn fits(self, task: Task) -> bool {
        task == Task::TMaze || self == TrialPhases::Whole
    }
}

/// One run: phototaxis, or the two-phase T-maze.
///
/// RNG draw order: start pose (rejection sampling), then six sensor-noise draws per
/// sensing (light 0, 2, 5, IR 0, 2, 5) at the start and after every step; a T-maze phase
/// switch draws the new start before sensing.
///
/// ```
/// use snn_arena::{Task, Trial, WheelSpeeds};
/// let mut t = Trial::new(Task::Phototaxis, 42);
/// assert_eq!(t.observation().step, 0);
/// let obs = t.step(WheelSpeeds::new(2.8, 2.8));
/// assert_eq!(obs.step, 1);
/// assert!(t.fitness() > 0.0 && !t.is_done());
/// ```
#[derive(Debug, Clone)]
pub struct Trial {
    task: Task,
    world: World,
    obs: Observation,
    best: f64,
    steps_phase1: u64,
    steps_phase2: u64,
    reached_r1: bool,
    reached_goal: bool,
    done: bool,
    phases: TrialPhases,
    /// Where the last move ended when the trial then moved the robot (R1: back to a start).
    arrival: Option<Pose>,
}

impl Trial {
    /// A new run of `task` from a start drawn with the RNG seeded by `seed`.
    pub fn new(task: Task, seed: u64) -> Trial {
        Trial::with_reading(task, seed, ArenaReading::spec())
    }

    /// [`Trial::new`] under `reading` (arena, sensing, bump rule, phase-2 rule); the RNG
    /// draws are the same in number and order under every reading.
    pub fn with_reading(task: Task, seed: u64, reading: ArenaReading) -> Trial {
        Trial::with_phases(task, seed, reading, TrialPhases::Whole)
    }

    /// [`Trial::with_reading`] taking only `phases` (a phase-2 run starts in phase 2 from
    /// the start drawn as every run's first draw). Panics if a run of `task` cannot take
    /// them ([`TrialPhases::fits`]: phototaxis is whole).
    pub fn with_phases(task: Task, seed: u64, reading: ArenaReading, phases: TrialPhases) -> Trial {
        assert!(phases.fits(task), "a {task:?} run takes whole phases only");
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let arena = Arena::for_reading(task, &reading);
        let pose = sample_start(task, &arena, &mut rng);
        let mut world = World::with_reading(arena, pose, rng, reading);
        let sensors = world.sense();
        let obs = Observation {
            step: 0,
            phase: match phases {
                TrialPhases::Phase2Only => 2,
                TrialPhases::Whole | TrialPhases::Phase1Only => 1,
            },
            pose,
            velocity: (0.0, 0.0),
            sensors,
            reversing: false,
        };
        Trial {
            task,
            world,
            obs,
            best: 0.0,
            steps_phase1: 0,
            steps_phase2: 0,
            reached_r1: false,
            reached_goal: false,
            done: false,
            phases,
            arrival: None,
        }
    }

    /// The task.
    pub fn task(&self) -> Task {
        self.task
    }

    /// The phases the run takes.
    pub fn phases(&self) -> TrialPhases {
        self.phases
    }

    /// The reading the run follows.
    pub fn reading(&self) -> &ArenaReading {
        self.world.reading()
    }

    /// The current observation: sensors for the coming step, already sensed.
    pub fn observation(&self) -> &Observation {
        &self.obs
    }

    /// Moves 64 ms with `wheels` (rad/s), applies the task rules, senses the next step.
    /// Once the run is done this changes nothing and returns the last observation.
    pub fn step(&mut self, wheels: WheelSpeeds) -> &Observation {
        if self.done {
            return &self.obs;
        }
        let report = self.world.step(wheels);
        self.arrival = None;
        let step = self.obs.step + 1;
        let pose = self.world.pose();
        match (self.task, self.obs.phase) {
            (Task::Phototaxis, _) => {
                self.steps_phase1 += 1;
                let reached = in_phototaxis_goal(&pose);
                self.best = self
                    .best
                    .max(phototaxis_step_fitness(pose.x + pose.y, step, reached));
                self.reached_goal = reached;
                self.done = reached || step >= PHOTOTAXIS_MAX_STEPS;
            }
            (Task::TMaze, 1) => {
                self.steps_phase1 += 1;
                let r1 = in_r1(&pose, self.world.reading());
                if r1 && self.phases == TrialPhases::Phase1Only {
                    self.reached_r1 = true;
                    self.done = true;
                } else if r1 {
                    self.reached_r1 = true;
                    self.obs.phase = 2;
                    self.arrival = Some(pose);
                    self.world.place_random_start(Task::TMaze);
                } else {
                    self.done = self.steps_phase1 >= TMAZE_PHASE_STEPS;
                }
            }
            (Task::TMaze, _) => {
                self.steps_phase2 += 1;
                let reading = self.world.reading();
                self.reached_goal = in_r2(&pose, reading);
                let ends_in_r1 =
                    reading.r1_in_phase2 == R1InPhase2::EndsRun && in_r1(&pose, reading);
                self.done =
                    self.reached_goal || ends_in_r1 || self.steps_phase2 >= TMAZE_PHASE_STEPS;
            }
        }
        let mut sensors = self.world.sense();
        sensors.bump_left = report.bump_left;
        sensors.bump_right = report.bump_right;
        self.obs = Observation {
            step,
            phase: self.obs.phase,
            pose: self.world.pose(),
            velocity: report.velocity,
            sensors,
            reversing: report.reversing,
        };
        &self.obs
    }

    /// Where the last step's move ended, when the trial then moved the robot elsewhere
    /// (§7: the step that reaches R1 puts it back in the start zone, and
    /// [`Trial::observation`] shows the pose after that); `None` when the observation's pose
    /// is where the move ended.
    pub fn arrival(&self) -> Option<Pose> {
        self.arrival
    }

    /// Whether the run is over.
    pub fn is_done(&self) -> bool {
        self.done
    }

    /// The run fitness: §6 (the largest step fitness so far, 0 before the first step;
    /// higher is better) or §7 (8000 / 4000 + st₁ / st₁ + st₂; lower is better).
    pub fn fitness(&self) -> f64 {
        match self.task {
            Task::Phototaxis => self.best,
            Task::TMaze => tmaze_fitness(
                self.phase1_steps_for_fitness(),
                self.reached_goal.then_some(self.steps_phase2),
            ),
        }
    }

    /// st₁ as §7's fitness takes it: the steps to R1 if it was reached; in a phase-2 run,
    /// which starts past R1, 0 (so its fitness is st₂ or 4000).
    fn phase1_steps_for_fitness(&self) -> Option<u64> {
        match self.phases {
            TrialPhases::Phase2Only => Some(0),
            TrialPhases::Whole | TrialPhases::Phase1Only => {
                self.reached_r1.then_some(self.steps_phase1)
            }
        }
    }

    /// The best run fitness this run can still end with: an upper bound in phototaxis, a
    /// lower bound in the T-maze ("better" is higher in §6, lower in §7), never passed by
    /// [`Trial::fitness`] at the run's end however the robot is driven from here. Once the
    /// run is done it is that fitness.
    ///
    /// - Phototaxis after st steps at x + y = s: the best so far, or a later step's
    ///   fitness. Every later step's distance term is at most 10000; the goal (the only
    ///   way past 10000 − (st + 1)) adds 2500 and needs at least k = ⌊(1.6 − s) / (√2 d)⌋
    ///   more steps (and at least one), d being [`Trial::max_move_per_step`] (x + y moves by
    ///   at most √2 times the distance moved). So the bound is the largest of the best so
    ///   far, 10000 − (st + 1) and, if st + k ≤ 8000, 12500 − (st + k).
    /// - T-maze in phase 1 after st₁ steps: the run ends at 8000, or reaches R1 after at
    ///   least one more step and R2 at least one step later: st₁ + 2 (a phase-1 run ends at
    ///   R1: 4000 + st₁ + 1, or 8000). In phase 2 after st₂
    ///   steps: st₁ + min(4000, st₂ + 1) (R1 entered again under `r1_in_phase2=ends-run`
    ///   ends the run at 4000 + st₁, no lower).
    ///
    /// Every term is a whole number of steps (the distance term only enters as its cap), so
    /// the bound is exact in floating point.
    ///
    /// ```
    /// use snn_arena::{Task, Trial, WheelSpeeds};
    /// let mut trial = Trial::new(Task::Phototaxis, 7);
    /// while !trial.is_done() {
    ///     let bound = trial.fitness_bound();
    ///     trial.step(WheelSpeeds::new(1.0, 1.1));
    ///     assert!(trial.fitness_bound() <= bound);
    /// }
    /// assert_eq!(trial.fitness_bound(), trial.fitness());
    /// ```
    pub fn fitness_bound(&self) -> f64 {
        if self.done {
            return self.fitness();
        }
        match (self.task, self.obs.phase) {
            (Task::Phototaxis, _) => {
                let st = self.obs.step;
                let reach = std::f64::consts::SQRT_2 * self.max_move_per_step();
                let gap = PHOTOTAXIS_GOAL - (self.obs.pose.x + self.obs.pose.y);
                // A float of at most 2⁵³ whose floor is taken: an integer in u64's range.
                let k = ((gap / reach).floor().max(1.0)) as u64;
                let wander = DISTANCE_TERM_CAP - (st + 1) as f64;
                let goal = match st + k <= PHOTOTAXIS_MAX_STEPS {
                    true => DISTANCE_TERM_CAP + GOAL_BONUS - (st + k) as f64,
                    false => f64::NEG_INFINITY,
                };
                self.best.max(wander).max(goal)
            }
            (Task::TMaze, 1) if self.phases == TrialPhases::Phase1Only => {
                tmaze_fitness(None, None).min((TMAZE_PHASE_STEPS + self.steps_phase1 + 1) as f64)
            }
            (Task::TMaze, 1) => (self.steps_phase1 + 2) as f64,
            (Task::TMaze, _) => {
                (self.steps_phase1 + TMAZE_PHASE_STEPS.min(self.steps_phase2 + 1)) as f64
            }
        }
    }

    /// Whether [`Trial::fitness_bound`] is strictly worse than `threshold` (phototaxis:
    /// lower, §6; T-maze: higher, §7): the run's own cutoff, which `arena_sim` applies after
    /// every robot step that does not end a trial started with one (the evolver's
    /// `Cutoff::run_threshold` makes it stop where the evolver's cutoff stops it in process).
    ///
    /// ```
    /// use snn_arena::{Task, Trial};
    /// let trial = Trial::new(Task::TMaze, 3);
    /// // at step 0 of phase 1 the T-maze run can still end with 2 steps
    /// assert_eq!(trial.fitness_bound(), 2.0);
    /// assert!(trial.bound_is_worse(1.5) && !trial.bound_is_worse(2.0));
    /// ```
    pub fn bound_is_worse(&self, threshold: f64) -> bool {
        let bound = self.fitness_bound();
        match self.task {
            Task::Phototaxis => bound < threshold,
            Task::TMaze => bound > threshold,
        }
    }

    /// [`World::max_move_per_step`] of this run's world.
    pub fn max_move_per_step(&self) -> f64 {
        self.world.max_move_per_step()
    }

    /// The run's progress so far.
    pub fn status(&self) -> TrialProgress {
        TrialProgress {
            task: self.task,
            step: self.obs.step,
            phase: self.obs.phase,
            fitness: self.fitness(),
            reached_r1: self.reached_r1,
            reached_goal: self.reached_goal,
            done: self.done,
            steps_phase1: self.steps_phase1,
            steps_phase2: self.steps_phase2,
        }
    }
}
