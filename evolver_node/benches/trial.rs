//! Full trials in process: network (21 processing steps per robot step) + sensors +
//! physics + task rules. Throughput is in robot steps (criterion reports elements/s).
//!
//! `cargo bench -p evolver_node --bench trial`

// criterion_group!/criterion_main! generate undocumented public functions.
#![allow(missing_docs)]

use std::hint::black_box;

use arena_sim_node::Task;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use evolver_node::mutation::random_genome;
use evolver_node::recorder::{NullRecorder, RunStart};
use evolver_node::runner::run_trial;
use evolver_node::seeds::experiment_rng;
use snn_controller_node::genome::SynapseType;
use snn_controller_node::network::Network;

fn bench_trials(c: &mut Criterion) {
    let mut group = c.benchmark_group("trial");
    group.sample_size(10);
    for task in [Task::Phototaxis, Task::TMaze] {
        for synapse in SynapseType::ALL {
            let genome = random_genome(synapse, &mut experiment_rng(5));
            let start = RunStart {
                task,
                experiment_seed: 5,
                individual: 0,
                run: 0,
                seed: 77,
            };
            let mut network = Network::new(&genome);
            let steps = run_trial(&mut network, &start, &mut NullRecorder)
                .unwrap()
                .steps;
            group.throughput(Throughput::Elements(steps));
            group.bench_function(format!("{task}/{synapse}/{steps}_steps"), |b| {
                b.iter(|| {
                    network.reset();
                    black_box(
                        run_trial(&mut network, black_box(&start), &mut NullRecorder).unwrap(),
                    )
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_trials);
criterion_main!(benches);
