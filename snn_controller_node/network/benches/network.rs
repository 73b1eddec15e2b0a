//! **A regression guard only**, not a measure of what the study does: one robot step (21
//! processing steps, MODEL.md §3–§4) of a synthetic 9-hidden, 50 %-connected network, for
//! each synapse type and three input regimes. The genome and the inputs are fixed
//! pseudo-random draws from a seeded ChaCha RNG. Throughput is reported in robot steps per
//! second. Its networks spike far more than evolved ones in trials (≈ 36 of 42 output spikes
//! and, unipolar, ≈ 429 toggles per robot step, against 4–24 and 40–57 in the study's
//! trials), so a kernel change judged on it can go the wrong way in trials
//! (docs/model-notes/network.md, "Speed, issue 10, part 13"). Goals are measured on
//! `evolver`'s study bench (`cargo bench -p evolver --bench study`): the study's evolved
//! genomes in trials, and the network alone on the inputs those trials recorded.
//!
//! With `SNN_BENCH_LOOP=<steps>` (and optionally `SNN_BENCH_CASE=<substring>`) the
//! binary skips criterion and runs a plain loop of that many robot steps per case:
//! a driver for `valgrind --tool=callgrind --toggle-collect='*robot_step*'`, whose
//! instruction counts stay stable on a loaded machine. `SNN_BENCH_KERNEL=small` or `wide`
//! runs every case on that kernel (`Network::new_small` / `new_wide`) instead of the one
//! `Network::new` picks, to compare the two.

#[path = "../tests/genomes/mod.rs"]
#[allow(dead_code)] // the bench uses one of its generators
mod genomes;

use criterion::{black_box, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use snn_network::genome::{SiteRule, SynapseType};
use snn_network::network::Network;
use snn_network::reading::NetworkReading;

/// Input regimes: (name, light range, IR range), each s_k uniform in its range.
/// "dense": everything U[0, 1] (most neurons spike at almost every step). "sparse":
/// U[0, 0.1] (dark, nothing near: neurons near their baseline of one spike every third
/// step). "trial": what trials mostly see (docs/model-notes/arena.md: facing the bulb
/// from 0.5–1.4 m gives light 0.18–0.43, ±0.10 noise; IR is 0 beyond 7 cm, ±0.02
/// noise): light U[0.1, 0.5], IR U[0, 0.1].
/// A uniform range (low, high).
type Range = (f64, f64);

const REGIMES: [(&str, Range, Range); 3] = [
    ("dense", (0.0, 1.0), (0.0, 1.0)),
    ("sparse", (0.0, 0.1), (0.0, 0.1)),
    ("trial", (0.1, 0.5), (0.0, 0.1)),
];

/// Every case: (id, network, 64 input rows cycled so the network sees changing inputs
/// as in a trial).
fn cases() -> Vec<(String, Network, Vec<[f64; 6]>)> {
    let mut cases = Vec::new();
    for synapse in SynapseType::ALL {
        let mut rng = ChaCha8Rng::seed_from_u64(20240601);
        // The GA's random genome: 9 hidden neurons, every site occupied with P = 0.5.
        let g = genomes::random_genome_from(&mut rng, synapse, 9, 0.5, SiteRule::NoIo);
        for (name, light, ir) in REGIMES {
            let rows: Vec<[f64; 6]> = (0..64)
                .map(|_| {
                    std::array::from_fn(|k| {
                        let (lo, hi) = if k < 3 { light } else { ir };
                        lo + (hi - lo) * rng.random::<f64>()
                    })
                })
                .collect();
            let net = match std::env::var("SNN_BENCH_KERNEL").as_deref() {
                Ok("small") => Network::new_small(&g, NetworkReading::spec()),
                Ok("wide") => Network::new_wide(&g, NetworkReading::spec()),
                _ => Network::new(&g),
            };
            let id = format!("{synapse}/{name}/{}_synapses", net.synapse_count());
            cases.push((id, net, rows));
        }
    }
    cases
}

fn robot_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("robot_step_h9_50pct");
    group.throughput(Throughput::Elements(1));
    for (id, mut net, rows) in cases() {
        let mut k = 0;
        group.bench_function(id, |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                black_box(net.robot_step(black_box(&rows[k])))
            })
        });
    }
    group.finish();
}

/// `SNN_BENCH_LOOP` mode: `steps` robot steps of every case whose id contains `filter`.
fn plain_loop(steps: usize, filter: &str) {
    for (id, mut net, rows) in cases() {
        if !id.contains(filter) {
            continue;
        }
        let (mut spikes, mut changes) = (0u64, 0u64);
        for k in 0..steps {
            let report = net.robot_step(black_box(&rows[k & 63]));
            spikes += u64::from(report.output_spikes[0] + report.output_spikes[1]);
            changes += u64::from(report.weight_changes);
        }
        let per_step = changes as f64 / steps.max(1) as f64;
        eprintln!(
            "{id}: {steps} robot steps, {spikes} output spikes, {per_step:.2} weight changes per robot step"
        );
    }
}

fn main() {
    if let Some(steps) = std::env::var("SNN_BENCH_LOOP")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        plain_loop(steps, &std::env::var("SNN_BENCH_CASE").unwrap_or_default());
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    robot_step(&mut c);
    c.final_summary();
}
