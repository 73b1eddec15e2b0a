//! One robot step (21 processing steps, MODEL.md §3–§4) of a 9-hidden, 50 %-connected
//! network, for each synapse type. The genome and the inputs are fixed pseudo-random
//! draws from a seeded ChaCha RNG. Throughput is reported in robot steps per second.

use criterion::{black_box, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use snn_controller_node::genome::{sites, Connection, Genome, HiddenNeuron, Rates, SynapseType};
use snn_controller_node::network::Network;

fn genome(synapse: SynapseType, rng: &mut ChaCha8Rng) -> Genome {
    let hidden = (0..9)
        .map(|_| HiddenNeuron {
            excitatory: rng.random_bool(0.5),
        })
        .collect();
    let mut connections = Vec::new();
    for (from, to) in sites(9) {
        if rng.random_bool(0.5) {
            connections.push(Connection {
                from,
                to,
                weight: rng.random(),
            });
        }
    }
    Genome {
        synapse,
        hidden,
        connections,
        rates: Rates {
            mu: 0.1,
            tau: 0.1,
            omega: 0.1,
            psi: 0.1,
        },
    }
}

fn robot_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("robot_step_h9_50pct");
    group.throughput(Throughput::Elements(1));
    for synapse in SynapseType::ALL {
        let mut rng = ChaCha8Rng::seed_from_u64(20240601);
        let g = genome(synapse, &mut rng);
        // 64 input rows cycled, so the network sees changing inputs as in a trial:
        // "dense" draws s_k from U[0, 1] (most neurons spike at almost every step),
        // "sparse" from U[0, 0.1] (dark, nothing near: neurons near their baseline of
        // one spike every third step).
        for (name, scale) in [("dense", 1.0), ("sparse", 0.1)] {
            let rows: Vec<[f64; 6]> = (0..64)
                .map(|_| std::array::from_fn(|_| scale * rng.random::<f64>()))
                .collect();
            let mut net = Network::new(&g);
            let mut k = 0;
            let id = format!("{synapse}/{name}/{}_synapses", net.synapse_count());
            group.bench_function(id, |b| {
                b.iter(|| {
                    k = (k + 1) & 63;
                    black_box(net.robot_step(black_box(&rows[k])))
                })
            });
        }
    }
    group.finish();
}

// criterion's macros generate undocumented items.
#[allow(missing_docs)]
mod entry {
    criterion::criterion_group!(benches, super::robot_step);
}
criterion_main!(entry::benches);
