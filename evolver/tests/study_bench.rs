//! The study bench (`benches/study/`) at its smallest, so that it cannot rot: one final best
//! and one generation-0 genome a cell, one round, the candidate kernels `wide` (trials) and
//! `small` (network), and `lanes` (both). Its own checks run: every best evaluates to the fitness its run
//! recorded, every candidate evaluation equals the reference's, every replayed robot step
//! answers as in the recorded trial. Nothing is timed here: benches are measured, not
//! asserted. And the generation 0 the bench makes again is the run's: all of
//! phototaxis-constant-00's, evaluated, gives generations.csv's generation-0 best and mean.

#[allow(dead_code)]
#[path = "../benches/study/clock.rs"]
mod clock;
#[allow(dead_code)]
#[path = "../benches/study/kernel.rs"]
mod kernel;
#[allow(dead_code)]
#[path = "../benches/study/lane_replay.rs"]
mod lane_replay;
#[allow(dead_code)]
#[path = "../benches/study/network.rs"]
mod network;
#[allow(dead_code)]
#[path = "../benches/study/subjects.rs"]
mod subjects;
#[allow(dead_code)]
#[path = "../benches/study/trials.rs"]
mod trials;

use evolver::evaluation::Plan;
use evolver::ga::initial_genomes;
use evolver::observer::NullObserver;
use evolver::run_folder::{RunFolder, RunSummary};
use evolver::runner::evaluate_in_process;
use kernel::Kernel;
use snn_arena::Task;
use snn_network::genome::SynapseType;
use subjects::{cells, study_runs, Choice};

#[test]
fn the_study_bench_runs_at_its_smallest() {
    let cells = cells(Choice { bests: 1, gen0: 1 });
    assert_eq!(cells.len(), 6);
    assert!(cells.iter().all(|c| c.subjects.len() == 2));
    let trials = trials::measure(&cells, Kernel::Wide, 1);
    assert_eq!(trials.len(), 6);
    for t in &trials {
        assert!(t.tally.units > 0 && t.tally.passes == 1, "{}", t.cell);
    }
    let lanes = trials::measure(&cells, Kernel::Lanes, 1);
    assert!(lanes
        .iter()
        .all(|t| t.tally.units > 0 && t.tally.passes == 1));
    let lanes = network::measure(&cells, Kernel::Lanes, 1, 1);
    assert_eq!(lanes.len(), 9, "six cells and three synapse types");
    let network = network::measure(&cells, Kernel::Small, 1, 1);
    assert_eq!(network.len(), 9, "six cells and three synapse types");
    for f in &network {
        let constant = f.group.ends_with("constant");
        // Constant weights never change; the evolved plastic networks' do in trials.
        assert_eq!(f.changes_per_step == 0.0, constant, "{}", f.group);
        assert!(
            f.spikes_per_step > 0.0 && f.spikes_per_step <= 42.0,
            "{}",
            f.group
        );
    }
}

#[test]
fn the_bench_makes_its_runs_generation_0_again() {
    let run = RunFolder::new(study_runs().join("phototaxis-constant-00"));
    let summary = RunSummary::from_json(&std::fs::read_to_string(run.summary()).unwrap()).unwrap();
    let csv = std::fs::read_to_string(run.generations()).unwrap();
    let gen0 = &evolver::generations_csv::parse(&csv).unwrap()[0];
    let c = &summary.config;
    assert_eq!(
        (c.task, c.synapse),
        (Task::Phototaxis, SynapseType::Constant)
    );
    let (genomes, _) = initial_genomes(c.synapse, c.reading.network.sites, c.population, c.seed);
    let fitness: Vec<f64> = genomes
        .iter()
        .enumerate()
        .map(|(k, g)| {
            let plan = Plan::new(c.task, c.seed, k as u64).under(&c.reading);
            evaluate_in_process(g, &plan, &mut NullObserver)
                .unwrap()
                .fitness
        })
        .collect();
    let best = fitness.iter().copied().fold(f64::MIN, f64::max);
    let mean = fitness.iter().sum::<f64>() / fitness.len() as f64;
    assert_eq!((best, mean), (gen0.best, gen0.mean));
}
