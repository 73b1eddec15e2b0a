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

use crate::observer::RunResult;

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
        let bound = self.evaluation_bound(
            done,
            retests,
            trial.fitness_bound(),
            trial.observation().phase,
        );
        self.deletes(bound).then_some(bound)
    }

    /// The evaluation's bound of [`Cutoff::stops`] when the run under way (run index
    /// `done.len()`) can still end with `run` at best and is in `phase`: what a maker that
    /// learnt the run's bound from elsewhere (the simulator of a worker pair) reports.
    pub fn evaluation_bound(&self, done: &[RunResult], retests: u32, run: f64, phase: u8) -> f64 {
        match self.task {
            Task::Phototaxis => run,
            Task::TMaze => {
                let retests = retests as usize;
                let to_come = retests - done.len().min(retests);
                let at_least = done.iter().map(|r| r.fitness).sum::<f64>()
                    + run
                    + to_come as f64 * TMAZE_MIN_RUN_FITNESS;
                let with_retests = at_least / (1 + retests) as f64;
                match done.is_empty() && phase == 1 {
                    true => with_retests.min(tmaze_fitness(None, None)),
                    false => with_retests,
                }
            }
        }
    }

    /// The run's own threshold: the run under way (run index `done.len()`) is stopped by
    /// [`Cutoff::stops`] exactly when its `Trial::fitness_bound` is strictly worse than this
    /// (`Trial::bound_is_worse`), so a simulator that owns the `Trial` can stop it at the
    /// same robot step without knowing the runs made or how §7 combines them.
    ///
    /// Phototaxis: the worst fitness itself. T-maze: the largest float64 whose evaluation
    /// bound (the runs made, plus it, plus 2 for each run to come, over 6) is not deleted,
    /// found by bisection over the floats' bit patterns: the bound is a sum and a division,
    /// each monotone in IEEE arithmetic, so every larger run bound is deleted and no smaller
    /// one is. That is the phase-2 (and later-run) form; in phase 1 of run 0 `stops` also
    /// takes the lesser with 8000, which never binds: a run's bound is at most 8000, so
    /// (bound + 10) / 6 < 8000 (the tests check both phases).
    pub fn run_threshold(&self, done: &[RunResult], retests: u32) -> f64 {
        if self.task == Task::Phototaxis {
            return self.worst;
        }
        let deleted = |run: f64| self.deletes(self.evaluation_bound(done, retests, run, 2));
        if deleted(0.0) {
            return f64::NEG_INFINITY;
        }
        if !deleted(f64::INFINITY) {
            return f64::INFINITY;
        }
        // kept at lo, deleted at hi; the bits of non-negative floats order as the floats
        let (mut lo, mut hi) = (0.0f64.to_bits(), f64::INFINITY.to_bits());
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            match deleted(f64::from_bits(mid)) {
                true => hi = mid,
                false => lo = mid,
            }
        }
        f64::from_bits(lo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use snn_arena::WheelSpeeds;

    fn run(fitness: f64) -> RunResult {
        RunResult {
            run: 0,
            seed: 0,
            fitness,
            steps: fitness as u64,
            reached_r1: true,
            reached_goal: true,
            steps_phase1: 0,
            steps_phase2: 0,
        }
    }

    proptest! {
        /// The run's threshold stops a T-maze run at exactly the bounds `stops` stops it at,
        /// in phase 1 and 2, whatever the runs made and the worst fitness: every whole run
        /// bound a trial can have (0..=8000) and any float.
        #[test]
        fn the_tmaze_run_threshold_is_the_cutoff(
            worst in prop_oneof![1.0..8000.0f64, (2u32..8000).prop_map(f64::from),
                (12u32..48000).prop_map(|n| f64::from(n) / 6.0)],
            done in proptest::collection::vec((2u32..8000).prop_map(f64::from), 0..6),
            floats in proptest::collection::vec(0.0..9000.0f64, 20),
        ) {
            let cutoff = Cutoff::new(Task::TMaze, worst);
            let done: Vec<RunResult> = done.into_iter().map(run).collect();
            let x = cutoff.run_threshold(&done, 5);
            let bounds = (0..=8001u32).map(f64::from).chain(floats);
            for b in bounds {
                for phase in [1, 2] {
                    let stops = cutoff.deletes(cutoff.evaluation_bound(&done, 5, b, phase));
                    prop_assert_eq!(stops, b > x, "bound {} phase {} threshold {}", b, phase, x);
                }
            }
        }
    }

    /// On real trials: `Trial::bound_is_worse` of the run's threshold is `stops`, step for
    /// step, in both tasks (a robot that circles, one that drives straight).
    #[test]
    fn a_trial_is_stopped_by_its_threshold_where_the_cutoff_stops_it() {
        let cases = [
            (Task::Phototaxis, 9_000.0, vec![]),
            (Task::Phototaxis, 12_000.0, vec![]),
            (Task::TMaze, 700.0, vec![]),
            (Task::TMaze, 900.0, vec![run(300.0), run(4000.0)]),
            (Task::TMaze, 8_000.0, vec![]),
        ];
        for (task, worst, done) in cases {
            let cutoff = Cutoff::new(task, worst);
            let x = cutoff.run_threshold(&done, 5);
            for (seed, wheels) in [(1, (0.3, 1.0)), (2, (1.0, 1.0)), (3, (0.0, 0.0))] {
                let mut trial = Trial::new(task, seed);
                let mut stopped = false;
                while !trial.is_done() {
                    trial.step(WheelSpeeds::new(wheels.0, wheels.1));
                    if trial.is_done() {
                        break;
                    }
                    let stops = cutoff.stops(&done, 5, &trial);
                    assert_eq!(trial.bound_is_worse(x), stops.is_some(), "{task} {worst}");
                    if let Some(bound) = stops {
                        let phase = trial.observation().phase;
                        let again = cutoff.evaluation_bound(&done, 5, trial.fitness_bound(), phase);
                        assert_eq!(again.to_bits(), bound.to_bits());
                        stopped = true;
                        break;
                    }
                }
                if task == Task::Phototaxis && worst == 12_000.0 {
                    assert!(stopped, "a robot short of the goal is stopped");
                }
            }
        }
    }
}
