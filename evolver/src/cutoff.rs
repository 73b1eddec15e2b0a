//! Stopping a child's evaluation once the GA is sure to delete it (MODEL.md §9), with the
//! same run as a result.
//!
//! Each generation adds two children to the population and deletes the two worst of the
//! enlarged population, ties oldest first (`ga::worst`). A child whose fitness is strictly
//! worse than the worst member of the population is one of those two whatever the other
//! child scores: every member ranks after it, and only the other child can rank before it.
//! Its exact fitness then reaches nothing: not the population, not the statistics, not a
//! later draw (the GA's draws come before the evaluations, and a trial's seed is its own,
//! §10). So its evaluation may stop as soon as the best fitness it can still end with is
//! strictly worse than the population's worst, the [`Cutoff`].
//!
//! That bound is [`snn_arena::Trial::fitness_bound`] of the run under way, combined with
//! the runs made as §7 combines them (see [`Cutoff::stops`]). A stopped evaluation carries
//! the bound as its fitness ([`crate::evaluation::Evaluation::cut_short`]). The bound is strictly
//! worse than every member too, so `ga::worst` deletes the same two individuals as it would
//! with the exact fitness:
//! - both children stopped: both are deleted, as both would have been;
//! - one stopped: it is deleted, and the other deletion is the worst of the members and the
//!   other child, as before (if the other child ranks before the stopped one, it ranks before
//!   every member too).
//!
//! The GA's run is therefore the same with and without the cutoff, generation for
//! generation; only the robot steps simulated differ (`ga_tests.rs` compares whole runs).
//!
//! ```
//! use snn_arena::{Task, Trial, WheelSpeeds};
//! use evolver::cutoff::Cutoff;
//! // A population whose worst scores 11 000 in phototaxis: the goal within 1 500 steps.
//! let cutoff = Cutoff::new(Task::Phototaxis, 11_000.0);
//! let mut trial = Trial::new(Task::Phototaxis, 1);
//! let mut steps = 0;
//! while !trial.is_done() && cutoff.stops(&[], 5, &trial).is_none() {
//!     trial.step(WheelSpeeds::new(0.0, 0.0)); // a robot that never moves
//!     steps += 1;
//! }
//! // It is stopped long before the 8 000 steps of its trial.
//! assert!(steps < 1_500, "{steps}");
//! ```

use snn_arena::task::tmaze_fitness;
use snn_arena::{Task, Trial};

use crate::recorder::RunResult;

/// The fewest steps a T-maze run can take to its fitness: one to R1 and one to R2.
const TMAZE_MIN_RUN_FITNESS: f64 = 2.0;

/// The fitness of the population's worst member: a child that cannot do at least as well
/// is deleted in its generation, so its evaluation can stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cutoff {
    task: Task,
    worst: f64,
}

impl Cutoff {
    /// The cutoff of a population whose worst fitness on `task` is `worst`.
    pub fn new(task: Task, worst: f64) -> Cutoff {
        Cutoff { task, worst }
    }

    /// Whether a controller of this fitness is deleted in its generation for sure: its
    /// fitness is strictly worse than the worst member's (§6 higher is better, §7 lower).
    pub fn deletes(&self, fitness: f64) -> bool {
        match self.task {
            Task::Phototaxis => fitness < self.worst,
            Task::TMaze => fitness > self.worst,
        }
    }

    /// The best fitness the evaluation can still end with, if that is strictly worse than
    /// the cutoff (the evaluation can stop), else `None`. `done` are the runs made, in
    /// order; `trial` is the run under way (run index `done.len()`); `retests` follow a
    /// T-maze first run that reached R1 (`evaluation::TMAZE_RETESTS`, 5).
    ///
    /// - Phototaxis: the trial's bound (one run).
    /// - T-maze, first run not yet at R1: it ends at 8000 alone, or reaches R1 and is
    ///   followed by the retests, of at least 2 steps each: the lesser of 8000 and
    ///   (bound + 5 · 2) / 6.
    /// - T-maze otherwise (six runs in all): (the runs made + the run's bound + 2 for each
    ///   run still to come) / 6.
    ///
    /// Run fitnesses are whole numbers of steps, so these sums are exact, and the mean §7
    /// takes is at least the bound's.
    pub fn stops(&self, done: &[RunResult], retests: u32, trial: &Trial) -> Option<f64> {
        let run = trial.fitness_bound();
        let bound = match self.task {
            Task::Phototaxis => run,
            Task::TMaze => {
                let retests = retests as usize;
                let to_come = retests - done.len().min(retests);
                let at_least = done.iter().map(|r| r.fitness).sum::<f64>()
                    + run
                    + to_come as f64 * TMAZE_MIN_RUN_FITNESS;
                let with_retests = at_least / (1 + retests) as f64;
                match done.is_empty() && trial.observation().phase == 1 {
                    true => with_retests.min(tmaze_fitness(None, None)),
                    false => with_retests,
                }
            }
        };
        self.deletes(bound).then_some(bound)
    }
}
