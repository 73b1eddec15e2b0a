//! Tests of the report's numbers (MODEL.md §9: mean (sd) over repeats, two-tailed t-tests at
//! p < 0.05), with hand-worked values.

use super::*;
use crate::paper::{paper_value, Relation};

fn stats(generation: u64, best: f64, psi: f64) -> GenerationStats {
    GenerationStats {
        generation,
        best,
        mean: best / 2.0,
        nodes_mean: 17.0,
        connectivity_mean: 50.0,
        mu_mean: 0.1,
        tau_mean: 0.02,
        omega_mean: 0.3,
        psi_mean: psi,
        solved: 0,
        first_solved: None,
    }
}

pub(crate) fn run(
    task: Task,
    synapse: SynapseType,
    repeat: u32,
    first_solved: Option<u64>,
    best: f64,
) -> RunData {
    let curve = vec![stats(0, best - 10.0, 0.1), stats(1, best, 0.1)];
    RunData {
        task,
        synapse,
        repeat,
        seed: 0,
        first_solved,
        final_stats: curve[1].clone(),
        curve,
        best_id: 0,
        robot_steps: Some(100),
        wall_seconds: Some(1.0),
    }
}

/// Sample sd uses n − 1: {2, 4, 4, 4, 5, 5, 7, 9} has mean 5, Σ(x−m)² = 32, sd = √(32/7).
#[test]
fn sample_mean_sd_and_standard_error() {
    let s = Sample::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
    assert_eq!(s.n, 8);
    assert_eq!(s.mean, 5.0);
    assert!((s.sd - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
    assert!((s.se() - s.sd / 8f64.sqrt()).abs() < 1e-15);
    assert_eq!(Sample::of(&[]).n, 0);
    assert_eq!(Sample::of(&[3.0]).sd, 0.0);
}

/// §9: "gens to solve" is averaged over the repeats that solved; the others are counted.
#[test]
fn gens_to_solve_uses_solved_repeats_only() {
    let runs = vec![
        run(Task::TMaze, SynapseType::Unipolar, 0, Some(4), 3000.0),
        run(Task::TMaze, SynapseType::Unipolar, 1, None, 3000.0),
        run(Task::TMaze, SynapseType::Unipolar, 2, Some(8), 3000.0),
    ];
    assert_eq!(
        values(
            &runs,
            Task::TMaze,
            SynapseType::Unipolar,
            Metric::GensToSolve
        ),
        [4.0, 8.0]
    );
    assert_eq!(counts(&runs, Task::TMaze, SynapseType::Unipolar), (3, 1));
}

/// Markers: unipolar gens {0, 1, 0, 1} vs bipolar {10, 11, 10, 11}: t = −10/√(1/3 · 1/2) hugely
/// significant, so unipolar's cell carries † and bipolar's none; the paper's row is beside it.
#[test]
fn table_marks_significantly_better_cells_and_shows_the_paper() {
    let mut runs = Vec::new();
    for (k, g) in [0u64, 1, 0, 1].into_iter().enumerate() {
        runs.push(run(
            Task::Phototaxis,
            SynapseType::Unipolar,
            k as u32,
            Some(g),
            11000.0 + k as f64,
        ));
        runs.push(run(
            Task::Phototaxis,
            SynapseType::Bipolar,
            k as u32,
            Some(g + 10),
            11000.0 + k as f64,
        ));
    }
    let synapses = [SynapseType::Unipolar, SynapseType::Bipolar];
    let table = render_table(1, &runs, &synapses);
    let rows: Vec<&str> = table.lines().collect();
    assert!(
        rows[0].contains("Best fit") && rows[0].contains("Gens. to solve"),
        "{table}"
    );
    assert!(
        rows[2].contains("0.500 † (0.577) [never: 0/4]"),
        "{}",
        rows[2]
    );
    assert!(rows[3].contains("0.260 †\\* (1.28)"), "{}", rows[3]);
    assert!(rows[4].contains("10.50 (0.577)"), "{}", rows[4]);
    // Equal best fitness: no marker on either.
    assert!(rows[2].contains("11001.5 (1.29)"), "{}", rows[2]);
    let verdicts = claim_verdicts(&runs, &synapses);
    let gens = verdicts
        .iter()
        .find(|v| v.claim.table == 1 && v.claim.metric == Metric::GensToSolve)
        .unwrap();
    assert_eq!(gens.claim.relation, Relation::Better);
    assert_eq!(gens.holds, Some(true));
    let best = verdicts
        .iter()
        .find(|v| v.claim.table == 1 && v.claim.metric == Metric::Best)
        .unwrap();
    assert_eq!(best.holds, Some(false), "{}", best.text);
}

/// T-maze fitness is lower-better (§7): 1500 beats 3000.
#[test]
fn fitness_direction_follows_the_task() {
    assert!(Metric::Best.a_is_better(Task::TMaze, 1500.0, 3000.0));
    assert!(!Metric::Best.a_is_better(Task::Phototaxis, 1500.0, 3000.0));
    assert!(Metric::GensToSolve.a_is_better(Task::Phototaxis, 0.26, 14.7));
    assert!(Metric::Psi.a_is_better(Task::TMaze, 0.11, 0.09));
}

/// The paper's Tables 1–4 as published (spot checks, NA for memristive μ).
#[test]
fn paper_values_are_the_published_ones() {
    let p = paper_value(Task::TMaze, SynapseType::Unipolar, Metric::GensToSolve).unwrap();
    assert_eq!((p.mean, p.sd), (12.47, 10.7));
    assert_eq!(p.marks, [SynapseType::Bipolar, SynapseType::Constant]);
    assert_eq!(
        paper_value(Task::Phototaxis, SynapseType::Constant, Metric::GensToSolve)
            .unwrap()
            .mean,
        77.6
    );
    assert_eq!(
        paper_value(Task::Phototaxis, SynapseType::Bipolar, Metric::Mu),
        None
    );
    assert_eq!(
        paper_value(Task::TMaze, SynapseType::Constant, Metric::Mu)
            .unwrap()
            .mean,
        0.044
    );
}

/// generations.csv round-trips through the parser; bad rows name what was expected.
#[test]
fn generations_csv_parses_back() {
    let a = GenerationStats {
        first_solved: Some(1),
        solved: 2,
        ..stats(1, 11800.5, 0.07)
    };
    let text = format!(
        "{}\n{}\n{}\n",
        evolver::stats::GENERATIONS_CSV_HEADER,
        stats(0, 9.0, 0.1).csv_row(),
        a.csv_row()
    );
    let rows = parse_generations_csv(&text).unwrap();
    assert_eq!(rows, vec![stats(0, 9.0, 0.1), a]);
    let err = parse_generations_csv("h\n1,2,3\n").unwrap_err().to_string();
    assert!(err.contains("generations.csv row"), "{err}");
}

/// Curves: per generation the mean and standard error over repeats.
#[test]
fn curves_average_over_repeats() {
    let runs = vec![
        run(Task::Phototaxis, SynapseType::Constant, 0, None, 100.0),
        run(Task::Phototaxis, SynapseType::Constant, 1, None, 200.0),
    ];
    let c = curve(&runs, Task::Phototaxis, SynapseType::Constant, |s| s.best);
    assert_eq!(c.len(), 2);
    assert_eq!((c[1].0, c[1].1.mean, c[1].1.n), (1, 150.0, 2));
    // sd of {100, 200} = 70.71…, se = 50.
    assert!((c[1].1.se() - 50.0).abs() < 1e-9);
    let csv = curves_csv(&runs, &[Task::Phototaxis], &[SynapseType::Constant]);
    assert_eq!(csv.lines().count(), 3);
    assert!(csv
        .lines()
        .nth(2)
        .unwrap()
        .starts_with("phototaxis,constant,1,2,150,50"));
}
