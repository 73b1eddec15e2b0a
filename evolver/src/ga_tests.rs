//! Tests of the GA (MODEL.md §9).

use super::*;
use crate::evaluator::InProcess;
use crate::observer::RunResult;
use crate::reading::Reading;
use snn_network::genome::SiteRule;

fn individual(id: u64, fitness: f64) -> Individual {
    let genome = random_genome(
        SynapseType::Unipolar,
        SiteRule::NoIo,
        &mut experiment_rng(id),
    );
    let run = RunResult {
        run: 0,
        seed: 0,
        fitness,
        steps: 0,
        reached_r1: false,
        reached_goal: false,
        steps_phase1: 0,
        steps_phase2: 0,
    };
    Individual {
        id,
        born: 0,
        genome,
        evaluation: Evaluation {
            fitness,
            solved: false,
            runs: vec![run],
            cut_short: false,
        },
    }
}

/// §9: phototaxis weights are the fitness itself; a non-positive fitness gets the tiny
/// guard weight. T-maze weights are 8001 − fitness: 8000 → 1, 1500 → 6501, 700 → 7301.
#[test]
fn roulette_weights_per_task() {
    assert_eq!(roulette_weight(Task::Phototaxis, 11800.0), 11800.0);
    assert_eq!(roulette_weight(Task::Phototaxis, 322.5), 322.5);
    assert_eq!(roulette_weight(Task::Phototaxis, 0.0), MIN_ROULETTE_WEIGHT);
    assert_eq!(
        roulette_weight(Task::Phototaxis, -40.0),
        MIN_ROULETTE_WEIGHT
    );
    assert_eq!(roulette_weight(Task::TMaze, 8000.0), 1.0);
    assert_eq!(roulette_weight(Task::TMaze, 1500.0), 6501.0);
    assert_eq!(roulette_weight(Task::TMaze, 700.0), 7301.0);
}

/// §9: the wheel. Weights 100, 300, 600 (total 1000): u·1000 below 100 → 0, in [100, 400)
/// → 1, from 400 → 2.
#[test]
fn roulette_pick_walks_the_cumulative_weights() {
    let w = [100.0, 300.0, 600.0];
    assert_eq!(roulette_pick(&w, 0.0), Some(0));
    assert_eq!(roulette_pick(&w, 0.05), Some(0));
    assert_eq!(roulette_pick(&w, 0.1), Some(1));
    assert_eq!(roulette_pick(&w, 0.399), Some(1));
    assert_eq!(roulette_pick(&w, 0.4), Some(2));
    assert_eq!(roulette_pick(&w, 0.999_999), Some(2));
    assert_eq!(roulette_pick(&[], 0.5), None);
}

/// §9: T-maze fitnesses 8000, 4001, 1001 give weights 1, 4000, 7000 (total 11001): the
/// R1-less controller is picked only for u·11001 < 1, and the best for u·11001 ≥ 4001.
#[test]
fn tmaze_roulette_favours_few_steps() {
    let w: Vec<f64> = [8000.0, 4001.0, 1001.0]
        .iter()
        .map(|&f| roulette_weight(Task::TMaze, f))
        .collect();
    assert_eq!(w, vec![1.0, 4000.0, 7000.0]);
    assert_eq!(roulette_pick(&w, 0.5 / 11001.0), Some(0));
    assert_eq!(roulette_pick(&w, 2.0 / 11001.0), Some(1));
    assert_eq!(roulette_pick(&w, 4000.5 / 11001.0), Some(1));
    assert_eq!(roulette_pick(&w, 4001.5 / 11001.0), Some(2));
    // Picks follow the weights: over many draws the best is taken ~7000/11001 = 63.6 % of the time.
    let mut rng = experiment_rng(8);
    let n = 20_000;
    let best = (0..n)
        .filter(|_| roulette_pick(&w, rng.random::<f64>()) == Some(2))
        .count();
    assert!((best as f64 / n as f64 - 7000.0 / 11001.0).abs() < 0.01);
}

/// §9 T-maze selection under the reading `roulette`, on fitnesses 8000, 4001, 1001, 4001
/// (ids 0..4): `8001-f` weighs 1, 4000, 7000, 4000; `inverse` 1/8000, 1/4001, 1/1001,
/// 1/4001; `rank` 1, 2, 4, 3 (of the two 4001s the older, id 1, is the worse). Phototaxis
/// weighs the fitness itself under every rule.
#[test]
fn roulette_readings_weigh_the_tmaze_population() {
    use crate::reading::Roulette;
    use snn_arena::reading::Choice;
    let pop: Vec<Individual> = [8000.0, 4001.0, 1001.0, 4001.0]
        .iter()
        .enumerate()
        .map(|(k, &f)| individual(k as u64, f))
        .collect();
    let tmaze = |rule| roulette_weights(Task::TMaze, rule, &pop);
    assert_eq!(tmaze(Roulette::Base8001), vec![1.0, 4000.0, 7000.0, 4000.0]);
    let inverse = [1.0 / 8000.0, 1.0 / 4001.0, 1.0 / 1001.0, 1.0 / 4001.0];
    assert_eq!(tmaze(Roulette::Inverse), inverse);
    assert_eq!(tmaze(Roulette::Rank), vec![1.0, 2.0, 4.0, 3.0]);
    // The best's share of the wheel: 7000/15001 = 46.7 %, 61.5 %, 4/10.
    let share = |w: Vec<f64>| w[2] / w.iter().sum::<f64>();
    assert!((share(tmaze(Roulette::Base8001)) - 0.4666).abs() < 1e-3);
    assert!((share(tmaze(Roulette::Inverse)) - 0.6152).abs() < 1e-3);
    assert_eq!(share(tmaze(Roulette::Rank)), 0.4);
    for rule in Roulette::ALL {
        let photo: Vec<Individual> = [500.0, 300.0, 900.0]
            .iter()
            .enumerate()
            .map(|(k, &f)| individual(k as u64, f))
            .collect();
        assert_eq!(
            roulette_weights(Task::Phototaxis, *rule, &photo),
            vec![500.0, 300.0, 900.0]
        );
    }
}

/// The GA follows its config's `roulette`: a T-maze run under `rank` picks other parents
/// than MODEL.md's (the same seed, so the same generation 0), and a phototaxis run is the
/// same under every rule.
#[test]
fn the_ga_selects_by_its_readings_roulette() {
    let run = |task, reading: &str| {
        let config = GaConfig {
            population: 6,
            seed: 5,
            generations: 4,
            reading: reading.parse().unwrap(),
            ..GaConfig::new(task, SynapseType::Constant)
        };
        let mut ga = Ga::new(config, InProcess::new(Reading::spec())).unwrap();
        let first: Vec<f64> = ga
            .population()
            .iter()
            .map(|i| i.evaluation.fitness)
            .collect();
        while ga.generation() < 4 {
            ga.step().unwrap();
        }
        let genomes: Vec<Genome> = ga.population().iter().map(|i| i.genome.clone()).collect();
        (first, genomes)
    };
    let (spec0, spec_end) = run(Task::TMaze, "spec");
    let (rank0, rank_end) = run(Task::TMaze, "roulette=rank");
    assert_eq!(spec0, rank0, "generation 0 does not depend on the roulette");
    assert_ne!(spec_end, rank_end);
    let photo = run(Task::Phototaxis, "spec");
    for reading in ["roulette=inverse", "roulette=rank"] {
        assert_eq!(run(Task::Phototaxis, reading), photo, "{reading}");
    }
}

/// §9 replacement: delete the two worst, ties broken oldest (lowest id) first.
/// Phototaxis fitnesses by id 0..6: 500, 300, 300, 900, 300, 100 → delete id 5 (100) and,
/// of the three 300s, id 1. T-maze 8000, 1000, 8000, 8000, 2000 → delete ids 0 and 2.
#[test]
fn replacement_deletes_the_worst_oldest_first() {
    let pop: Vec<Individual> = [500.0, 300.0, 300.0, 900.0, 300.0, 100.0]
        .iter()
        .enumerate()
        .map(|(k, &f)| individual(k as u64, f))
        .collect();
    assert_eq!(worst(Task::Phototaxis, &pop, 2), vec![1, 5]);
    let pop: Vec<Individual> = [8000.0, 1000.0, 8000.0, 8000.0, 2000.0]
        .iter()
        .enumerate()
        .map(|(k, &f)| individual(k as u64, f))
        .collect();
    assert_eq!(worst(Task::TMaze, &pop, 2), vec![0, 2]);
    // Age is the id, not the position: a younger individual stored first is kept.
    let pop = vec![
        individual(9, 300.0),
        individual(4, 300.0),
        individual(7, 300.0),
    ];
    assert_eq!(worst(Task::Phototaxis, &pop, 2), vec![1, 2]);
}

/// §9: settings are checked.
#[test]
fn population_below_two_is_refused() {
    let config = GaConfig {
        population: 1,
        ..GaConfig::new(Task::TMaze, SynapseType::Bipolar)
    };
    assert!(matches!(
        Ga::new(config, InProcess::new(Reading::spec())),
        Err(EvolverError::Config {
            field: "population",
            ..
        })
    ));
    assert_eq!(
        GaConfig::new(Task::Phototaxis, SynapseType::Unipolar).generations,
        1000
    );
    assert_eq!(
        GaConfig::new(Task::TMaze, SynapseType::Unipolar).generations,
        500
    );
}

fn short_run(threads: usize) -> (Vec<String>, Vec<u64>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let config = GaConfig {
            population: 4,
            seed: 3,
            ..GaConfig::new(Task::TMaze, SynapseType::Unipolar)
        };
        let mut ga = Ga::new(config, InProcess::new(Reading::spec())).unwrap();
        let mut rows = vec![crate::generations_csv::row(&ga.stats())];
        for g in 1..=3 {
            let s = ga.step().unwrap();
            assert_eq!(s.generation, g);
            assert_eq!(ga.population().len(), 4);
            rows.push(crate::generations_csv::row(&s));
        }
        assert_eq!(ga.evaluations(), 4 + 3 * 2);
        (rows, ga.population().iter().map(|i| i.id).collect())
    })
}

/// §9, §10: the steady state keeps the population size, ids are unique and grow, and a
/// run depends on the seed only, not on the number of threads evaluating.
#[test]
fn ga_is_deterministic_across_thread_counts() {
    let (rows1, ids1) = short_run(1);
    let (rows2, ids2) = short_run(2);
    assert_eq!(rows1, rows2);
    assert_eq!(ids1, ids2);
    let mut sorted = ids1.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), 4);
    assert!(ids1.iter().all(|&id| id < 10));
}

/// §9 "gens to solve" under `gens-to-solve=from-first-r1`: a T-maze run whose population
/// first held an R1 controller at generation 10 and a solved one at 40 took 30; MODEL.md
/// counts 40 (from generation 0); phototaxis always counts from generation 0.
#[test]
fn gens_to_solve_can_count_from_the_first_r1_controller() {
    use crate::ga::gens_to_solve;
    use crate::reading::GensToSolve;
    let (solved, r1) = (Some(40), Some(10));
    assert_eq!(
        gens_to_solve(Task::TMaze, GensToSolve::FromGen0, solved, r1),
        Some(40)
    );
    assert_eq!(
        gens_to_solve(Task::TMaze, GensToSolve::FromFirstR1, solved, r1),
        Some(30)
    );
    assert_eq!(
        gens_to_solve(Task::TMaze, GensToSolve::FromFirstR1, None, r1),
        None
    );
    assert_eq!(
        gens_to_solve(Task::Phototaxis, GensToSolve::FromFirstR1, solved, None),
        Some(40)
    );
}

/// Every generation's population (ids, fitnesses, genomes) and statistics row of a run of
/// `generations`, with the cutoff on or off, and the robot steps and cut evaluations.
fn populations(config: &GaConfig, cutoff: bool) -> (Vec<Snapshot>, u64, u64) {
    let mut ga = Ga::new(config.clone(), InProcess::new(Reading::spec())).unwrap();
    ga.set_cutoff(cutoff);
    let snapshot = |ga: &Ga<InProcess>| {
        let members = ga.population().iter();
        let ids = members
            .map(|i| (i.id, i.evaluation.fitness.to_bits(), i.genome.clone()))
            .collect();
        (ids, crate::generations_csv::row(&ga.stats()))
    };
    let mut rows = vec![snapshot(&ga)];
    while ga.generation() < config.generations {
        ga.step().unwrap();
        rows.push(snapshot(&ga));
    }
    (rows, ga.robot_steps(), ga.cut_short())
}

/// A population (id, fitness bits, genome of each member) and its statistics row.
type Snapshot = (Vec<(u64, u64, Genome)>, String);

/// crate::cutoff: a run with children cut short at the population's worst fitness is the
/// run without, generation for generation (the same ids with the same fitnesses, the same
/// statistics), in fewer robot steps, in both tasks. Small populations, so that their
/// worst is soon good enough for children to be cut.
#[test]
fn the_cutoff_changes_no_generation() {
    for (task, synapse, seed, generations) in [
        (Task::Phototaxis, SynapseType::Constant, 3, 60),
        (Task::TMaze, SynapseType::Constant, 3, 60),
    ] {
        let config = GaConfig {
            population: 4,
            seed,
            generations,
            ..GaConfig::new(task, synapse)
        };
        let (full, full_steps, none_cut) = populations(&config, false);
        let (cut, cut_steps, cuts) = populations(&config, true);
        assert_eq!(none_cut, 0);
        assert_eq!(full, cut, "{task}");
        assert!(
            cuts >= 10 && cut_steps < full_steps,
            "{task}: {cuts} cut, steps {full_steps} → {cut_steps}"
        );
    }
}
