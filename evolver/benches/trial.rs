//! Full trials in process: network (21 processing steps per robot step) + sensors +
//! physics + task rules. Throughput is in robot steps (criterion reports elements/s).
//! One trial of one genome per case, for criterion and callgrind; the study's own work (its
//! evolved genomes' whole evaluations, beside the reference kernel in the same invocation)
//! is `benches/study/`.
//!
//! `cargo bench -p evolver --bench trial`
//!
//! The network is the GA's random genome (9 hidden, every site occupied with P = 0.5), or
//! with `SNN_BENCH_GENOME=<genome.json>` that genome (a run's `best_genome.json`: the
//! study's evolved networks). With `SNN_BENCH_LOOP=<trials>` (and optionally
//! `SNN_BENCH_CASE=<substring>`) the binary skips criterion, runs that many trials per case
//! in a plain loop and prints robot steps per second of CPU time: a driver for `valgrind
//! --tool=callgrind --toggle-collect='*run_trial*'` too, whose instruction counts stay
//! stable under load.

use std::hint::black_box;

use criterion::{Criterion, Throughput};
use evolver::mutation::random_genome;
use evolver::observer::{NullObserver, RunResult, RunStart};
use evolver::runner::run_trial;
use evolver::seeds::experiment_rng;
use snn_arena::{ArenaReading, Task};
use snn_network::controller::Controller;
use snn_network::genome::{Genome, SiteRule, SynapseType};

/// The genomes to run: the GA's random genome of each synapse type, or the one in the
/// JSON file `SNN_BENCH_GENOME` names (an evolved one, such as a run's
/// `best_genome.json`: the study's networks rather than random ones).
fn genomes() -> Vec<Genome> {
    match std::env::var_os("SNN_BENCH_GENOME") {
        Some(path) => {
            let path = std::path::PathBuf::from(path);
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("SNN_BENCH_GENOME {}: {e}", path.display()));
            let genome = Genome::from_json(&text, SiteRule::NoIo)
                .unwrap_or_else(|e| panic!("SNN_BENCH_GENOME {}: {e}", path.display()));
            vec![genome]
        }
        None => SynapseType::ALL
            .into_iter()
            .map(|synapse| random_genome(synapse, SiteRule::NoIo, &mut experiment_rng(5)))
            .collect(),
    }
}

/// One run of `start` to its end, unrecorded, in MODEL.md's arena.
fn in_full(controller: &mut Controller, start: &RunStart) -> RunResult {
    let arena = ArenaReading::spec();
    run_trial(controller, start, arena, &mut NullObserver, |_| None)
        .unwrap()
        .0
}

/// Every case: (id, the trial's start, a controller in its trial-start state, robot steps
/// of one trial).
fn cases() -> Vec<(String, RunStart, Controller, u64)> {
    let mut cases = Vec::new();
    for task in [Task::Phototaxis, Task::TMaze] {
        for genome in genomes() {
            let synapse = genome.synapse;
            let start = RunStart {
                task,
                experiment_seed: 5,
                individual: 0,
                run: 0,
                seed: 77,
            };
            let mut controller = Controller::new(&genome, snn_network::action::LowLow::Forward);
            let steps = in_full(&mut controller, &start).steps;
            controller.reset();
            let id = format!(
                "{task}/{synapse}/{}_synapses/{steps}_steps",
                controller.network().synapse_count()
            );
            cases.push((id, start, controller, steps));
        }
    }
    cases
}

fn bench_trials(c: &mut Criterion) {
    let mut group = c.benchmark_group("trial");
    group.sample_size(10);
    for (id, start, mut controller, steps) in cases() {
        group.throughput(Throughput::Elements(steps));
        group.bench_function(id, |b| {
            b.iter(|| {
                controller.reset();
                black_box(in_full(&mut controller, black_box(&start)))
            })
        });
    }
    group.finish();
}

/// `SNN_BENCH_LOOP` mode: `trials` trials of every case whose id contains `filter`, with
/// robot steps per second of this process's CPU time (user + system, from
/// /proc/self/stat; wall time would count the other processes of a shared machine).
fn plain_loop(trials: u64, filter: &str) {
    for (id, start, mut controller, steps) in cases() {
        if !id.contains(filter) {
            continue;
        }
        let cpu_before = cpu_seconds();
        for _ in 0..trials {
            controller.reset();
            black_box(in_full(&mut controller, black_box(&start)));
        }
        let cpu = cpu_seconds() - cpu_before;
        let rate = (trials * steps) as f64 / cpu;
        eprintln!("{id}: {trials} trials, {cpu:.2} s CPU, {rate:.0} robot steps/s");
    }
}

/// CPU time of this process so far, in seconds (Linux; 0 elsewhere).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name (which ends with ')'): utime and stime are the
    // 12th and 13th, in clock ticks (100 per second on Linux).
    let fields: Vec<&str> = stat
        .rsplit_once(')')
        .map_or(Vec::new(), |(_, rest)| rest.split_whitespace().collect());
    let ticks = |i: usize| fields.get(i).and_then(|f| f.parse::<f64>().ok());
    match (ticks(11), ticks(12)) {
        (Some(user), Some(system)) => (user + system) / 100.0,
        _ => 0.0,
    }
}

fn main() {
    if let Some(trials) = std::env::var("SNN_BENCH_LOOP")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        plain_loop(trials, &std::env::var("SNN_BENCH_CASE").unwrap_or_default());
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    bench_trials(&mut c);
    c.final_summary();
}
