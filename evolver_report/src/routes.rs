//! How a T-maze controller gets to R2 in phase 2 (MODEL.md §7).
//!
//! The paper measures adaptation: after R1 the reward moves to R2, and a controller that
//! adapts goes to R2 instead. §7 lets phase 2 run on when the robot re-enters R1, though,
//! so a controller whose behaviour never changes can also reach R2: it drives back to R1,
//! bumps into the arm's end wall and follows the cross-bar to the other end. The report
//! tells these apart in every run of a controller's evaluation. [`RouteRecorder`] does it
//! while the run is made, and [`RouteCounts`] adds the routes up over controllers.
//!
//! ```
//! use evolver_report::routes::{Phase2Route, RouteCounts};
//! let mut counts = RouteCounts::default();
//! counts.add(&[Phase2Route::ViaR1, Phase2Route::Direct, Phase2Route::NoR1]);
//! assert_eq!((counts.controllers, counts.runs(), counts.reached_r2()), (1, 3, 2));
//! assert_eq!(counts.of(Phase2Route::ViaR1), 1);
//! ```

use snn_arena::reading::ArenaReading;
use snn_arena::task::in_r1;
use snn_arena::{Observation, TrialProgress};

use evolver::observer::RunResult;
use evolver::observer::{ObservedStep, Observer, RunStart};
use evolver::EvolverError;

/// What one run of a T-maze evaluation did after phase 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase2Route {
    /// R1 was never reached, so there was no phase 2.
    NoR1,
    /// Reached R2 without entering R1 again: the behaviour changed after the switch.
    Direct,
    /// Went back into R1, then on to R2: the phase-1 path, extended along the cross-bar.
    ViaR1,
    /// Went back into R1 and never reached R2.
    BackToR1,
    /// Reached neither arm's end in phase 2.
    Neither,
}

impl Phase2Route {
    /// Every route, in the order the report's columns list them.
    pub const ALL: [Phase2Route; 5] = [
        Phase2Route::NoR1,
        Phase2Route::Direct,
        Phase2Route::ViaR1,
        Phase2Route::BackToR1,
        Phase2Route::Neither,
    ];

    /// The route of a run that re-entered R1 in phase 2 (`back_in_r1`) or not.
    pub fn of(result: &RunResult, back_in_r1: bool) -> Phase2Route {
        match (result.reached_r1, result.reached_goal, back_in_r1) {
            (false, _, _) => Phase2Route::NoR1,
            (true, true, false) => Phase2Route::Direct,
            (true, true, true) => Phase2Route::ViaR1,
            (true, false, true) => Phase2Route::BackToR1,
            (true, false, false) => Phase2Route::Neither,
        }
    }

    /// The report's column heading.
    pub fn label(self) -> &'static str {
        match self {
            Phase2Route::NoR1 => "R1 not reached",
            Phase2Route::Direct => "straight to R2",
            Phase2Route::ViaR1 => "back to R1, then R2",
            Phase2Route::BackToR1 => "back to R1, not R2",
            Phase2Route::Neither => "neither arm",
        }
    }

    /// The key in summary.json.
    pub fn key(self) -> &'static str {
        match self {
            Phase2Route::NoR1 => "no_r1",
            Phase2Route::Direct => "direct",
            Phase2Route::ViaR1 => "via_r1",
            Phase2Route::BackToR1 => "back_to_r1",
            Phase2Route::Neither => "neither",
        }
    }
}

/// Classifies each run of an evaluation by its [`Phase2Route`] as the runner makes it. It
/// reads only the phase and pose of each step, and R1 as the runs' arena reading has it
/// (`Default`: MODEL.md's).
#[derive(Debug, Clone, Default)]
pub struct RouteRecorder {
    back_in_r1: bool,
    arena: ArenaReading,
    /// The route of every finished run, in run order.
    pub routes: Vec<Phase2Route>,
}

impl RouteRecorder {
    /// A recorder of runs made under `arena` (its R1 is the runs' R1).
    pub fn under(arena: ArenaReading) -> RouteRecorder {
        RouteRecorder {
            arena,
            ..RouteRecorder::default()
        }
    }
}

impl Observer for RouteRecorder {
    fn run_start(
        &mut self,
        _: &RunStart,
        _: &Observation,
        _: &TrialProgress,
    ) -> Result<(), EvolverError> {
        self.back_in_r1 = false;
        Ok(())
    }
    fn step(&mut self, record: &ObservedStep) -> Result<(), EvolverError> {
        // The step that reaches R1 is a phase-1 step, so a phase-2 pose in R1 is a return.
        self.back_in_r1 |= record.phase == 2 && in_r1(&record.observation.pose, &self.arena);
        Ok(())
    }
    fn run_end(&mut self, result: &RunResult) -> Result<(), EvolverError> {
        self.routes.push(Phase2Route::of(result, self.back_in_r1));
        Ok(())
    }
}

/// Runs per [`Phase2Route`], added up over controllers.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RouteCounts {
    /// Controllers added.
    pub controllers: usize,
    counts: [usize; 5],
}

impl RouteCounts {
    /// Adds the runs of one controller's evaluation.
    pub fn add(&mut self, routes: &[Phase2Route]) {
        self.controllers += 1;
        for &r in routes {
            self.counts[Self::index(r)] += 1;
        }
    }

    fn index(route: Phase2Route) -> usize {
        Phase2Route::ALL
            .iter()
            .position(|&r| r == route)
            .expect("ALL lists every route")
    }

    /// Adds another count's controllers and runs.
    pub fn merge(&mut self, other: &RouteCounts) {
        self.controllers += other.controllers;
        for (a, b) in self.counts.iter_mut().zip(other.counts) {
            *a += b;
        }
    }

    /// Runs that took `route`.
    pub fn of(&self, route: Phase2Route) -> usize {
        self.counts[Self::index(route)]
    }

    /// All runs.
    pub fn runs(&self) -> usize {
        self.counts.iter().sum()
    }

    /// Runs that reached R2 (either way).
    pub fn reached_r2(&self) -> usize {
        self.of(Phase2Route::Direct) + self.of(Phase2Route::ViaR1)
    }

    /// Runs that reached R1 (and so had a phase 2).
    pub fn reached_r1(&self) -> usize {
        self.runs() - self.of(Phase2Route::NoR1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use snn_arena::{Pose, Task};
    use snn_network::genome::Genome;

    use evolver::evaluation::Plan;
    use evolver::observer::VecObserver;
    use evolver::runner::evaluate_in_process;

    fn result(reached_r1: bool, reached_goal: bool) -> RunResult {
        RunResult {
            run: 0,
            seed: 0,
            fitness: 0.0,
            steps: 0,
            reached_r1,
            reached_goal,
            steps_phase1: 0,
            steps_phase2: 0,
        }
    }

    #[test]
    fn every_outcome_has_its_route() {
        use Phase2Route::*;
        // (reached R1, reached R2, back in R1 in phase 2) → route
        for (r1, r2, back, route) in [
            (false, false, false, NoR1),
            (true, true, false, Direct),
            (true, true, true, ViaR1),
            (true, false, true, BackToR1),
            (true, false, false, Neither),
        ] {
            assert_eq!(Phase2Route::of(&result(r1, r2), back), route);
        }
    }

    #[test]
    fn routes_follow_the_phase_2_poses_of_a_real_evaluation() {
        let genome = Genome::from_json(
            include_str!("../../bags/tmaze_unipolar_genome.json"),
            snn_network::genome::SiteRule::NoIo,
        )
        .expect("shipped genome");
        let mut vec = VecObserver::default();
        let evaluation = evaluate_in_process(&genome, &Plan::new(Task::TMaze, 1, 0), &mut vec)
            .expect("evaluation");
        // Fed the same calls, the route recorder agrees with the runs' own outcomes.
        let mut rec = RouteRecorder::default();
        for (k, (start, end)) in vec.starts.iter().zip(&vec.ends).enumerate() {
            rec.run_start(start, &vec.firsts[k].0, &vec.firsts[k].1)
                .unwrap();
            for s in vec.steps.iter().filter(|s| s.run == k as u32) {
                rec.step(s).unwrap();
            }
            rec.run_end(end).unwrap();
        }
        assert_eq!(rec.routes.len(), evaluation.runs.len());
        let mut counts = RouteCounts::default();
        counts.add(&rec.routes);
        let count = |f: fn(&RunResult) -> bool| evaluation.runs.iter().filter(|r| f(r)).count();
        assert_eq!(counts.reached_r2(), count(|r| r.reached_goal));
        assert_eq!(counts.reached_r1(), count(|r| r.reached_r1));

        // Only a phase-2 pose in R1 counts as a return.
        let mut step = vec.steps[0].clone();
        step.observation.pose = Pose {
            x: -0.9,
            y: 0.6,
            heading: 0.0,
        };
        let mut rec = RouteRecorder::default();
        let (start, first) = (&vec.starts[0], vec.firsts[0]);
        step.phase = 1;
        rec.run_start(start, &first.0, &first.1).unwrap();
        rec.step(&step).unwrap();
        rec.run_end(&result(true, true)).unwrap();
        step.phase = 2;
        rec.run_start(start, &first.0, &first.1).unwrap();
        rec.step(&step).unwrap();
        rec.run_end(&result(true, true)).unwrap();
        rec.run_start(start, &first.0, &first.1).unwrap();
        rec.run_end(&result(true, false)).unwrap();
        assert_eq!(
            rec.routes,
            [
                Phase2Route::Direct,
                Phase2Route::ViaR1,
                Phase2Route::Neither
            ]
        );
    }
}
