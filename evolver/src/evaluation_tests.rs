//! Tests of the evaluation seam (MODEL.md §6, §7, §10): combining runs, and the retry
//! policy with a maker whose failures are scripted (the graph's real failures, a killed
//! controller, are `tests/tests/evolve_graph.rs`'s).

use super::*;
use crate::reading::SolvedRule;

/// MODEL.md's rules with "solved" read by `solved`.
fn rules(solved: SolvedRule) -> EvaluationReading {
    EvaluationReading {
        solved,
        ..EvaluationReading::default()
    }
}

/// A run result with these outcomes (zero steps and seed).
fn run(run: u32, fitness: f64, reached_r1: bool, reached_goal: bool) -> RunResult {
    RunResult {
        run,
        seed: 0,
        fitness,
        steps: 0,
        reached_r1,
        reached_goal,
        steps_phase1: 0,
        steps_phase2: 0,
    }
}

/// Six T-maze runs, two of which miss R2 (fitness 17 600 in all).
fn mixed_runs() -> [RunResult; 6] {
    [
        run(0, 1500.0, true, true),
        run(1, 1200.0, true, true),
        run(2, 8000.0, false, false),
        run(3, 4600.0, true, false),
        run(4, 1000.0, true, true),
        run(5, 1300.0, true, true),
    ]
}

/// §7: the controller fitness is the mean of its 6 run fitnesses, and it is solved only if
/// all 6 reach R2. (1500 + 1200 + 8000 + 4600 + 1000 + 1300) / 6 = 17600 / 6 = 2933.33…
#[test]
fn tmaze_fitness_is_the_mean_of_the_six_runs() {
    let runs = mixed_runs();
    let (fitness, solved) = combine_runs(Task::TMaze, &runs, &EvaluationReading::default());
    assert_eq!(fitness, 17600.0 / 6.0);
    assert!((fitness - 2_933.333_333_333_333).abs() < 1e-9);
    assert!(!solved);
    // All six reach R2: (1500 + 1200 + 900 + 1100 + 1000 + 1300) / 6 = 7000 / 6.
    let all: Vec<RunResult> = [1500.0, 1200.0, 900.0, 1100.0, 1000.0, 1300.0]
        .iter()
        .enumerate()
        .map(|(k, &f)| run(k as u32, f, true, true))
        .collect();
    assert_eq!(
        combine_runs(Task::TMaze, &all, &EvaluationReading::default()),
        (7000.0 / 6.0, true)
    );
    // R1 never reached: one run of 8000, not solved.
    assert_eq!(
        combine_runs(
            Task::TMaze,
            &[run(0, 8000.0, false, false)],
            &EvaluationReading::default()
        ),
        (8000.0, false)
    );
    // Fewer than 6 runs is never solved.
    assert!(!combine_runs(Task::TMaze, &all[..5], &EvaluationReading::default()).1);
}

/// §6: phototaxis has one run; its fitness is the run fitness, solved = goal reached.
#[test]
fn phototaxis_fitness_is_the_run_fitness() {
    assert_eq!(
        combine_runs(
            Task::Phototaxis,
            &[run(0, 11800.0, false, true)],
            &EvaluationReading::default()
        ),
        (11800.0, true)
    );
    assert_eq!(
        combine_runs(
            Task::Phototaxis,
            &[run(0, 322.5, false, false)],
            &EvaluationReading::default()
        ),
        (322.5, false)
    );
    assert_eq!(
        combine_runs(Task::Phototaxis, &[], &EvaluationReading::default()),
        (0.0, false)
    );
}

/// §7/§9 "solved" under `solved=first-run`: the first run reaching R2 is enough; MODEL.md
/// wants all 6.
#[test]
fn first_run_solved_needs_only_the_evaluated_run() {
    let runs = mixed_runs();
    assert!(!combine_runs(Task::TMaze, &runs, &rules(SolvedRule::AllRuns)).1);
    assert!(combine_runs(Task::TMaze, &runs, &rules(SolvedRule::FirstRun)).1);
    let missed = [run(0, 4600.0, true, false)];
    assert!(!combine_runs(Task::TMaze, &missed, &rules(SolvedRule::FirstRun)).1);
}

/// A maker whose runs are scripted: run `k` reaches R1 (so a T-maze evaluation has its
/// retests), and the first `failures` attempts of run `fail_run` fail, retryable or not.
struct Scripted {
    fail_run: u32,
    failures: u32,
    retryable: bool,
    attempts: u32,
    /// (run, network start) of every attempt, in order.
    made: Vec<(u32, NetworkStart)>,
    /// The phases of every attempt, in order.
    phases: Vec<RunPhases>,
    /// A run that reaches neither zone (`u32::MAX`: none).
    misses: u32,
    recovered: u32,
    restarted: u32,
}

impl Scripted {
    fn new(fail_run: u32, failures: u32, retryable: bool) -> Scripted {
        Scripted {
            fail_run,
            failures,
            retryable,
            attempts: 3,
            made: Vec::new(),
            phases: Vec::new(),
            misses: u32::MAX,
            recovered: 0,
            restarted: 0,
        }
    }
}

impl RunMaker for Scripted {
    fn make(&mut self, order: &RunOrder<'_>) -> Result<RunMade, RunFailure> {
        let run = order.start.run;
        self.made.push((run, order.network));
        self.phases.push(order.phases);
        if run == self.fail_run && self.failures > 0 {
            self.failures -= 1;
            return Err(RunFailure {
                error: EvolverError::Stopped {
                    what: "a scripted run",
                },
                retryable: self.retryable,
            });
        }
        let reaches = run != self.misses;
        Ok(self::run(run, 100.0 + run as f64, reaches, reaches).into())
    }
    fn attempts(&self) -> u32 {
        self.attempts
    }
    fn recover(&mut self, _: &EvolverError, _: &RunOrder<'_>) -> Result<(), EvolverError> {
        self.recovered += 1;
        Ok(())
    }
    fn restart(&mut self, _: EvolverError) -> Result<(), EvolverError> {
        self.restarted += 1;
        Ok(())
    }
}

/// The seam's schedule: run 0 and, after R1, the five retests, each with its §10 seed; a
/// retest starts fresh (MODEL.md) or carried (`retests=kept-state`).
#[test]
fn the_schedule_is_run_0_then_five_retests() {
    let plan = Plan::new(Task::TMaze, 3, 7);
    let mut maker = Scripted::new(u32::MAX, 0, true);
    let e = evaluate(&plan, &mut maker).unwrap();
    assert_eq!(e.runs.len(), 6);
    assert!(e.solved);
    assert!(
        e.runs.iter().all(|r| r.seed == 0),
        "the scripted runs carry no seed"
    );
    let fresh: Vec<_> = (0..6).map(|k| (k, NetworkStart::Fresh)).collect();
    assert_eq!(maker.made, fresh);
    let kept = plan.under(&"retests=kept-state".parse().unwrap());
    let mut maker = Scripted::new(u32::MAX, 0, true);
    evaluate(&kept, &mut maker).unwrap();
    assert_eq!(maker.made[0], (0, NetworkStart::Fresh));
    assert!(maker.made[1..].iter().all(|m| m.1 == NetworkStart::Carried));
    let course = Course::new(&plan);
    let order = course.next_run().unwrap();
    assert_eq!(order.start.seed, crate::seeds::trial_seed(3, 7, 0));
    assert!(!order.has_cutoff());
}

/// The retry policy: a retryable failure is made again after `recover`, up to the maker's
/// attempts; a fatal one ends the evaluation at once; a failed run from a carried network
/// state makes the whole evaluation again from run 0.
#[test]
fn failed_runs_are_made_again_as_the_policy_says() {
    let plan = Plan::new(Task::TMaze, 3, 7);
    let mut twice = Scripted::new(2, 2, true);
    let e = evaluate(&plan, &mut twice).unwrap();
    assert_eq!((e.runs.len(), twice.recovered, twice.made.len()), (6, 2, 8));
    let mut thrice = Scripted::new(2, 3, true);
    assert!(evaluate(&plan, &mut thrice).is_err());
    assert_eq!(thrice.recovered, 2, "3 attempts, then the evaluation fails");
    let mut fatal = Scripted::new(1, 1, false);
    assert!(evaluate(&plan, &mut fatal).is_err());
    assert_eq!((fatal.recovered, fatal.made.len()), (0, 2));
    let kept = plan.under(&"retests=kept-state".parse().unwrap());
    let mut carried = Scripted::new(3, 1, true);
    let e = evaluate(&kept, &mut carried).unwrap();
    assert_eq!(
        (e.runs.len(), carried.restarted, carried.recovered),
        (6, 1, 0)
    );
    assert_eq!(carried.made.len(), 4 + 6, "runs 0..=3, then all six again");
    let mut lost = Scripted::new(3, 10, true);
    assert!(evaluate(&kept, &mut lost).is_err());
    assert_eq!(lost.restarted, 2, "the evaluation is made 3 times in all");
}

/// `retests=per-phase`: run 0 (fresh) and five retests take phase 1, run 6 and, as it
/// reached R2, five retests take phase 2, every run after run 0 from the carried network;
/// no cutoff is handed out (its bound is the whole runs' mean). Run 6 missing R2 ends the
/// evaluation after it; run 0 missing R1 ends it at once.
#[test]
fn per_phase_retests_each_phase_from_the_carried_network() {
    use RunPhases::{Phase1Only, Phase2Only};
    let plan = Plan::new(Task::TMaze, 3, 7).under(&"retests=per-phase".parse().unwrap());
    let mut maker = Scripted::new(u32::MAX, 0, true);
    let e = evaluate(&plan, &mut maker).unwrap();
    assert_eq!(e.runs.len(), 12);
    assert!(e.solved);
    let runs: Vec<u32> = maker.made.iter().map(|m| m.0).collect();
    assert_eq!(runs, (0..12).collect::<Vec<_>>());
    assert_eq!(maker.made[0].1, NetworkStart::Fresh);
    assert!(maker.made[1..].iter().all(|m| m.1 == NetworkStart::Carried));
    assert_eq!(maker.phases[..6], [Phase1Only; 6]);
    assert_eq!(maker.phases[6..], [Phase2Only; 6]);
    let mut no_r2 = Scripted::new(u32::MAX, 0, true);
    no_r2.misses = 6;
    let e = evaluate(&plan, &mut no_r2).unwrap();
    assert_eq!((e.runs.len(), e.solved), (7, false));
    let mut no_r1 = Scripted::new(u32::MAX, 0, true);
    no_r1.misses = 0;
    assert_eq!(evaluate(&plan, &mut no_r1).unwrap().runs.len(), 1);
    let cut = plan.with_cutoff(Some(crate::cutoff::Cutoff::new(Task::TMaze, 10.0)));
    assert!(!Course::new(&cut).next_run().unwrap().has_cutoff());
    let spec_cut = Plan::new(Task::TMaze, 3, 7).with_cutoff(cut.cutoff);
    assert!(Course::new(&spec_cut).next_run().unwrap().has_cutoff());
}

/// MODEL.md's rules with the T-maze fitness read by `fitness` and the retests by `retests`.
fn fitness_rules(retests: RetestState, fitness: TMazeFitness) -> EvaluationReading {
    EvaluationReading {
        retests,
        tmaze_fitness: fitness,
        ..EvaluationReading::default()
    }
}

/// `tmaze-fitness` over whole runs, on `mixed_runs` (run 2 misses R1): mean 17600 / 6; run0
/// run 0's 1500; worst the largest, 8000; gate 8000, as a retest missed R1. With every run
/// at R1 (run 2 at 4600 instead) the gate is the mean, 14200 / 6.
#[test]
fn tmaze_fitness_rules_over_whole_runs() {
    let runs = mixed_runs();
    let fitness = |rule| combine_runs(Task::TMaze, &runs, &fitness_rules(RetestState::Fresh, rule));
    assert_eq!(fitness(TMazeFitness::Mean), (17600.0 / 6.0, false));
    assert_eq!(fitness(TMazeFitness::Run0), (1500.0, false));
    assert_eq!(fitness(TMazeFitness::Worst), (8000.0, false));
    assert_eq!(fitness(TMazeFitness::Gate), (8000.0, false));
    let mut all_r1 = mixed_runs();
    all_r1[2] = run(2, 4600.0, true, false);
    let gate = fitness_rules(RetestState::KeptState, TMazeFitness::Gate);
    assert_eq!(
        combine_runs(Task::TMaze, &all_r1, &gate),
        (14200.0 / 6.0, false)
    );
}

/// `tmaze-fitness` under `retests=per-phase`: each phase's terms (phase 1: fitness − 4000,
/// st₁ or 4000; phase 2: st₂ or 4000) aggregated, then added. Phase-1 runs at 4100, 4200,
/// 4150 ×4 (st₁ 100, 200, 150 ×4) and phase-2 runs at 300, 4000 (missed R2), 300 ×4:
/// mean 900 / 6 + 5500 / 6; run0 100 + 300; worst 200 + 4000; gate the mean. A retest that
/// misses R1 (8000) fails the gate: 8000. Without phase 2 (run 6 never made) the phase-2
/// part is 4000.
#[test]
fn tmaze_fitness_rules_per_phase() {
    let phase1 = [4100.0, 4200.0, 4150.0, 4150.0, 4150.0, 4150.0];
    let phase2 = [300.0, 4000.0, 300.0, 300.0, 300.0, 300.0];
    let mut runs: Vec<RunResult> = phase1
        .iter()
        .enumerate()
        .map(|(k, &f)| run(k as u32, f, true, false))
        .collect();
    runs.extend(
        phase2
            .iter()
            .enumerate()
            .map(|(k, &f)| run(6 + k as u32, f, false, f < 4000.0)),
    );
    let per_phase = |rule| fitness_rules(RetestState::PerPhase, rule);
    let fitness = |runs: &[RunResult], rule| combine_runs(Task::TMaze, runs, &per_phase(rule));
    let mean = 900.0 / 6.0 + 5500.0 / 6.0;
    assert_eq!(fitness(&runs, TMazeFitness::Mean), (mean, false));
    assert_eq!(fitness(&runs, TMazeFitness::Gate), (mean, false));
    assert_eq!(fitness(&runs, TMazeFitness::Run0).0, 400.0);
    assert_eq!(fitness(&runs, TMazeFitness::Worst).0, 4200.0);
    assert_eq!(
        fitness(&runs[..6], TMazeFitness::Mean).0,
        900.0 / 6.0 + 4000.0
    );
    assert_eq!(fitness(&runs[..1], TMazeFitness::Mean).0, 4100.0);
    let mut failed = runs.clone();
    failed[3] = run(3, 8000.0, false, false);
    assert_eq!(fitness(&failed, TMazeFitness::Gate), (8000.0, false));
    assert_eq!(
        fitness(&failed, TMazeFitness::Mean).0,
        4750.0 / 6.0 + 5500.0 / 6.0
    );
    // Solved: all 12 at their zones; under `solved=first-run`, run 6 at R2.
    let mut all = runs.clone();
    all[7] = run(7, 300.0, false, true);
    assert!(fitness(&all, TMazeFitness::Mean).1);
    assert!(!fitness(&all[..11], TMazeFitness::Mean).1);
    let first = EvaluationReading {
        solved: SolvedRule::FirstRun,
        ..per_phase(TMazeFitness::Mean)
    };
    assert!(combine_runs(Task::TMaze, &runs, &first).1);
    assert!(!combine_runs(Task::TMaze, &runs[..6], &first).1);
}

/// Under a device model each evaluated network draws its own devices: the seed is the
/// evaluation's (experiment seed, individual, the study's `device-seed`), so two
/// individuals, two experiments or two study seeds differ; with every model off the
/// reading is the plan's unchanged (every text and result as before).
#[test]
fn each_evaluation_draws_its_own_devices() {
    let spec = Plan::new(Task::TMaze, 5, 9);
    assert_eq!(spec.reading_with_devices(), spec.reading);
    let seed_only: Reading = "device-seed=3".parse().unwrap();
    let off = spec.under(&seed_only);
    assert_eq!(off.reading_with_devices(), seed_only);
    let faults: Reading = "stuck-hrs=0.1".parse().unwrap();
    let drawn = |e, i, study: u64| {
        let mut reading = faults;
        reading.network.device.seed = study;
        let r = Plan::new(Task::TMaze, e, i)
            .under(&reading)
            .reading_with_devices();
        assert_eq!(r.network.device.stuck_hrs, faults.network.device.stuck_hrs);
        r.network.device.seed
    };
    assert_eq!(drawn(5, 9, 0), device_seed(5, 9, 0));
    assert_eq!(drawn(5, 9, 0), drawn(5, 9, 0));
    assert_ne!(drawn(5, 9, 0), drawn(5, 10, 0));
    assert_ne!(drawn(5, 9, 0), drawn(6, 9, 0));
    assert_ne!(drawn(5, 9, 0), drawn(5, 9, 1));
}
