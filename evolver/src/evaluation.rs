//! The evaluation seam: what MODEL.md §6, §7 and §10 say about one controller's evaluation,
//! in one place, with each run made by a [`RunMaker`].
//!
//! An evaluation of a [`Plan`] (task, experiment seed, individual, reading, cutoff) is:
//! - run 0; in the T-maze, if it reached R1, five retests (run indices 1..=5, §7); under
//!   `retests=per-phase` run 0 and its five retests take phase 1 only, then run 6 phase 2
//!   and, if it reached R2, five phase-2 retests (runs 7..=11): [`tmaze_runs`];
//! - each run with its trial seed `trial_seed(experiment_seed, individual, run)` (§10);
//! - each run from a fresh network, or under `retests=kept-state` and `per-phase` a retest
//!   from the network as the previous run left it ([`NetworkStart`]: the kept-state rule,
//!   here only);
//! - stopped once it cannot reach the plan's [`Cutoff`] ([`RunOrder::stops`], asked by the
//!   maker after every robot step; then [`Evaluation::cut_short`]), where the cutoff's
//!   bound holds ([`cutoff_holds`]; elsewhere made in full);
//! - its runs combined into a fitness and "solved" ([`combine_runs`]; in the T-maze as
//!   `tmaze-fitness` says).
//!
//! [`Course`] is that rule as a state machine: it hands out the next [`RunOrder`] and takes
//! the run made. [`evaluate`] drives one course with one maker and holds the one retry
//! policy: a run that failed with a retryable error is made again (up to the maker's
//! [`RunMaker::attempts`], then for as long as [`RunMaker::waiting`] says), after
//! [`RunMaker::recover`]; a run that went on from a carried network state cannot be made
//! again alone, so the whole evaluation is, from run 0 (after [`RunMaker::restart`]).
//!
//! The makers: the in-process loop ([`crate::runner::InProcessRuns`]), a graph worker and a
//! graph recording (`evolver_graph`), and replay's drive (`evolver_record::replay`).
//!
//! `retests=per-phase` is a schedule of [`Course`]: its orders carry [`RunPhases`]'s
//! "phase 1 only" and "phase 2 only" with [`NetworkStart::Carried`], and a maker makes the
//! phases an order names; `tmaze-fitness=mean|run0|gate|worst` is a rule of
//! [`combine_runs`].
//!
//! A later feature plugs in here without changing the seam:
//! - **A lane evaluator** (L trials stepped in SIMD lanes, a lane refilled as its trial
//!   ends) holds one [`Course`] per lane: it asks each course for its next order, steps
//!   the lanes' runs together (asking [`RunOrder::stops`] per step, as a maker does), hands
//!   each finished run back with [`Course::push`], and starts the next job's course in the
//!   lane when [`Course::next_run`] says `None`. It drives courses itself, so a run need
//!   not be made in one call: a course is the state machine asking for its next run.

use serde::{Deserialize, Serialize};
use snn_arena::{Task, Trial};

use crate::cutoff::Cutoff;
use crate::observer::{RunResult, RunStart};
use crate::reading::{EvaluationReading, Reading, RetestState, TMazeFitness};
use crate::seeds::{device_seed, trial_seed};
use crate::EvolverError;

pub mod tmaze_runs;

/// Retest runs after a T-maze first run that reached R1 (§7).
pub const TMAZE_RETESTS: u32 = 5;

/// A controller's evaluation: its fitness and every run it took.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Controller fitness: phototaxis the run fitness, T-maze its runs combined as
    /// `tmaze-fitness` says (MODEL.md: their mean).
    pub fitness: f64,
    /// Phototaxis: reached the goal; T-maze: all 6 runs reached R2 (as `solved` says).
    pub solved: bool,
    /// The runs in order (1, or 6 for a T-maze controller that reached R1 in run 0; under
    /// `retests=per-phase` 1, 7 or 12).
    pub runs: Vec<RunResult>,
    /// The evaluation was stopped at its [`Cutoff`]: its last run is unfinished, and
    /// `fitness` is the best it could still have ended with, strictly worse than the cutoff
    /// (so the GA deletes it, as it would have with the exact fitness).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub cut_short: bool,
}

impl Evaluation {
    /// Total robot steps over all runs.
    pub fn steps(&self) -> u64 {
        self.runs.iter().map(|r| r.steps).sum()
    }
}

/// What is evaluated, besides the genome (which the maker holds): the task, the seeds'
/// inputs, the reading, and a GA child's cutoff.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    /// The task.
    pub task: Task,
    /// The experiment seed (§10).
    pub experiment_seed: u64,
    /// The individual's id (feeds the trial seeds).
    pub individual: u64,
    /// The reading every run and the combination follow.
    pub reading: Reading,
    /// The evaluation may stop once it cannot reach this (`None`: in full).
    pub cutoff: Option<Cutoff>,
}

impl Plan {
    /// Individual `individual` on `task` under experiment seed `experiment_seed`, MODEL.md's
    /// reading, in full.
    pub fn new(task: Task, experiment_seed: u64, individual: u64) -> Plan {
        Plan {
            task,
            experiment_seed,
            individual,
            reading: Reading::spec(),
            cutoff: None,
        }
    }

    /// The plan under `reading`.
    pub fn under(self, reading: &Reading) -> Plan {
        Plan {
            reading: *reading,
            ..self
        }
    }

    /// The reading this evaluation's network is built under: the plan's, with the device
    /// models' seed the evaluation's own, [`device_seed`] of (experiment seed, individual,
    /// the reading's `device-seed`), when a device model is on; the plan's unchanged when
    /// none is (so every text and result without device models stays as it was). Every
    /// maker builds its network from it (in process, the controller node through
    /// `SetGenome.reading`, replay), so each evaluated network is a new device population
    /// and all its runs share it (docs/model-notes/devices.md, "The draws").
    pub fn reading_with_devices(&self) -> Reading {
        let mut reading = self.reading;
        let device = &mut reading.network.device;
        if !device.models_off() {
            device.seed = device_seed(self.experiment_seed, self.individual, device.seed);
        }
        reading
    }

    /// The plan stopped at `cutoff`, if there is one.
    pub fn with_cutoff(self, cutoff: Option<Cutoff>) -> Plan {
        Plan { cutoff, ..self }
    }
}

/// The network state a run starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NetworkStart {
    /// Reset: MODEL.md's every run, and run 0 under every reading.
    Fresh,
    /// Going on from where the previous run left it (`retests=kept-state`); the wheel
    /// mapping starts afresh, as for every new run.
    Carried,
}

/// The phases a run takes: whole (MODEL.md's every run), or under `retests=per-phase` the
/// T-maze's phase 1 or phase 2 alone (the arena's `TrialPhases`, which a maker hands its
/// trial).
pub use snn_arena::TrialPhases as RunPhases;

/// One run to make.
#[derive(Debug, Clone)]
pub struct RunOrder<'a> {
    /// Which run, with its seed.
    pub start: RunStart,
    /// The network state it starts from.
    pub network: NetworkStart,
    /// The phases it takes.
    pub phases: RunPhases,
    cutoff: Option<Cutoff>,
    done: &'a [RunResult],
}

impl RunOrder<'_> {
    /// The evaluation's bound if it can stop now, with `trial` the run under way after a
    /// robot step that did not end it ([`Cutoff::stops`] with the runs made before).
    pub fn stops(&self, trial: &Trial) -> Option<f64> {
        self.cutoff
            .and_then(|c| c.stops(self.done, TMAZE_RETESTS, trial))
    }

    /// The run's own cutoff for a maker that does not hold the `Trial` (a worker pair's
    /// simulator): stop after the first robot step that does not end the run whose
    /// `Trial::fitness_bound` is strictly worse than this (`Trial::bound_is_worse`), which is
    /// where [`RunOrder::stops`] stops it ([`Cutoff::run_threshold`]). `None`: in full.
    pub fn run_threshold(&self) -> Option<f64> {
        self.cutoff
            .map(|c| c.run_threshold(self.done, TMAZE_RETESTS))
    }

    /// The evaluation's bound for a run stopped at [`RunOrder::run_threshold`] whose
    /// `Trial::fitness_bound` was `run` in `phase`: [`RunOrder::stops`]' answer at that step
    /// (`None` without a cutoff).
    pub fn bound_from_run(&self, run: f64, phase: u8) -> Option<f64> {
        self.cutoff
            .map(|c| c.evaluation_bound(self.done, TMAZE_RETESTS, run, phase))
    }

    /// Whether a cutoff is asked at all (a maker that cannot stop a run may ignore it: the
    /// GA's run is the same, `crate::cutoff`).
    pub fn has_cutoff(&self) -> bool {
        self.cutoff.is_some()
    }
}

/// A run made: its result, and the evaluation's bound if it was stopped at the cutoff
/// ([`RunOrder::stops`]'s answer; the result is then the unfinished run).
#[derive(Debug, Clone, PartialEq)]
pub struct RunMade {
    /// The run.
    pub result: RunResult,
    /// The bound it was stopped with.
    pub cut: Option<f64>,
}

impl From<RunResult> for RunMade {
    fn from(result: RunResult) -> RunMade {
        RunMade { result, cut: None }
    }
}

/// Why a run was not made.
#[derive(Debug)]
pub struct RunFailure {
    /// What went wrong.
    pub error: EvolverError,
    /// Whether making the run again may help (a stalled pair: yes; a refused genome, a
    /// stop on request, a recorder that cannot write: no).
    pub retryable: bool,
}

impl RunFailure {
    /// A failure that making the run again cannot mend.
    pub fn fatal(error: EvolverError) -> RunFailure {
        RunFailure {
            error,
            retryable: false,
        }
    }
}

impl From<EvolverError> for RunFailure {
    fn from(error: EvolverError) -> RunFailure {
        RunFailure::fatal(error)
    }
}

/// What makes one run as [`evaluate`] orders it: in process, over the graph, into a bag,
/// or from a bag's frames. It obeys the order's [`NetworkStart`] and asks
/// [`RunOrder::stops`] (or makes the run in full). The retry methods have the defaults of a
/// maker that never fails but fatally.
pub trait RunMaker {
    /// Makes one run.
    fn make(&mut self, order: &RunOrder<'_>) -> Result<RunMade, RunFailure>;

    /// How often a run is made before its evaluation fails (a carried run: how often the
    /// whole evaluation is made again).
    fn attempts(&self) -> u32 {
        1
    }

    /// Past [`RunMaker::attempts`], whether the maker still waits for its backend to come
    /// back (its own clock: a graph worker, the time since the run's first failure).
    fn waiting(&mut self) -> bool {
        false
    }

    /// Readies the maker to make `order` again after `failure` (waits until the backend is
    /// reachable, counts the re-run); an error ends the evaluation.
    fn recover(
        &mut self,
        failure: &EvolverError,
        order: &RunOrder<'_>,
    ) -> Result<(), EvolverError> {
        let _ = (failure, order);
        Ok(())
    }

    /// Readies the maker to make the whole evaluation again from run 0, after a run that
    /// went on from a carried network state failed with `failure`; an error (a maker that
    /// cannot take back what it has made, such as a bag) ends the evaluation.
    fn restart(&mut self, failure: EvolverError) -> Result<(), EvolverError> {
        let _ = failure;
        Ok(())
    }
}

/// One evaluation in progress: the §6/§7 schedule of its runs (see the module docs).
#[derive(Debug, Clone)]
pub struct Course {
    plan: Plan,
    runs: Vec<RunResult>,
    cut: Option<f64>,
}

impl Course {
    /// An evaluation of `plan` with no run made.
    pub fn new(plan: &Plan) -> Course {
        Course {
            plan: *plan,
            runs: Vec::new(),
            cut: None,
        }
    }

    /// The next run to make, or `None` when the evaluation is complete.
    pub fn next_run(&self) -> Option<RunOrder<'_>> {
        let plan = &self.plan;
        let run = self.runs.len() as u32;
        if self.cut.is_some() {
            return None;
        }
        let retests = plan.reading.evaluation.retests;
        let phases = match plan.task {
            Task::Phototaxis => (run == 0).then_some(RunPhases::Whole),
            Task::TMaze => tmaze_runs::next_phases(retests, &self.runs),
        }?;
        let kept = retests != RetestState::Fresh;
        Some(RunOrder {
            start: RunStart {
                task: plan.task,
                experiment_seed: plan.experiment_seed,
                individual: plan.individual,
                run,
                seed: trial_seed(plan.experiment_seed, plan.individual, run),
            },
            network: match run > 0 && kept {
                true => NetworkStart::Carried,
                false => NetworkStart::Fresh,
            },
            phases,
            cutoff: plan.cutoff.filter(|_| {
                plan.task == Task::Phototaxis || cutoff_holds(&plan.reading.evaluation)
            }),
            done: &self.runs,
        })
    }

    /// The runs made so far, in order.
    pub fn runs(&self) -> &[RunResult] {
        &self.runs
    }

    /// Takes the run made for the last order; a cut run ends the evaluation.
    pub fn push(&mut self, made: RunMade) {
        self.runs.push(made.result);
        self.cut = made.cut;
    }

    /// The evaluation of the runs made: combined ([`combine_runs`]), or cut short with its
    /// bound.
    pub fn finish(self) -> Evaluation {
        let (fitness, solved) = match self.cut {
            Some(bound) => (bound, false),
            None => combine_runs(self.plan.task, &self.runs, &self.plan.reading.evaluation),
        };
        Evaluation {
            fitness,
            solved,
            runs: self.runs,
            cut_short: self.cut.is_some(),
        }
    }
}

/// Whether [`crate::cutoff::Cutoff::stops`]'s bound (on the mean of whole runs) bounds the
/// T-maze fitness under `rules`: it does for `tmaze-fitness=mean`, and for `gate` and `worst`,
/// which are never better than the mean (8000, the largest run); not for `run0` (run 0
/// alone can be better than the mean) nor for `retests=per-phase` (another schedule).
/// Where it does not, evaluations are made in full.
pub fn cutoff_holds(rules: &EvaluationReading) -> bool {
    rules.retests != RetestState::PerPhase && rules.tmaze_fitness != TMazeFitness::Run0
}

/// The controller fitness and "solved" from its runs (§6, §7): phototaxis the run's fitness,
/// solved if it reached the goal; the T-maze as [`tmaze_runs::combine`] says (MODEL.md: the
/// mean of the run fitnesses, summed in run order, solved under `solved=all-runs` if 1 + 5
/// runs were made and every one reached R2, under `solved=first-run` if run 0 did). No
/// runs → (0, false).
pub fn combine_runs(task: Task, runs: &[RunResult], rules: &EvaluationReading) -> (f64, bool) {
    match (task, runs) {
        (_, []) => (0.0, false),
        (Task::Phototaxis, runs) => {
            let fitness = runs.iter().map(|r| r.fitness).sum::<f64>() / runs.len() as f64;
            (fitness, runs[0].reached_goal)
        }
        (Task::TMaze, runs) => tmaze_runs::combine(runs, rules),
    }
}

/// Evaluates `plan` with every run made by `maker` (the module docs: the schedule, the
/// kept-state rule, the cutoff, the retry policy).
pub fn evaluate(plan: &Plan, maker: &mut dyn RunMaker) -> Result<Evaluation, EvolverError> {
    let mut restarts = 0;
    loop {
        match make_runs(Course::new(plan), maker) {
            Ok(course) => return Ok(course.finish()),
            Err(Lost::Carried(error)) if restarts + 1 < maker.attempts() => {
                restarts += 1;
                maker.restart(error)?;
            }
            Err(Lost::Carried(error) | Lost::Failed(error)) => return Err(error),
        }
    }
}

/// How [`make_runs`] failed.
enum Lost {
    /// A run from a carried network state: only the whole evaluation can be made again.
    Carried(EvolverError),
    /// A run that cannot be made.
    Failed(EvolverError),
}

/// Every run of `course`, each made again after a retryable failure as the policy says.
fn make_runs(mut course: Course, maker: &mut dyn RunMaker) -> Result<Course, Lost> {
    while let Some(order) = course.next_run() {
        let mut attempt = 1;
        let made = loop {
            let failure = match maker.make(&order) {
                Ok(made) => break made,
                Err(failure) => failure,
            };
            if !failure.retryable {
                return Err(Lost::Failed(failure.error));
            }
            if order.network == NetworkStart::Carried {
                return Err(Lost::Carried(failure.error));
            }
            if attempt >= maker.attempts() && !maker.waiting() {
                return Err(Lost::Failed(failure.error));
            }
            maker
                .recover(&failure.error, &order)
                .map_err(Lost::Failed)?;
            attempt += 1;
        };
        course.push(made);
    }
    Ok(course)
}

#[cfg(test)]
#[path = "evaluation_tests.rs"]
mod tests;
