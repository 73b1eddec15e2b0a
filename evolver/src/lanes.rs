//! The lane evaluator: a batch's evaluations stepped [`LANES`] at a time, each lane's network
//! one lane of `snn_network::network::lanes` (the lane kernel, bit for bit the
//! scalar network), each lane's arena its own scalar `Trial`.
//!
//! Each lane is driven by its evaluation's [`Course`], as the [`crate::evaluation`] seam's
//! module docs say a lane evaluator plugs in: the lane asks its course for the next
//! [`RunOrder`], resets its network for a fresh run (a carried one goes on), starts the
//! run's trial and wheel mapping afresh, steps it together with the other lanes, asks
//! [`RunOrder::stops`] after every robot step that did not end the run (the cutoff, as the
//! in-process maker asks it), and hands the run made back with [`Course::push`]. When the
//! course has no next run the evaluation is finished and the lane takes the batch's next
//! evaluation, so a T-maze evaluation's retests follow its run 0 in its lane while the
//! other lanes go on with theirs, whatever their lengths.
//!
//! Lanes hold networks of one synapse type, one bucket (`network::lanes::bucket`) and one
//! network reading: a batch is grouped by these, and each group is stepped in its own lane
//! set. A genome past the largest bucket is evaluated by the scalar in-process maker. The
//! results are the in-process backend's, bit for bit (`tests/lanes.rs` checks it on whole
//! evaluations and on `replicate`'s generations.csv).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use snn_arena::{ArenaReading, Task, Trial, WheelSpeeds};
use snn_network::action::{Drive, LowLow, WHEEL_SPEED_MAX};
use snn_network::genome::{Genome, INPUTS};
use snn_network::network::lanes::{bucket, LaneNetworks, LANES};

use crate::evaluation::{Course, Evaluation, NetworkStart, Plan, RunMade};
use crate::evaluator::{Evaluator, Job};
use crate::observer::{NullObserver, RunResult, RunStart};
use crate::reading::Reading;
use crate::runner::evaluate_in_process;
use crate::EvolverError;

/// Evaluates in this process, in lanes, under a reading; the calling thread only (one
/// evaluator per core, as [`crate::evaluator::InProcess::serial`]). With a stop flag
/// ([`LaneEvaluator::with_stop`]) every evaluation not yet started once it is set fails
/// with [`EvolverError::Stopped`].
#[derive(Debug, Clone)]
pub struct LaneEvaluator {
    /// The reading every evaluation follows.
    pub reading: Reading,
    stop: Option<Arc<AtomicBool>>,
}

impl LaneEvaluator {
    /// The lane evaluator under `reading`, never stopped.
    pub fn new(reading: Reading) -> LaneEvaluator {
        LaneEvaluator {
            reading,
            stop: None,
        }
    }

    /// Evaluations fail with [`EvolverError::Stopped`] once `stop` is set.
    pub fn with_stop(self, stop: Arc<AtomicBool>) -> LaneEvaluator {
        LaneEvaluator {
            stop: Some(stop),
            ..self
        }
    }
}

impl Evaluator for LaneEvaluator {
    fn name(&self) -> &'static str {
        "lanes"
    }

    fn evaluate_job(
        &mut self,
        job: &Job<'_>,
        task: Task,
        experiment_seed: u64,
    ) -> Result<Evaluation, EvolverError> {
        let mut made = self.evaluate_batch(std::slice::from_ref(job), task, experiment_seed)?;
        Ok(made.remove(0))
    }

    fn evaluate_batch(
        &mut self,
        jobs: &[Job<'_>],
        task: Task,
        experiment_seed: u64,
    ) -> Result<Vec<Evaluation>, EvolverError> {
        let items: Vec<(&Genome, Plan)> = jobs
            .iter()
            .map(|j| {
                let plan = Plan::new(task, experiment_seed, j.individual)
                    .under(&self.reading)
                    .with_cutoff(j.cutoff);
                (j.genome, plan)
            })
            .collect();
        evaluate_plans(&items, self.stop.as_deref())
            .into_iter()
            .collect()
    }
}

/// Evaluates every `(genome, plan)` in lanes (plans may differ in task, seeds, reading and
/// cutoff); result `k` belongs to `items[k]`. With `stop` set, evaluations not yet started
/// fail with [`EvolverError::Stopped`].
pub fn evaluate_plans(
    items: &[(&Genome, Plan)],
    stop: Option<&AtomicBool>,
) -> Vec<Result<Evaluation, EvolverError>> {
    let mut results: Vec<Option<Result<Evaluation, EvolverError>>> =
        (0..items.len()).map(|_| None).collect();
    let mut groups: Vec<(Group, Vec<usize>)> = Vec::new();
    for (k, (genome, plan)) in items.iter().enumerate() {
        if let Err(source) = genome.validate(plan.reading.network.sites) {
            let individual = plan.individual;
            results[k] = Some(Err(EvolverError::Genome { individual, source }));
            continue;
        }
        // A genome too wide for every bucket, or under device models (which run on the
        // device kernel only), is evaluated by the scalar kernels: the same result.
        let lanes_fit = plan.reading.network.device.models_off();
        let Some(capacity) = bucket(genome.hidden.len()).filter(|_| lanes_fit) else {
            results[k] = Some(evaluate_in_process(genome, plan, &mut NullObserver));
            continue;
        };
        let group = Group {
            synapse: genome.synapse,
            capacity,
            network: plan.reading.controller().network,
        };
        match groups.iter_mut().find(|(g, _)| *g == group) {
            Some((_, members)) => members.push(k),
            None => groups.push((group, vec![k])),
        }
    }
    for (group, members) in groups {
        run_group(group, &members, items, stop, &mut results);
    }
    results
        .into_iter()
        .map(|r| r.expect("every item evaluated"))
        .collect()
}

/// What the networks of one lane set share.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Group {
    synapse: snn_network::genome::SynapseType,
    capacity: usize,
    network: snn_network::reading::NetworkReading,
}

/// One lane's evaluation under way: its item, its course, and the run being made.
struct Slot {
    item: usize,
    course: Course,
    arena: ArenaReading,
    low_low: LowLow,
    run: Option<Running>,
}

/// A run being made in a lane.
struct Running {
    start: RunStart,
    trial: Trial,
    drive: Drive,
}

/// Evaluates the items `members` (one group) in one lane set, lanes refilled as
/// evaluations end.
fn run_group(
    group: Group,
    members: &[usize],
    items: &[(&Genome, Plan)],
    stop: Option<&AtomicBool>,
    results: &mut [Option<Result<Evaluation, EvolverError>>],
) {
    let mut nets = LaneNetworks::<LANES>::new(group.synapse, group.capacity, group.network);
    let mut queue = members.iter().copied();
    let mut lanes: [Option<Slot>; LANES] = std::array::from_fn(|_| None);
    for (l, lane) in lanes.iter_mut().enumerate() {
        *lane = next_slot(&mut queue, &mut nets, l, items, stop, results);
    }
    let mut inputs = [[0.0; INPUTS]; LANES];
    while lanes.iter().any(Option::is_some) {
        for (input, lane) in inputs.iter_mut().zip(&lanes) {
            *input = match lane.as_ref().and_then(|s| s.run.as_ref()) {
                Some(run) => run.trial.observation().sensors.network_inputs(),
                None => [0.0; INPUTS],
            };
        }
        let counts = nets.robot_step(&inputs);
        for (l, lane) in lanes.iter_mut().enumerate() {
            let Some(slot) = lane.as_mut() else { continue };
            let run = slot.run.as_mut().expect("a slot holds a run");
            let (left, right) = run.drive.wheels(counts[l].action, counts[l].output_spikes);
            run.trial.step(WheelSpeeds { left, right });
            let cut = match run.trial.is_done() {
                true => None,
                false => match slot.course.next_run().and_then(|o| o.stops(&run.trial)) {
                    None => continue,
                    bound => bound,
                },
            };
            let result = run_result(slot.run.take().expect("the run just stepped"));
            slot.course.push(RunMade { result, cut });
            if !start_run(slot, &mut nets, l) {
                let done = lane.take().expect("the slot just stepped");
                results[done.item] = Some(Ok(done.course.finish()));
                *lane = next_slot(&mut queue, &mut nets, l, items, stop, results);
            }
        }
    }
}

/// The next item of `queue` that starts, loaded into lane `l` (items refused by the stop
/// flag fail there); `None`, and the lane emptied, when there is none.
fn next_slot(
    queue: &mut impl Iterator<Item = usize>,
    nets: &mut LaneNetworks<LANES>,
    l: usize,
    items: &[(&Genome, Plan)],
    stop: Option<&AtomicBool>,
    results: &mut [Option<Result<Evaluation, EvolverError>>],
) -> Option<Slot> {
    for item in queue.by_ref() {
        if stop.is_some_and(|s| s.load(Ordering::SeqCst)) {
            results[item] = Some(Err(EvolverError::Stopped { what: "evaluation" }));
            continue;
        }
        let (genome, plan) = &items[item];
        nets.load(l, genome)
            .expect("a valid genome of the group's type and bucket");
        let mut slot = Slot {
            item,
            course: Course::new(plan),
            arena: plan.reading.arena,
            low_low: plan.reading.controller().low_low,
            run: None,
        };
        if start_run(&mut slot, nets, l) {
            return Some(slot);
        }
        results[item] = Some(Ok(slot.course.finish()));
    }
    nets.clear(l);
    None
}

/// Starts `slot`'s course's next run in lane `l` (its network reset for a fresh run, the
/// trial and the wheel mapping new); `false` if the course is complete.
fn start_run(slot: &mut Slot, nets: &mut LaneNetworks<LANES>, l: usize) -> bool {
    let Some(order) = slot.course.next_run() else {
        return false;
    };
    if order.network == NetworkStart::Fresh {
        nets.reset(l);
    }
    let trial = Trial::with_phases(order.start.task, order.start.seed, slot.arena, order.phases);
    slot.run = Some(Running {
        start: order.start.clone(),
        trial,
        drive: Drive::new(slot.low_low, WHEEL_SPEED_MAX),
    });
    true
}

/// The run's result, as the in-process runner reports it (`runner::run_trial_taking`).
fn run_result(run: Running) -> RunResult {
    let status = run.trial.status();
    RunResult {
        run: run.start.run,
        seed: run.start.seed,
        fitness: run.trial.fitness(),
        steps: status.step,
        reached_r1: status.reached_r1,
        reached_goal: status.reached_goal,
        steps_phase1: status.steps_phase1,
        steps_phase2: status.steps_phase2,
    }
}
