//! The lane evaluator (`evolver::lanes`) against the in-process one: the same evaluations,
//! bit for bit, for batches of every synapse type and both tasks, whole or stopped at a
//! cutoff, under readings whose retests carry the network (the T-maze's runs of different
//! lengths and counts in one lane set); and GA runs of the committed study made again with
//! it, whose generations.csv rows are the committed file's, byte for byte.

use std::path::Path;

use evolver::cutoff::Cutoff;
use evolver::evaluation::cutoff_holds;
use evolver::evaluator::{Evaluator, InProcess, Job};
use evolver::ga::Ga;
use evolver::lanes::LaneEvaluator;
use evolver::mutation::random_genome;
use evolver::reading::Reading;
use evolver::run_folder::{RunFolder, RunSummary};
use evolver::seeds::experiment_rng;
use snn_arena::Task;
use snn_network::genome::{Genome, SynapseType};

/// `count` random genomes of `synapse` under `reading`'s sites (generation 0's kind).
fn genomes(synapse: SynapseType, reading: &Reading, count: usize, seed: u64) -> Vec<Genome> {
    let mut rng = experiment_rng(seed);
    let sites = reading.network.sites;
    (0..count)
        .map(|_| random_genome(synapse, sites, &mut rng))
        .collect()
}

/// Both evaluators on one batch: every evaluation equal, runs and all.
fn same_batch(task: Task, reading: &Reading, genomes: &[Genome], cutoff: Option<f64>) {
    let jobs: Vec<Job<'_>> = genomes
        .iter()
        .enumerate()
        .map(|(k, g)| Job {
            genome: g,
            individual: 100 + k as u64,
            // Every other job with the cutoff, so cut and whole evaluations share lanes.
            cutoff: cutoff.filter(|_| k % 2 == 0).map(|w| Cutoff::new(task, w)),
        })
        .collect();
    let scalar = InProcess::new(*reading)
        .serial()
        .evaluate_batch(&jobs, task, 77)
        .unwrap();
    let lanes = LaneEvaluator::new(*reading)
        .evaluate_batch(&jobs, task, 77)
        .unwrap();
    assert_eq!(lanes, scalar, "{task} under {reading}");
    // Where the cutoff's bound holds (not under `retests=per-phase`), some are cut short.
    if cutoff.is_some() && (task == Task::Phototaxis || cutoff_holds(&reading.evaluation)) {
        assert!(scalar.iter().any(|e| e.cut_short), "{task}: some cut short");
    }
}

#[test]
fn lane_evaluations_are_the_in_process_ones() {
    let spec = Reading::spec();
    for synapse in SynapseType::ALL {
        let g = genomes(synapse, &spec, 9, synapse as u64);
        same_batch(Task::Phototaxis, &spec, &g, None);
        same_batch(Task::Phototaxis, &spec, &g, Some(6_000.0));
        same_batch(Task::TMaze, &spec, &g, Some(40.0));
    }
}

/// Retests that carry the network (`kept-state`) and those of `per-phase`, whose runs
/// differ in number and phases, with the other readings of the network.
#[test]
fn lane_evaluations_are_the_in_process_ones_under_readings() {
    for text in [
        "retests=kept-state",
        "retests=per-phase,input=mean-in",
        "sites=io,coincidence=consecutive,input=mean-arrived",
    ] {
        let reading: Reading = text.parse().unwrap();
        for synapse in [SynapseType::Unipolar, SynapseType::Bipolar] {
            let g = genomes(synapse, &reading, 7, 3 + synapse as u64);
            same_batch(Task::TMaze, &reading, &g, Some(40.0));
        }
    }
}

/// GA runs of the committed study made again with the lane evaluator, a few generations
/// each: generations.csv's rows are the committed file's first rows, byte for byte (a row is
/// the population after its generation, whatever follows it).
#[test]
fn lane_ga_runs_regenerate_the_committed_generations() {
    let runs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../results/runs");
    for (name, generations) in [
        ("phototaxis-unipolar-00", 4),
        ("phototaxis-bipolar-01", 4),
        ("phototaxis-constant-02", 4),
        ("tmaze-unipolar-00", 3),
        ("tmaze-bipolar-03", 3),
        ("tmaze-constant-01", 3),
    ] {
        let run = RunFolder::new(runs.join(name));
        let summary = RunSummary::from_json(&std::fs::read_to_string(run.summary()).unwrap())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let committed = std::fs::read_to_string(run.generations()).unwrap();
        let mut config = summary.config.clone();
        config.generations = generations;
        let mut ga = Ga::new(config.clone(), LaneEvaluator::new(config.reading)).unwrap();
        assert_eq!(ga.backend(), "lanes");
        let mut rows = vec![ga.stats()];
        while ga.generation() < generations {
            rows.push(ga.step().unwrap());
        }
        let made = evolver::generations_csv::text(&rows);
        let lines = made.lines().count();
        let expected: Vec<&str> = committed.lines().take(lines).collect();
        assert_eq!(made.lines().collect::<Vec<_>>(), expected, "{name}");
    }
}
