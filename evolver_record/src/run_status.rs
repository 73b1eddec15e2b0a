//! A run's [`RunResult`] read back from its `trial_status` messages: live from a worker pair
//! (`evolver_graph`) or from a bag (replay's drive), one reading for both.

use evolver::evaluation::RunPhases;
use evolver::observer::{RunResult, RunStart};
use snn_arena::Task;
use snn_msgs::TrialStatus;

/// The run's result from the statuses of its trial, which took `phases`: the final one, and
/// the step of the first phase-2 status (the T-maze phase switch, = steps in phase 1; a
/// phase-2 run has none).
pub fn run_result(
    start: &RunStart,
    phases: RunPhases,
    last: &TrialStatus,
    phase2_from: Option<u64>,
) -> Option<RunResult> {
    let steps = last.step;
    let steps_phase1 = match (start.task, last.phase, phases) {
        (_, _, RunPhases::Phase2Only) => 0,
        (Task::TMaze, 2, _) => phase2_from?,
        _ => steps,
    };
    Some(RunResult {
        run: start.run,
        seed: start.seed,
        fitness: last.fitness,
        steps,
        reached_r1: last.reached_r1,
        reached_goal: last.reached_goal,
        steps_phase1,
        steps_phase2: steps - steps_phase1,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn start(task: Task) -> RunStart {
        RunStart {
            task,
            experiment_seed: 1,
            individual: 2,
            run: 0,
            seed: 99,
        }
    }

    /// §7: a T-maze run that switched phase at step 120 and reached R2 at step 300 took 120
    /// phase-1 and 180 phase-2 steps; fitness st1 + st2 = 300 travels as float64.
    #[test]
    fn the_run_result_follows_from_the_final_status_and_the_phase_switch() {
        let last = TrialStatus {
            task: "tmaze".into(),
            phase: 2,
            step: 300,
            fitness: 300.0,
            reached_r1: true,
            reached_goal: true,
            done: true,
            ..TrialStatus::default()
        };
        let r = run_result(&start(Task::TMaze), RunPhases::Whole, &last, Some(120)).unwrap();
        assert_eq!(
            (r.steps, r.steps_phase1, r.steps_phase2, r.fitness, r.seed),
            (300, 120, 180, 300.0, 99)
        );
        assert!(
            run_result(&start(Task::TMaze), RunPhases::Whole, &last, None).is_none(),
            "a missed switch is not guessed"
        );
        let phase2 = TrialStatus {
            reached_r1: false,
            step: 180,
            fitness: 180.0,
            ..last.clone()
        };
        let r = run_result(&start(Task::TMaze), RunPhases::Phase2Only, &phase2, None).unwrap();
        assert_eq!((r.steps_phase1, r.steps_phase2, r.fitness), (0, 180, 180.0));
        let photo = TrialStatus {
            phase: 1,
            step: 8000,
            fitness: 1234.5,
            done: true,
            ..TrialStatus::default()
        };
        let r = run_result(&start(Task::Phototaxis), RunPhases::Whole, &photo, None).unwrap();
        assert_eq!(
            (r.steps_phase1, r.steps_phase2, r.reached_r1),
            (8000, 0, false)
        );
    }
}
