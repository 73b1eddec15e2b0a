//! Tests of the in-process run maker, through the evaluation seam (MODEL.md §6, §7, §10).

use super::*;
use crate::cutoff::Cutoff;
use crate::mutation::random_genome;
use crate::observer::{NullObserver, VecObserver};
use crate::reading::Reading;
use crate::seeds::experiment_rng;
use crate::seeds::trial_seed;
use snn_arena::Task;
use snn_network::genome::{SiteRule, SynapseType};

/// §10: an evaluation reruns bit for bit: same step records, same fitness bits.
#[test]
fn evaluation_reruns_bit_identically() {
    let genome = random_genome(
        SynapseType::Unipolar,
        SiteRule::NoIo,
        &mut experiment_rng(21),
    );
    let mut a = VecObserver::default();
    let mut b = VecObserver::default();
    let ea = evaluate_in_process(&genome, &Plan::new(Task::Phototaxis, 9, 3), &mut a).unwrap();
    let eb = evaluate_in_process(&genome, &Plan::new(Task::Phototaxis, 9, 3), &mut b).unwrap();
    assert_eq!(ea.fitness.to_bits(), eb.fitness.to_bits());
    assert_eq!(format!("{:?}", a.steps), format!("{:?}", b.steps));
    assert_eq!(a.ends, b.ends);
    // Another individual id means other trial seeds, so another start and run.
    let mut c = VecObserver::default();
    evaluate_in_process(&genome, &Plan::new(Task::Phototaxis, 9, 4), &mut c).unwrap();
    assert_ne!(a.steps[0].observation.pose, c.steps[0].observation.pose);
}

/// The recorder sees one start and one end per run, and one record per robot step with
/// consecutive indices, 64 ms per step, and the seeds of §10.
#[test]
fn recorder_sees_every_step_of_every_run() {
    let genome = random_genome(
        SynapseType::Bipolar,
        SiteRule::NoIo,
        &mut experiment_rng(22),
    );
    let mut rec = VecObserver::default();
    let eval = evaluate_in_process(&genome, &Plan::new(Task::TMaze, 5, 17), &mut rec).unwrap();
    assert_eq!(rec.starts.len(), eval.runs.len());
    assert_eq!(rec.ends, eval.runs);
    assert_eq!(rec.steps.len() as u64, eval.steps());
    for (k, start) in rec.starts.iter().enumerate() {
        assert_eq!(start.run, k as u32);
        assert_eq!(start.seed, trial_seed(5, 17, k as u32));
        let steps: Vec<&ObservedStep> = rec.steps.iter().filter(|s| s.run == start.run).collect();
        assert_eq!(steps.len() as u64, eval.runs[k].steps);
        for (i, s) in steps.iter().enumerate() {
            assert_eq!(s.step, i as u64);
            assert_eq!(s.sim_time_ns, (i as u64 + 1) * 64_000_000);
            assert_eq!(s.inputs, s.sensors.network_inputs());
            assert_eq!(s.status.step, i as u64 + 1);
        }
    }
    let last = rec.steps.last().unwrap();
    assert!(last.status.done);
}

/// §7: a T-maze first run that reaches R1 is followed by 5 retests, each with its own
/// derived seed and a fresh network (so each equals a run made with a brand-new network);
/// the fitness is their mean. A first run that misses R1 is the only run.
#[test]
fn tmaze_retests_follow_a_run_that_reached_r1() {
    let mut rng = experiment_rng(1);
    let (mut with_retests, mut without) = (0, 0);
    for individual in 0..40u64 {
        let genome = random_genome(SynapseType::Unipolar, SiteRule::NoIo, &mut rng);
        let eval = evaluate_in_process(
            &genome,
            &Plan::new(Task::TMaze, 1, individual),
            &mut crate::observer::NullObserver,
        )
        .unwrap();
        if !eval.runs[0].reached_r1 {
            assert_eq!(eval.runs.len(), 1);
            assert_eq!(eval.fitness, 8000.0);
            without += 1;
            continue;
        }
        with_retests += 1;
        assert_eq!(eval.runs.len(), 6);
        let sum: f64 = eval.runs.iter().map(|r| r.fitness).sum();
        assert_eq!(eval.fitness, sum / 6.0);
        assert_eq!(eval.solved, eval.runs.iter().all(|r| r.reached_goal));
        for (k, r) in eval.runs.iter().enumerate() {
            assert_eq!(r.run, k as u32);
            assert_eq!(r.seed, trial_seed(1, individual, k as u32));
            let start = RunStart {
                task: Task::TMaze,
                experiment_seed: 1,
                individual,
                run: k as u32,
                seed: r.seed,
            };
            let fresh = run_trial(
                &mut Controller::new(&genome, snn_network::action::LowLow::Forward),
                &start,
                ArenaReading::spec(),
                &mut crate::observer::NullObserver,
                |_| None,
            )
            .unwrap()
            .0;
            assert_eq!(&fresh, r);
        }
        if with_retests == 2 {
            break;
        }
    }
    assert!(
        with_retests >= 1 && without >= 1,
        "retests {with_retests}, single runs {without}"
    );
}

/// A constant network without connections: no output is ever high (an unconnected neuron
/// spikes every third step, 7 of 21), so every robot step is (low, low).
fn silent_genome() -> Genome {
    Genome::from_json(
        r#"{"version":1,"synapse":"constant","hidden":[{"excitatory":true}],
        "connections":[],"rates":{"mu":0,"tau":0,"omega":0,"psi":0}}"#,
        SiteRule::NoIo,
    )
    .unwrap()
}

/// The poses after every step of a phototaxis evaluation under `reading`.
fn poses(genome: &Genome, reading: &str) -> Vec<snn_arena::Pose> {
    let reading: Reading = reading.parse().unwrap();
    let mut rec = VecObserver::default();
    evaluate_in_process(
        genome,
        &Plan::new(Task::Phototaxis, 3, 0).under(&reading),
        &mut rec,
    )
    .unwrap();
    rec.steps.iter().map(|s| s.observation.pose).collect()
}

/// §4 (low, low) readings on a silent network: "forward" (MODEL.md) drives it straight
/// ahead; "stop" and "keep" (stopped before the first action) leave it where it started for
/// all 8000 steps; "left" and "right" turn it counter-clockwise / clockwise.
#[test]
fn low_low_readings_move_a_silent_network_as_they_say() {
    let genome = silent_genome();
    let forward = poses(&genome, "spec");
    let start = Trial::new(Task::Phototaxis, trial_seed(3, 0, 0))
        .observation()
        .pose;
    assert!(forward[0].y > start.y && forward[0].heading == start.heading);
    for still in ["lowlow=stop", "lowlow=keep"] {
        let p = poses(&genome, still);
        assert_eq!(p.len(), 8000, "{still}");
        assert!(p.iter().all(|q| *q == start), "{still}");
    }
    assert!(poses(&genome, "lowlow=left")[0].heading > start.heading);
    assert!(poses(&genome, "lowlow=right")[0].heading < start.heading);
}

/// §7 retests under `retests=kept-state`: run 0 is MODEL.md's; each retest goes on with the
/// network as the previous run left it (so equals runs made one after the other on one
/// network never reset), and differs from MODEL.md's fresh retests.
#[test]
fn kept_state_retests_continue_the_network() {
    let kept: Reading = "retests=kept-state".parse().unwrap();
    let mut rng = experiment_rng(1);
    for individual in 0..40u64 {
        let genome = random_genome(SynapseType::Unipolar, SiteRule::NoIo, &mut rng);
        let fresh = evaluate_in_process(
            &genome,
            &Plan::new(Task::TMaze, 1, individual),
            &mut NullObserver,
        )
        .unwrap();
        if fresh.runs.len() < 6 {
            continue;
        }
        let e = evaluate_in_process(
            &genome,
            &Plan::new(Task::TMaze, 1, individual).under(&kept),
            &mut NullObserver,
        )
        .unwrap();
        assert_eq!(e.runs[0], fresh.runs[0]);
        let mut controller = Controller::new(&genome, snn_network::action::LowLow::Forward);
        for (k, r) in e.runs.iter().enumerate() {
            let start = RunStart {
                task: Task::TMaze,
                experiment_seed: 1,
                individual,
                run: k as u32,
                seed: trial_seed(1, individual, k as u32),
            };
            assert_eq!(
                &run_trial(
                    &mut controller,
                    &start,
                    ArenaReading::spec(),
                    &mut NullObserver,
                    |_| None
                )
                .unwrap()
                .0,
                r
            );
        }
        assert_ne!(e.runs, fresh.runs);
        return;
    }
    panic!("no random network reached R1");
}

/// crate::cutoff: an evaluation either runs exactly as in full, or is cut short only when
/// its full fitness is strictly worse than the cutoff, with a bound no worse than that
/// fitness. Evolved T-maze controllers (they reach R1, so retests and both phases are cut
/// at) and random phototaxis ones, against cutoffs on both sides of their fitness.
#[test]
fn a_cut_evaluation_is_one_the_ga_deletes() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../results/runs");
    let genome = |run: &str| -> Genome {
        let text = std::fs::read_to_string(root.join(run).join("best_genome.json")).unwrap();
        serde_json::from_str(&text).unwrap()
    };
    let mut rng = experiment_rng(8);
    let mut cases: Vec<(Task, Genome, Vec<f64>)> =
        ["tmaze-constant-00", "tmaze-unipolar-00", "tmaze-bipolar-01"]
            .into_iter()
            .map(|run| {
                (
                    Task::TMaze,
                    genome(run),
                    vec![
                        700.0, 2000.0, 2947.0, 4271.0, 4400.0, 5000.0, 6500.0, 7999.0,
                    ],
                )
            })
            .collect();
    for _ in 0..4 {
        let g = random_genome(SynapseType::Constant, SiteRule::NoIo, &mut rng);
        cases.push((
            Task::Phototaxis,
            g,
            vec![300.0, 4500.0, 9000.0, 11_000.0, 12_400.0],
        ));
    }
    cases.push((
        Task::Phototaxis,
        genome("phototaxis-unipolar-00"),
        vec![9000.0, 11_805.0, 11_806.0, 12_000.0],
    ));
    let (mut cut, mut kept) = (0, 0);
    for (task, genome, cutoffs) in &cases {
        let full =
            evaluate_in_process(genome, &Plan::new(*task, 4, 17), &mut NullObserver).unwrap();
        for &worst in cutoffs {
            let cutoff = Cutoff::new(*task, worst);
            let spec = Reading::spec();
            let e = evaluate_in_process(
                genome,
                &Plan::new(*task, 4, 17)
                    .under(&spec)
                    .with_cutoff(Some(cutoff)),
                &mut NullObserver,
            );
            let e = e.unwrap();
            if e.cut_short {
                cut += 1;
                assert!(
                    cutoff.deletes(e.fitness) && cutoff.deletes(full.fitness),
                    "{task} {worst}: {} / {}",
                    e.fitness,
                    full.fitness
                );
                assert!(!cutoff.deletes(worst) && e.steps() < full.steps());
                let sign = if *task == Task::Phototaxis { 1.0 } else { -1.0 };
                assert!(
                    sign * full.fitness <= sign * e.fitness,
                    "{task} {worst}: bound {} for {}",
                    e.fitness,
                    full.fitness
                );
                assert_eq!(e.runs[..e.runs.len() - 1], full.runs[..e.runs.len() - 1]);
            } else {
                kept += 1;
                assert_eq!(e, full, "{task} {worst}");
            }
        }
    }
    assert!(cut >= 10 && kept >= 10, "{cut} cut, {kept} in full");
}

/// §7 and `trial --path`: the step that reaches R1 records where the move ended (in R1,
/// phase 1), while the trial's observation is already back at a start, in phase 2; every
/// other step's move ends at its observation. The CSV path row of that step holds the
/// arrival.
#[test]
fn the_step_that_reaches_r1_records_its_arrival() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../results/runs");
    let genome = |run: &str| -> Genome {
        let text = std::fs::read_to_string(root.join(run).join("best_genome.json")).unwrap();
        serde_json::from_str(&text).unwrap()
    };
    let (genome, plan, rec, eval) = ["tmaze-constant-00", "tmaze-unipolar-00", "tmaze-bipolar-01"]
        .into_iter()
        .flat_map(|run| (0..8).map(move |individual| (run, individual)))
        .find_map(|(run, individual)| {
            let genome = genome(run);
            let plan = Plan::new(Task::TMaze, 4, individual);
            let mut rec = VecObserver::default();
            let eval = evaluate_in_process(&genome, &plan, &mut rec).unwrap();
            eval.runs[0].reached_r1.then_some((genome, plan, rec, eval))
        })
        .expect("an evolved controller reaches R1");
    let arrivals: Vec<&ObservedStep> = rec.steps.iter().filter(|s| s.arrival.is_some()).collect();
    let reached = eval.runs.iter().filter(|r| r.reached_r1).count();
    assert!(reached >= 1);
    assert_eq!(
        arrivals.len(),
        reached,
        "one arrival per run that reached R1"
    );
    for s in &arrivals {
        let arrival = s.arrival.unwrap();
        assert_eq!((s.phase, s.observation.phase), (1, 2));
        assert!(
            snn_arena::task::in_r1(&arrival, &ArenaReading::spec()),
            "{arrival:?}"
        );
        assert!(!snn_arena::task::in_r1(
            &s.observation.pose,
            &ArenaReading::spec()
        ));
    }
    let mut csv = crate::observer::PathCsvWriter::new(Vec::new()).unwrap();
    evaluate_in_process(&genome, &plan, &mut csv).unwrap();
    let text = String::from_utf8(csv.finish().unwrap()).unwrap();
    let first = arrivals[0];
    let row = text
        .lines()
        .nth(1 + rec.steps.iter().position(|s| s == first).unwrap());
    let a = first.arrival.unwrap();
    let want = format!(
        "{},{},1,{},{},{},",
        first.step, first.run, a.x, a.y, a.heading
    );
    assert!(row.unwrap().starts_with(&want), "{row:?} / {want}");
}
