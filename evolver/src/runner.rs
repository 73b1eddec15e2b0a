//! The in-process run maker: each run of an evaluation closed in this process (MODEL.md §6,
//! §7, §10), the [`crate::evaluation`] seam's [`RunMaker`] for the GA, the screen, the
//! report's re-runs, recordings and replay's check.
//!
//! The loop is the same one the ROS graph runs, with the two step functions called
//! directly: `Controller::step(inputs) → (StepReport, wheel speeds)` (the network and its §4
//! mapping, `snn_network::controller`, as the `snn_controller` node steps it), then
//! `Trial::step(wheels) → Observation`, until the trial is done ([`run_trial`]). Which runs,
//! their seeds, the network state each starts from and the fitness are the seam's.
//!
//! ```no_run
//! use evolver::{evaluation::Plan, observer::NullObserver, runner::evaluate_in_process};
//! use snn_arena::Task;
//! # let genome: snn_network::genome::Genome = unimplemented!();
//! let plan = Plan::new(Task::Phototaxis, 42, 0);
//! let eval = evaluate_in_process(&genome, &plan, &mut NullObserver).unwrap();
//! println!("fitness {} solved {}", eval.fitness, eval.solved);
//! ```

use snn_arena::{ArenaReading, Trial, WheelSpeeds, ROBOT_STEP_SECONDS};
use snn_network::controller::Controller;
use snn_network::genome::Genome;

use crate::evaluation::{
    evaluate, Evaluation, NetworkStart, Plan, RunFailure, RunMade, RunMaker, RunOrder, RunPhases,
};
use crate::observer::{ObservedStep, Observer, RunResult, RunStart};
use crate::EvolverError;

/// Nanoseconds of simulated time per robot step (64 ms, §5).
pub const ROBOT_STEP_NS: u64 = (ROBOT_STEP_SECONDS * 1e9 + 0.5) as u64;

/// Evaluates `genome` as `plan` says, every run made in this process and reported to
/// `recorder`.
pub fn evaluate_in_process(
    genome: &Genome,
    plan: &Plan,
    recorder: &mut dyn Observer,
) -> Result<Evaluation, EvolverError> {
    let mut runs = InProcessRuns::new(genome, plan, recorder)?;
    evaluate(plan, &mut runs)
}

/// Runs made in this process: one controller (the genome under the reading's controller
/// options) stepped in a `Trial` of the reading's arena, reporting to a recorder.
pub struct InProcessRuns<'r> {
    controller: Controller,
    arena: ArenaReading,
    recorder: &'r mut dyn Observer,
}

impl<'r> InProcessRuns<'r> {
    /// The maker of `plan`'s runs of `genome` (validated: an invalid genome is
    /// [`EvolverError::Genome`] of the plan's individual).
    pub fn new(
        genome: &Genome,
        plan: &Plan,
        recorder: &'r mut dyn Observer,
    ) -> Result<InProcessRuns<'r>, EvolverError> {
        let sites = plan.reading.network.sites;
        genome
            .validate(sites)
            .map_err(|source| EvolverError::Genome {
                individual: plan.individual,
                source,
            })?;
        Ok(InProcessRuns::with_controller(
            Controller::new(genome, plan.reading_with_devices().controller()),
            plan.reading.arena,
            recorder,
        ))
    }

    /// The maker of runs of `controller` (already built, e.g. on a chosen kernel) in the
    /// arena `arena`; [`InProcessRuns::new`] builds the controller from the genome.
    pub fn with_controller(
        controller: Controller,
        arena: ArenaReading,
        recorder: &'r mut dyn Observer,
    ) -> InProcessRuns<'r> {
        InProcessRuns {
            controller,
            arena,
            recorder,
        }
    }
}

impl InProcessRuns<'_> {
    /// The controller the runs step (after an evaluation: as its last run left it).
    pub fn controller(&self) -> &Controller {
        &self.controller
    }
}

impl RunMaker for InProcessRuns<'_> {
    fn make(&mut self, order: &RunOrder<'_>) -> Result<RunMade, RunFailure> {
        if order.network == NetworkStart::Fresh {
            self.controller.reset();
        }
        let stop = |trial: &Trial| order.stops(trial);
        let (result, cut) = run_trial_taking(
            &mut self.controller,
            &order.start,
            self.arena,
            order.phases,
            &mut *self.recorder,
            stop,
        )?;
        Ok(RunMade { result, cut })
    }
}

/// Runs one trial to its end as a new trial of `controller` (its wheel mapping starts
/// afresh; the network as the caller left it: callers reset it) in the arena read by
/// `arena` (the controller carries its own (low, low) reading), reporting to `recorder`.
/// It also stops once `stop`, asked after every robot step that does not end the run,
/// returns a bound ([`RunOrder::stops`]' answer): then the result is the unfinished run so
/// far, with the bound.
pub fn run_trial(
    controller: &mut Controller,
    start: &RunStart,
    arena: ArenaReading,
    recorder: &mut dyn Observer,
    stop: impl FnMut(&Trial) -> Option<f64>,
) -> Result<(RunResult, Option<f64>), EvolverError> {
    run_trial_taking(controller, start, arena, RunPhases::Whole, recorder, stop)
}

/// [`run_trial`] of a trial that takes only `phases` (`retests=per-phase`'s phase-1 and
/// phase-2 runs; `Trial::with_phases`).
pub fn run_trial_taking(
    controller: &mut Controller,
    start: &RunStart,
    arena: ArenaReading,
    phases: RunPhases,
    recorder: &mut dyn Observer,
    mut stop: impl FnMut(&Trial) -> Option<f64>,
) -> Result<(RunResult, Option<f64>), EvolverError> {
    controller.new_trial();
    let mut trial = Trial::with_phases(start.task, start.seed, arena, phases);
    recorder.run_start(start, trial.observation(), &trial.status())?;
    let wants_steps = recorder.wants_steps();
    let mut step = 0u64;
    let mut cut = None;
    while !trial.is_done() {
        let before = trial.observation();
        let (phase, sensors) = (before.phase, before.sensors);
        let inputs = sensors.network_inputs();
        // The network's weight statistics only where a recorder takes them.
        let answer = wants_steps.then(|| controller.step(&inputs));
        let (left, right) = match &answer {
            Some(answer) => answer.wheels,
            None => controller.step_wheels(&inputs),
        };
        let wheels = WheelSpeeds { left, right };
        let observation = *trial.step(wheels);
        if let Some(answer) = answer {
            let record = ObservedStep {
                run: start.run,
                phase,
                step,
                sim_time_ns: (step + 1) * ROBOT_STEP_NS,
                inputs,
                sensors,
                report: answer.report,
                wheels,
                observation,
                arrival: trial.arrival(),
                status: trial.status(),
            };
            recorder.step(&record)?;
        }
        step += 1;
        if trial.is_done() {
            break;
        }
        if let Some(bound) = stop(&trial) {
            cut = Some(bound);
            break;
        }
    }
    let status = trial.status();
    let result = RunResult {
        run: start.run,
        seed: start.seed,
        fitness: trial.fitness(),
        steps: status.step,
        reached_r1: status.reached_r1,
        reached_goal: status.reached_goal,
        steps_phase1: status.steps_phase1,
        steps_phase2: status.steps_phase2,
    };
    recorder.run_end(&result)?;
    Ok((result, cut))
}

#[cfg(test)]
#[path = "runner_tests.rs"]
pub(crate) mod tests;
