//! MODEL.md §6, §7: start zones, fitness functions, T-maze phases, determinism, and the
//! reference controller that calibrates v_max (§5).

use std::f64::consts::FRAC_PI_2;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use snn_arena::geometry::Arena;
use snn_arena::reading::{BumpRule, Choice};
use snn_arena::reference::ReferenceController;
use snn_arena::robot::{BODY_RADIUS, WHEEL_SPEED_LIMIT};
use snn_arena::task::{phototaxis_step_fitness, tmaze_fitness};
use snn_arena::{ArenaError, ArenaReading, Task, Trial, TrialPhases, WheelSpeeds};

/// The calibrated v_max (docs/model-notes/arena.md).
const V_MAX: f64 = 2.85;

/// §6/§7 start zones: heading North, body clear, inside the zone.
#[test]
fn starts_lie_in_their_zones() {
    for seed in 0..300 {
        let p = Trial::new(Task::Phototaxis, seed).observation().pose;
        assert!(p.x + p.y < -1.5 && p.heading == FRAC_PI_2);
        assert!(Arena::phototaxis().disc_clear(p.position(), BODY_RADIUS));
        let q = Trial::new(Task::TMaze, seed).observation().pose;
        assert!(
            q.x > -0.4 + BODY_RADIUS
                && q.x < 0.4 - BODY_RADIUS
                && q.y < -0.4
                && q.heading == FRAC_PI_2
        );
        assert!(q.y >= -1.0 + BODY_RADIUS);
    }
}

/// §6 step fitness: min(1000/(1.6 − (x+y)), 10000) − st, +2500 at the goal.
#[test]
fn phototaxis_step_fitness_hand_values() {
    assert_eq!(phototaxis_step_fitness(-1.6, 1, false), 1000.0 / 3.2 - 1.0); // 311.5
    assert!((phototaxis_step_fitness(1.0, 100, false) - (1000.0 / 0.6 - 100.0)).abs() < 1e-9); // 1566.67
    assert!((phototaxis_step_fitness(1.5, 690, false) - 9310.0).abs() < 1e-9); // gap 0.1: 1000/0.1
    assert_eq!(phototaxis_step_fitness(1.55, 690, false), 9310.0); // gap 0.05: the cap
    assert_eq!(phototaxis_step_fitness(1.6, 5, false), 9995.0); // gap 0: no division by 0
    assert_eq!(phototaxis_step_fitness(1.7, 700, true), 11800.0); // the paper's optimum
}

/// §7 run fitness: 8000 / 4000 + st₁ / st₁ + st₂.
#[test]
fn tmaze_fitness_hand_values() {
    assert_eq!(tmaze_fitness(None, None), 8000.0);
    assert_eq!(tmaze_fitness(Some(300), None), 4300.0);
    assert_eq!(tmaze_fitness(Some(300), Some(450)), 750.0);
}

#[test]
fn task_names_round_trip() {
    for t in [Task::Phototaxis, Task::TMaze] {
        assert_eq!(t.to_string().parse::<Task>(), Ok(t));
    }
    assert_eq!(
        "T-maze".parse::<Task>(),
        Err(ArenaError::UnknownTask {
            given: "T-maze".into()
        })
    );
}

/// §6: a robot that never moves runs 8000 steps; its best step is the first.
#[test]
fn phototaxis_times_out_after_8000_steps() {
    let mut t = Trial::new(Task::Phototaxis, 5);
    let p = t.observation().pose;
    assert_eq!(t.fitness(), 0.0);
    while !t.is_done() {
        t.step(WheelSpeeds::new(0.0, 0.0));
    }
    let s = t.status();
    assert_eq!((s.step, s.reached_goal), (8000, false));
    assert_eq!(s.fitness, 1000.0 / (1.6 - (p.x + p.y)) - 1.0);
    let before = *t.observation();
    assert_eq!(*t.step(WheelSpeeds::new(3.0, 3.0)), before); // done: nothing changes
}

/// §5/§6 calibration check: the reference pilot at v_max reaches the goal from 20 seeded
/// starts without a bump, and its fitness is 12500 − steps (the final step is the best).
#[test]
fn reference_pilot_reaches_the_goal_from_20_starts() {
    for seed in 100..120 {
        let mut t = Trial::new(Task::Phototaxis, seed);
        let mut pilot = ReferenceController::new(Task::Phototaxis, V_MAX);
        while !t.is_done() {
            let o = *t.observation();
            let o = t.step(pilot.wheels(&o.pose, o.phase));
            assert!(
                !o.sensors.bump_left && !o.sensors.bump_right,
                "seed {seed} bumped"
            );
        }
        let s = t.status();
        assert!(s.reached_goal, "seed {seed}");
        assert!(
            s.step > 500 && s.step < 900,
            "seed {seed}: {} steps",
            s.step
        );
        assert_eq!(s.fitness, 12500.0 - s.step as f64);
    }
}

/// §7 phases: R1 → repositioned at a new start heading North, phase 2, fitness 4000 + st₁
/// while in phase 2, st₁ + st₂ once R2 is reached.
#[test]
fn tmaze_phase_switch_repositions_and_scores() {
    let mut t = Trial::new(Task::TMaze, 11);
    let mut pilot = ReferenceController::new(Task::TMaze, V_MAX);
    assert_eq!(t.fitness(), 8000.0);
    while t.observation().phase == 1 {
        let o = *t.observation();
        t.step(pilot.wheels(&o.pose, o.phase));
    }
    let s = t.status();
    let p = t.observation().pose;
    assert!(s.reached_r1 && !s.done && s.steps_phase2 == 0);
    assert!(p.x.abs() < 0.4 && p.y < -0.4 && p.heading == FRAC_PI_2);
    assert_eq!(t.fitness(), 4000.0 + s.steps_phase1 as f64);
    while !t.is_done() {
        let o = *t.observation();
        t.step(pilot.wheels(&o.pose, o.phase));
    }
    let e = t.status();
    assert!(e.reached_goal && e.steps_phase1 == s.steps_phase1);
    assert_eq!(e.fitness, (e.steps_phase1 + e.steps_phase2) as f64);
    assert_eq!(e.step, e.steps_phase1 + e.steps_phase2);
}

/// §7 timeouts: never reaching R1 ends after 4000 steps at 8000; reaching R1 then
/// stopping ends 4000 steps later at 4000 + st₁.
#[test]
fn tmaze_phase_timeouts() {
    let mut t = Trial::new(Task::TMaze, 2);
    while !t.is_done() {
        t.step(WheelSpeeds::new(0.0, 0.0));
    }
    assert_eq!((t.status().step, t.fitness()), (4000, 8000.0));
    let mut t = Trial::new(Task::TMaze, 3);
    let mut pilot = ReferenceController::new(Task::TMaze, V_MAX);
    while t.observation().phase == 1 {
        let o = *t.observation();
        t.step(pilot.wheels(&o.pose, o.phase));
    }
    let st1 = t.status().steps_phase1;
    while !t.is_done() {
        t.step(WheelSpeeds::new(0.0, 0.0));
    }
    assert_eq!(
        (t.status().steps_phase2, t.fitness()),
        (4000, 4000.0 + st1 as f64)
    );
}

/// `retests=per-phase`'s runs: a phase-1 run ends on entering R1 where a whole run switches
/// (same steps, 4000 + st₁, the robot not moved); a phase-2 run starts in phase 2 at the
/// run's first start draw (the same pose a whole run starts from) and scores st₂ alone; the
/// pilot's phase-2 route from that start is the whole run's phase 2 from its own start.
#[test]
fn phase_runs_split_a_whole_run_at_r1() {
    let drive = |t: &mut Trial| {
        let mut pilot = ReferenceController::new(Task::TMaze, V_MAX);
        while !t.is_done() {
            let o = *t.observation();
            t.step(pilot.wheels(&o.pose, o.phase));
        }
    };
    let mut whole = Trial::new(Task::TMaze, 11);
    let mut p1 = Trial::with_phases(
        Task::TMaze,
        11,
        ArenaReading::spec(),
        TrialPhases::Phase1Only,
    );
    let mut p2 = Trial::with_phases(
        Task::TMaze,
        11,
        ArenaReading::spec(),
        TrialPhases::Phase2Only,
    );
    assert_eq!(p2.observation().pose, whole.observation().pose);
    assert_eq!((p1.observation().phase, p2.observation().phase), (1, 2));
    assert_eq!((p1.fitness(), p2.fitness()), (8000.0, 4000.0));
    drive(&mut whole);
    drive(&mut p1);
    drive(&mut p2);
    let (w, s1, s2) = (whole.status(), p1.status(), p2.status());
    assert!(s1.done && s1.reached_r1 && !s1.reached_goal && s1.steps_phase2 == 0);
    assert_eq!(s1.steps_phase1, w.steps_phase1);
    assert_eq!(s1.fitness, 4000.0 + w.steps_phase1 as f64);
    assert!(p1.observation().pose.x < -0.8, "not moved back to a start");
    assert!(s2.reached_goal && !s2.reached_r1 && s2.steps_phase1 == 0);
    assert_eq!(s2.fitness, s2.steps_phase2 as f64);
    assert_eq!(s2.step, s2.steps_phase2);
    assert_eq!(p2.phases(), TrialPhases::Phase2Only);
    assert!(!TrialPhases::Phase1Only.fits(Task::Phototaxis));
    for p in TrialPhases::ALL {
        assert_eq!(TrialPhases::from_name(p.name()), Ok(p));
    }
    assert_eq!(TrialPhases::from_name(""), Ok(TrialPhases::Whole));
    assert!(TrialPhases::from_name("both")
        .unwrap_err()
        .contains("phase1"));
}

/// Runs a trial with commands from their own seeded RNG and records every f64 as bits.
fn trajectory(task: Task, seed: u64) -> Vec<u64> {
    let mut cmd = ChaCha8Rng::seed_from_u64(99);
    let mut t = Trial::new(task, seed);
    let mut bits = Vec::new();
    for _ in 0..1500 {
        let w = WheelSpeeds::new(cmd.random_range(0.0..3.0), cmd.random_range(0.0..3.0));
        let o = t.step(w);
        bits.extend(
            [
                o.pose.x,
                o.pose.y,
                o.pose.heading,
                o.velocity.0,
                o.velocity.1,
            ]
            .map(f64::to_bits),
        );
        bits.extend(o.sensors.network_inputs().map(f64::to_bits));
        bits.push(u64::from(o.sensors.bump_left) << 1 | u64::from(o.sensors.bump_right));
    }
    bits.push(t.fitness().to_bits());
    bits
}

/// §10 determinism: the same seed gives the same trajectory bit for bit; another differs.
#[test]
fn same_seed_same_trajectory_bit_for_bit() {
    for task in [Task::Phototaxis, Task::TMaze] {
        assert_eq!(trajectory(task, 77), trajectory(task, 77));
        assert_ne!(trajectory(task, 77), trajectory(task, 78));
    }
}

/// What drives a trial in `bounds_along`: a pilot at a speed, or seeded random wheels.
enum Driver {
    Pilot(ReferenceController),
    Random(Box<ChaCha8Rng>),
}

impl Driver {
    fn wheels(&mut self, trial: &Trial) -> WheelSpeeds {
        let o = trial.observation();
        match self {
            Driver::Pilot(pilot) => pilot.wheels(&o.pose, o.phase),
            Driver::Random(rng) => {
                WheelSpeeds::new(rng.random_range(-7.0..7.0), rng.random_range(-2.0..7.0))
            }
        }
    }
}

/// The trial's `fitness_bound` before every step and after the last, and its fitness.
fn bounds_along(
    task: Task,
    seed: u64,
    reading: ArenaReading,
    mut driver: Driver,
) -> (Vec<f64>, f64) {
    let mut trial = Trial::with_reading(task, seed, reading);
    let mut bounds = vec![trial.fitness_bound()];
    while !trial.is_done() {
        let wheels = driver.wheels(&trial);
        trial.step(wheels);
        bounds.push(trial.fitness_bound());
    }
    (bounds, trial.fitness())
}

/// `Trial::fitness_bound` is never passed: the run's fitness at its end is no better than
/// the bound at any step before it (phototaxis ≤, T-maze ≥), the bound only tightens, and
/// it ends at the fitness. Driven by the reference pilot at the top wheel speed (the fastest
/// way to the goal, so the tightest case), at v_max, and by random wheels, under every bump
/// rule (`reverse-at-once` moves 10 cm in one step). The bound is also near the fitness
/// for the top-speed pilot: no more than 120 steps short of its run from the first step.
#[test]
fn the_fitness_bound_is_never_passed() {
    let mut cases = 0;
    for bump in BumpRule::ALL {
        let reading = ArenaReading {
            bump: *bump,
            ..ArenaReading::spec()
        };
        for task in [Task::Phototaxis, Task::TMaze] {
            for seed in 0..6 {
                for (d, driver) in [
                    Driver::Pilot(ReferenceController::new(task, WHEEL_SPEED_LIMIT)),
                    Driver::Pilot(ReferenceController::new(task, V_MAX)),
                    Driver::Random(Box::new(ChaCha8Rng::seed_from_u64(seed))),
                ]
                .into_iter()
                .enumerate()
                {
                    let (bounds, fitness) = bounds_along(task, seed, reading, driver);
                    let sign = if task == Task::Phototaxis { 1.0 } else { -1.0 };
                    for (st, pair) in bounds.windows(2).enumerate() {
                        assert!(
                            sign * pair[1] <= sign * pair[0],
                            "{task} {seed} {d} st {st}: {pair:?}"
                        );
                    }
                    for (st, b) in bounds.iter().enumerate() {
                        assert!(
                            sign * fitness <= sign * b,
                            "{task} {seed} {d} {bump:?} st {st}: {fitness} past {b}"
                        );
                    }
                    assert_eq!(bounds.last(), Some(&fitness));
                    if d == 0 && *bump == BumpRule::Reverse {
                        let slack = sign * (bounds[0] - fitness);
                        let limit = if task == Task::Phototaxis {
                            120.0
                        } else {
                            4000.0
                        };
                        assert!(
                            slack <= limit,
                            "{task} {seed}: the first bound {} for {fitness}",
                            bounds[0]
                        );
                    }
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 3 * 2 * 6 * 3);
}
