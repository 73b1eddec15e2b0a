//! Tests of the report's numbers (MODEL.md §9: mean (sd) over repeats, two-tailed t-tests at
//! p < 0.05), with hand-worked values.

use super::*;
use crate::paper::{paper_value, Relation};
use crate::reevaluation::Reevaluation;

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
        reevaluated: None,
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

/// Markers: unipolar gens {0, 1, 0, 1, …} vs bipolar {10, 11, 10, 11, …}, 10 repeats each (the
/// fewest a gens-to-solve t-test is made on): t = −10 / (sd · √(2/10)) hugely significant, so
/// unipolar's cell carries † and bipolar's none; the paper's row is beside it. sd of {0, 1} × 5
/// = √(10 · 0.25 / 9) = 0.527; best fitness 11000 + k, k = 0..9: mean 11004.5, sd √(82.5/9) =
/// 3.03.
#[test]
fn table_marks_significantly_better_cells_and_shows_the_paper() {
    let mut runs = Vec::new();
    for k in 0..10u32 {
        let g = u64::from(k % 2);
        runs.push(run(
            Task::Phototaxis,
            SynapseType::Unipolar,
            k,
            Some(g),
            11000.0 + f64::from(k),
        ));
        runs.push(run(
            Task::Phototaxis,
            SynapseType::Bipolar,
            k,
            Some(g + 10),
            11000.0 + f64::from(k),
        ));
    }
    let synapses = [SynapseType::Unipolar, SynapseType::Bipolar];
    let table = render_table(1, &runs, &synapses);
    let rows: Vec<&str> = table.lines().collect();
    assert!(
        rows[0].contains("Best fit")
            && rows[0].contains("Best fit, re-evaluated")
            && rows[0].contains("Gens. to solve"),
        "{table}"
    );
    assert!(
        rows[2].contains("0.500 † (0.527) [never: 0/10]"),
        "{}",
        rows[2]
    );
    assert!(rows[3].contains("0.260 †\\* (1.28)"), "{}", rows[3]);
    assert!(rows[4].contains("10.50 (0.527)"), "{}", rows[4]);
    // Equal best fitness: no marker on either; no re-evaluation made: "—" here and in the
    // paper's row.
    assert!(rows[2].contains("| 11004.5 (3.03) | — |"), "{}", rows[2]);
    assert!(
        rows[3].contains("| 11718.0 †\\* (186.0) | — |"),
        "{}",
        rows[3]
    );
    let verdicts = claim_verdicts(&runs, &synapses);
    let gens = verdicts
        .iter()
        .find(|v| v.claim.table == 1 && v.claim.metric == Metric::GensToSolve)
        .unwrap();
    assert_eq!(gens.claim.relation, Relation::Better);
    assert_eq!(gens.holds, Some(true));
    assert!(!gens.too_few());
    assert!(
        gens.text.contains(
            "Every run counted (unsolved ones censored at their last generation): log-rank χ² = "
        ),
        "{}",
        gens.text
    );
    let best = verdicts
        .iter()
        .find(|v| v.claim.table == 1 && v.claim.metric == Metric::Best)
        .unwrap();
    assert_eq!(best.holds, Some(false), "{}", best.text);
    assert_eq!(best.every_run, None);
}

/// Fewer than 10 solved runs on a side: 9 unipolar runs solved at generation 0 or 1 against
/// 10 bipolar ones at 10 or 11 (the t-test would be hugely significant): no marker, and the
/// claim "cannot be tested (n = 9 and 10)"; the tests with every run stand beside it.
#[test]
fn gens_to_solve_on_fewer_than_ten_solved_runs_is_not_t_tested() {
    let mut runs = Vec::new();
    for k in 0..10u32 {
        let g = u64::from(k % 2);
        let unipolar = (k < 9).then_some(g);
        runs.push(run(Task::TMaze, SynapseType::Unipolar, k, unipolar, 3000.0));
        runs.push(run(
            Task::TMaze,
            SynapseType::Bipolar,
            k,
            Some(g + 10),
            3000.0,
        ));
    }
    let synapses = [SynapseType::Unipolar, SynapseType::Bipolar];
    let table = render_table(3, &runs, &synapses);
    let unipolar_row = table.lines().nth(2).unwrap();
    assert!(
        unipolar_row.contains("| 0.444 (0.527) [never: 1/10] |"),
        "{unipolar_row}"
    );
    let gens = claim_verdicts(&runs, &synapses)
        .into_iter()
        .find(|v| v.claim.table == 3 && v.claim.metric == Metric::GensToSolve)
        .unwrap();
    assert_eq!((gens.holds, gens.test, gens.n), (None, None, (9, 10)));
    assert!(gens.too_few());
    assert!(
        gens.text.contains(
            "— cannot be tested (n = 9 and 10) by a t-test: fewer than 10 solved runs on a side (0.444 vs 10.50 over the solved runs). Every run counted"
        ),
        "{}",
        gens.text
    );
    let every_run = gens.every_run.unwrap();
    assert_eq!((every_run.a, every_run.b), ((9, 10), (10, 10)));
    assert_eq!(every_run.fisher_p, 1.0);
    assert_eq!(
        tables::test(
            &runs,
            Task::TMaze,
            Metric::GensToSolve,
            SynapseType::Unipolar,
            SynapseType::Bipolar
        ),
        None
    );
}

/// The re-evaluated best: each run's mean over its fresh evaluations, then mean (sd) over
/// repeats; [solved] counts the fresh evaluations. Runs 0..10 with fresh means 5000 + 100 k
/// (fitness 5000 + 100 k ± 50), 1 of 2 solved each: mean 5450, sd √(Σ (100 (k − 4.5))² / 9) =
/// 302.8; solved 10/20. runs.csv carries each run's mean, solved count and evaluations.
#[test]
fn the_re_evaluated_best_sits_beside_the_recorded_one() {
    let mut runs = Vec::new();
    for k in 0..10u32 {
        let mut r = run(Task::Phototaxis, SynapseType::Constant, k, Some(0), 11800.0);
        let centre = 5000.0 + 100.0 * f64::from(k);
        r.reevaluated = Some(Reevaluation {
            fitness: vec![centre - 50.0, centre + 50.0],
            solved: 1,
        });
        runs.push(r);
    }
    assert_eq!(
        values(
            &runs,
            Task::Phototaxis,
            SynapseType::Constant,
            Metric::BestReevaluated
        )[3],
        5300.0
    );
    let table = render_table(1, &runs, &[SynapseType::Constant]);
    let row = table.lines().nth(2).unwrap();
    assert!(
        row.contains("| 11800.0 (0.000) | 5450.0 (302.8) [solved: 10/20] |"),
        "{row}"
    );
    let csv = runs_csv::of_runs(&runs);
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .ends_with(",reevaluated_mean,reevaluated_solved,reevaluations"));
    assert!(csv.lines().nth(4).unwrap().ends_with(",5300,1,2"), "{csv}");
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
