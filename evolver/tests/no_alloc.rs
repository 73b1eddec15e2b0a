//! A whole in-process trial allocates a fixed amount, not per robot step (issue 10): a
//! counting global allocator (`stats_alloc`) around `runner::run_trial` of 8000-step
//! trials of the GA's random genome, every synapse type, both tasks.
//!
//! One test function only: the allocator counts every thread of the process.

use std::alloc::System;

use evolver::mutation::random_genome;
use evolver::observer::{NullObserver, RunStart};
use evolver::runner::run_trial;
use evolver::seeds::experiment_rng;
use snn_arena::{ArenaReading, Task};
use snn_network::controller::Controller;
use snn_network::genome::{SiteRule, SynapseType};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// Far fewer allocations than robot steps: what a trial sets up (its `Trial`, the
/// arena), never something per step.
const SETUP_ALLOCATIONS: usize = 64;

#[test]
fn a_trial_allocates_only_its_setup() {
    for task in [Task::Phototaxis, Task::TMaze] {
        for synapse in SynapseType::ALL {
            let genome = random_genome(synapse, SiteRule::NoIo, &mut experiment_rng(5));
            let start = RunStart {
                task,
                experiment_seed: 5,
                individual: 0,
                run: 0,
                seed: 77,
            };
            let mut controller = Controller::new(&genome, snn_network::action::LowLow::Forward);
            let region = Region::new(GLOBAL);
            let result = run_trial(
                &mut controller,
                &start,
                ArenaReading::spec(),
                &mut NullObserver,
                |_| None,
            )
            .unwrap()
            .0;
            let stats = region.change();
            assert!(
                result.steps >= 1000,
                "{task}/{synapse}: only {} steps",
                result.steps
            );
            assert!(
                stats.allocations + stats.reallocations <= SETUP_ALLOCATIONS,
                "{task}/{synapse}: {} allocations and {} reallocations in {} robot steps",
                stats.allocations,
                stats.reallocations,
                result.steps
            );
        }
    }
}
