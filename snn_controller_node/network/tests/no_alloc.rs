//! `Network::robot_step` allocates nothing (issue 10: nothing allocates per robot step on
//! the hot path). A counting global allocator (`stats_alloc`) wraps the system one; after
//! a network is built, thousands of robot steps of every synapse type, in input regimes
//! that make weights change (unipolar toggles, bipolar steps), must make no allocation.
//!
//! The allocator counts every thread of the process, so this is a test without the harness
//! (`harness = false` in Cargo.toml: `main` below, one thread): libtest's own thread
//! allocates while a test runs (it prints the test's name), and made the count fail at
//! random, 2 runs in 12, with 4 allocations in the first window.

#[path = "genomes/mod.rs"]
#[allow(dead_code)] // this test uses one of its generators
mod genomes;

use std::alloc::System;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use snn_network::genome::{SiteRule, SynapseType};
use snn_network::network::Network;
use snn_network::reading::NetworkReading;
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn main() {
    robot_step_makes_no_allocation();
    println!("no_alloc: 1 passed, 0 failed");
}

fn robot_step_makes_no_allocation() {
    // 9 hidden, 3 and 16 with the neuron-major kernel (`new_small`, ≤ 64 neurons) and
    // with the general one (`new_wide`: 2, 1 and 5 bitset words, the last the generic
    // kernel), dark to bright inputs.
    for synapse in SynapseType::ALL {
        for ((hidden, seed), wide) in [(9, 1), (3, 2), (16, 3)]
            .into_iter()
            .flat_map(|c| [(c, false), (c, true)])
        {
            // H hidden neurons, every site occupied with P = 0.5 (the GA's random genome).
            let g = genomes::random_genome(seed, synapse, hidden, 0.5, SiteRule::NoIo);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let rows: Vec<[f64; 6]> = (0..64)
                .map(|_| std::array::from_fn(|_| rng.random::<f64>()))
                .collect();
            let mut net = if wide {
                Network::new_wide(&g, NetworkReading::spec())
            } else {
                Network::new_small(&g, NetworkReading::spec())
            };
            let region = Region::new(GLOBAL);
            let mut changes = 0u64;
            for k in 0..4000 {
                let report = net.robot_step(&rows[k % rows.len()]);
                changes += u64::from(report.weight_changes);
            }
            let stats = region.change();
            assert_eq!(
                (stats.allocations, stats.reallocations),
                (0, 0),
                "{synapse}, {hidden} hidden (wide {wide}): robot steps allocated ({changes} weight changes)"
            );
            if synapse != SynapseType::Constant {
                assert!(changes > 0, "{synapse}, {hidden} hidden: no weight changed");
            }
        }
    }
}
