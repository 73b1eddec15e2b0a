//! `evolve --live`'s switching rule (the module's docs).

use super::*;

/// The switching rule: a run starts only while the best handed over is still the one
/// being played (run 0 too: a best handed over between the player's reading of the best
/// and the evaluation's first run start is played from that start), and a later run only
/// while the GA is not done; a stopped view stops at the next step too.
#[test]
fn a_new_best_or_the_end_stops_the_evaluation_at_its_next_run_start() {
    let channels = HashMap::new();
    let shared = Shared::default();
    shared.lock().version = 1;
    let switching = |version| Switching {
        inner: TrialMessages::new(
            LiveSink {
                channels: &channels,
                base: 0,
                pacer: Pacer::start(0, 1.0).unwrap(),
                last: 0,
            },
            snn_arena::ArenaReading::spec(),
        ),
        shared: &shared,
        version,
        runs: 0,
    };
    let start = |run| RunStart {
        task: Task::TMaze,
        experiment_seed: 1,
        individual: 0,
        run,
        seed: 40 + u64::from(run),
    };
    let result = |run| RunResult {
        run,
        seed: 40 + u64::from(run),
        fitness: 8000.0,
        steps: 0,
        reached_r1: false,
        reached_goal: false,
        steps_phase1: 0,
        steps_phase2: 0,
    };
    let trial = snn_arena::Trial::new(Task::TMaze, 40);
    let (obs, status) = (trial.observation(), trial.status());

    // the same best: every run starts
    let mut same = switching(1);
    for run in 0..3 {
        same.run_start(&start(run), obs, &status).unwrap();
        same.run_end(&result(run)).unwrap();
    }
    // a new best handed over during run 0: run 1 does not start, the next evaluation's
    // run 0 does
    let mut old = switching(1);
    old.run_start(&start(0), obs, &status).unwrap();
    old.run_end(&result(0)).unwrap();
    shared.lock().version = 2;
    let stopped = old.run_start(&start(1), obs, &status);
    assert!(matches!(stopped, Err(EvolverError::Stopped { .. })));
    switching(2).run_start(&start(0), obs, &status).unwrap();
    // a new best handed over after the player took the old one, before its run 0 started:
    // run 0 does not start either (the player's loop then takes the new best)
    shared.lock().version = 3;
    let late = switching(2).run_start(&start(0), obs, &status);
    assert!(matches!(late, Err(EvolverError::Stopped { .. })));
    shared.lock().version = 2;
    // the GA is done: the run under way ends, the next does not start
    let mut last = switching(2);
    last.run_start(&start(0), obs, &status).unwrap();
    shared.lock().ending = true;
    last.run_end(&result(0)).unwrap();
    let ended = last.run_start(&start(1), obs, &status);
    assert!(matches!(ended, Err(EvolverError::Stopped { .. })));
}
