//! The fast `Network` against the plain reference implementation of MODEL.md §3–§4
//! (`tests/reference/`): random genomes of all three synapse types and random inputs
//! must give identical StepReports, membranes and weights, bit for bit; under the
//! reading `sites=io` with input→output synapses too.

mod genomes;
mod reference;

use genomes::{device_reading, network_reading, nodes};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use reference::Reference;
use snn_network::genome::{Genome, NodeRef, SiteRule, SynapseType};
use snn_network::network::Network;
use snn_network::reading::NetworkReading;

/// A random valid genome: H hidden neurons, each of MODEL.md's sites occupied with
/// P = `density`.
fn random_genome(seed: u64, synapse: SynapseType, hidden: usize, density: f64) -> Genome {
    genomes::random_genome(seed, synapse, hidden, density, SiteRule::NoIo)
}

fn input_row() -> impl Strategy<Value = [f64; 6]> {
    // Exact 0 and 1 as well as values in between.
    let value = prop_oneof![Just(0.0), Just(1.0), 0.0..=1.0f64];
    [
        value.clone(),
        value.clone(),
        value.clone(),
        value.clone(),
        value.clone(),
        value,
    ]
}

fn synapse_type() -> impl Strategy<Value = SynapseType> {
    prop_oneof![
        Just(SynapseType::Unipolar),
        Just(SynapseType::Bipolar),
        Just(SynapseType::Constant)
    ]
}

/// `Network::new` and both kernels: the neuron-major one (`new_small`, ≤ 64 neurons) and
/// the general one (`new_wide`, which unipolar and larger networks use).
fn check_same(genome: &Genome, rows: &[[f64; 6]]) -> Result<(), TestCaseError> {
    check_same_under(genome, NetworkReading::spec(), rows)
}

/// [`check_same`] under `reading`: `Network::with_reading` and both kernels (the
/// neuron-major one only where the reading steps as MODEL.md's §3, else it is the general
/// one) against the reference under the same reading.
fn check_same_under(
    genome: &Genome,
    reading: NetworkReading,
    rows: &[[f64; 6]],
) -> Result<(), TestCaseError> {
    check_reading(
        Network::with_reading(genome, reading),
        genome,
        reading,
        rows,
    )?;
    check_reading(Network::new_small(genome, reading), genome, reading, rows)?;
    check_reading(Network::new_wide(genome, reading), genome, reading, rows)
}

fn check_reading(
    mut fast: Network,
    genome: &Genome,
    reading: NetworkReading,
    rows: &[[f64; 6]],
) -> Result<(), TestCaseError> {
    let mut slow = Reference::with_reading(genome, reading);
    for (step, row) in rows.iter().enumerate() {
        let (f, s) = (fast.robot_step(row), slow.robot_step(row));
        prop_assert_eq!(
            f.mean_weight.to_bits(),
            s.mean_weight.to_bits(),
            "robot step {}",
            step
        );
        prop_assert_eq!(f, s, "robot step {}", step);
        let fast_m: Vec<u64> = nodes(genome.hidden.len())
            .map(|n| fast.membrane(n).unwrap().to_bits())
            .collect();
        let slow_m: Vec<u64> = slow.membranes().iter().map(|m| m.to_bits()).collect();
        prop_assert_eq!(fast_m, slow_m, "membranes after robot step {}", step);
        let fast_ls: Vec<u8> = nodes(genome.hidden.len())
            .map(|n| fast.ls(n).unwrap())
            .collect();
        prop_assert_eq!(&fast_ls[..], slow.ls(), "LS after robot step {}", step);
        let fast_w: Vec<u64> = fast.weights().map(|(_, _, w)| w.to_bits()).collect();
        let slow_w: Vec<u64> = slow.weights().iter().map(|w| w.to_bits()).collect();
        prop_assert_eq!(fast_w, slow_w, "weights after robot step {}", step);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

    /// Small and medium networks (one or a few bitset words), every density.
    #[test]
    fn fast_equals_reference(
        seed in any::<u64>(),
        synapse in synapse_type(),
        hidden in 1usize..=12,
        density in 0.0..=1.0f64,
        rows in proptest::collection::vec(input_row(), 1..12),
    ) {
        check_same(&random_genome(seed, synapse, hidden, density), &rows)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

    /// Under every reading of §1, §3.1 and §3.5 (`sites`, `input`, `coincidence`), small
    /// to wide networks (past the cache's one-word key at H > 24; under `sites=io` with
    /// input→output synapses at the reading's density) equal the reference built from the
    /// readings' definitions, in both kernels.
    #[test]
    fn fast_equals_reference_under_network_readings(
        seed in any::<u64>(),
        synapse in synapse_type(),
        reading in network_reading(),
        hidden in 1usize..=30,
        density in 0.0..=1.0f64,
        rows in proptest::collection::vec(input_row(), 1..12),
    ) {
        let g = genomes::random_genome(seed, synapse, hidden, density, reading.sites);
        check_same_under(&g, reading, &rows)?;
    }

    /// Under device models (`reading::device`, with every other reading), every
    /// constructor takes the device kernel and it equals the reference built from the
    /// models' definitions; with every model off the device kernel equals the others.
    #[test]
    fn device_kernel_equals_reference(
        seed in any::<u64>(),
        synapse in synapse_type(),
        reading in network_reading(),
        device in device_reading(),
        hidden in 1usize..=14,
        density in 0.0..=1.0f64,
        rows in proptest::collection::vec(input_row(), 1..12),
    ) {
        let reading = NetworkReading { device, ..reading };
        let g = genomes::random_genome(seed, synapse, hidden, density, reading.sites);
        check_same_under(&g, reading, &rows)?;
        check_reading(Network::new_device(&g, reading), &g, reading, &rows)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// Larger networks: many bitset words and delays up to H − 1 (a ring longer than 16).
    #[test]
    fn fast_equals_reference_large(
        seed in any::<u64>(),
        synapse in synapse_type(),
        hidden in 13usize..=40,
        density in 0.05..=0.9f64,
        rows in proptest::collection::vec(input_row(), 1..5),
    ) {
        check_same(&random_genome(seed, synapse, hidden, density), &rows)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    /// Up to the neuron-major kernel's limit (64 neurons = 56 hidden) and just past it
    /// (57, 58: `Network::new` takes the general kernel), sparse.
    #[test]
    fn fast_equals_reference_edge(
        seed in any::<u64>(),
        synapse in synapse_type(),
        hidden in 50usize..=58,
        density in 0.02..=0.15f64,
        rows in proptest::collection::vec(input_row(), 1..4),
    ) {
        check_same(&random_genome(seed, synapse, hidden, density), &rows)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    /// Delays past 63 (100–120 hidden neurons, so almost surely a hidden → hidden synapse
    /// 64 or more positions apart) with few synapses: at most 4 bitset words, but a ring
    /// longer than the fixed-word step's 64 slots, so the general step.
    #[test]
    fn fast_equals_reference_long_delays(
        seed in any::<u64>(),
        synapse in synapse_type(),
        hidden in 100usize..=120,
        density in 0.004..=0.015f64,
        rows in proptest::collection::vec(input_row(), 1..4),
    ) {
        check_same(&random_genome(seed, synapse, hidden, density), &rows)?;
    }
}

/// Unipolar neurons whose input sums do not fit the cache's one-word key (more than 32
/// incoming synapses, so summed uncached) next to ones that do, on both sides of the
/// 64-synapse window, with inputs that make the LRS toggle: every reading equals the
/// reference's.
#[test]
fn unipolar_neurons_past_the_cache_key_sum_as_the_reference() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for (hidden, density) in [(28, 0.95), (40, 0.9)] {
        let g = random_genome(hidden as u64, SynapseType::Unipolar, hidden, density);
        let rows: Vec<[f64; 6]> = (0..12)
            .map(|_| std::array::from_fn(|_| rng.random()))
            .collect();
        check_same(&g, &rows).unwrap_or_else(|e| panic!("H = {hidden}: {e}"));
    }
}

/// Bipolar weights driven to both bounds: 400 robot steps of random inputs take weights
/// from 0.5 to exactly 1.0 and exactly 0.0, where a further step in the same direction
/// changes nothing (§3.5's clamp). Every reading equals the reference's at every step, and
/// the run is checked to have put weights of both an excitatory and an inhibitory
/// presynaptic neuron at each bound (the fast kernel steps those four cases apart).
#[test]
fn bipolar_weights_at_their_bounds_step_as_the_reference() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let (mut at_one, mut at_zero) = ([false; 2], [false; 2]);
    for seed in 0..3 {
        let g = random_genome(seed, SynapseType::Bipolar, 9, 0.6);
        let rows: Vec<[f64; 6]> = (0..400)
            .map(|_| std::array::from_fn(|_| rng.random()))
            .collect();
        check_same(&g, &rows).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let mut net = Network::new(&g);
        for row in &rows {
            net.robot_step(row);
        }
        for (from, _, w) in net.weights() {
            let excitatory = match from {
                NodeRef::Hidden(p) => g.hidden[p as usize].excitatory,
                _ => true,
            };
            at_one[usize::from(excitatory)] |= w == 1.0;
            at_zero[usize::from(excitatory)] |= w == 0.0;
        }
    }
    assert_eq!(
        (at_one, at_zero),
        ([true; 2], [true; 2]),
        "weights at 1 and at 0, [inhibitory, excitatory]"
    );
}

/// §3 "reset only at the start of a trial": after reset a network behaves like a new one.
#[test]
fn section3_reset_restores_trial_start() {
    for synapse in SynapseType::ALL {
        let g = random_genome(7, synapse, 9, 0.5);
        let rows = [
            [0.2, 0.9, 0.0, 1.0, 0.5, 0.31],
            [0.7, 0.1, 0.4, 0.0, 0.0, 1.0],
        ];
        let mut net = Network::new(&g);
        let first: Vec<_> = rows.iter().map(|r| net.robot_step(r)).collect();
        net.reset();
        let again: Vec<_> = rows.iter().map(|r| net.robot_step(r)).collect();
        assert_eq!(first, again, "{synapse}");
    }
}

/// A run that skips the weight statistics (`robot_step_counts`, the evolver's unrecorded
/// trials) steps the same network: the same counts at every step, and the statistics
/// asked for at the end are those of a run that reported every step.
#[test]
fn counts_only_steps_the_same_network() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for synapse in SynapseType::ALL {
        for seed in 0..4 {
            let g = random_genome(seed, synapse, 9, 0.5);
            let (mut reported, mut counted) = (Network::new(&g), Network::new(&g));
            let (mut changes, mut last) = (0, None);
            for _ in 0..200 {
                let row: [f64; 6] = std::array::from_fn(|_| rng.random());
                let (r, c) = (reported.robot_step(&row), counted.robot_step_counts(&row));
                assert_eq!(
                    (r.action, r.output_spikes, r.weight_changes),
                    (c.action, c.output_spikes, c.weight_changes),
                    "{synapse} seed {seed}"
                );
                changes += c.weight_changes;
                last = Some(r);
            }
            let last = last.expect("200 steps");
            let (mean, lrs) = counted.weight_stats();
            assert_eq!(
                (mean.to_bits(), lrs),
                (last.mean_weight.to_bits(), last.lrs_synapses),
                "{synapse} seed {seed}"
            );
            assert_eq!(
                counted.robot_step(&[0.5; 6]),
                reported.robot_step(&[0.5; 6])
            );
            if synapse != SynapseType::Constant {
                assert!(changes > 0, "{synapse} seed {seed}: the weights moved");
            }
        }
    }
}

/// `sites=io` on a made-up genome: both outputs take input→output synapses (i0→o0, i0→o1,
/// i3→o1) beside hidden→output ones (an inhibitory h1 into o1), for each synapse type.
/// Both kernels equal the reference to the bit under `sites=io` alone and combined with the
/// other network readings; the input→output synapses are stepped (they are in the network,
/// and a plastic one's weight moves); and under `sites=no-io` the same genome loses exactly
/// them.
#[test]
fn input_to_output_synapses_step_as_the_reference() {
    let connections = r#"[{"from":"i0","to":"h0","weight":0.7},{"from":"i2","to":"h1","weight":0.9},
        {"from":"h0","to":"h1","weight":0.4},{"from":"h0","to":"o0","weight":0.3},
        {"from":"h1","to":"o1","weight":0.8},{"from":"i0","to":"o0","weight":0.6},
        {"from":"i0","to":"o1","weight":0.2},{"from":"i3","to":"o1","weight":1}]"#;
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let rows: Vec<[f64; 6]> = (0..300)
        .map(|_| std::array::from_fn(|_| rng.random()))
        .collect();
    let io = NetworkReading {
        sites: SiteRule::Io,
        ..NetworkReading::spec()
    };
    let io_mean: NetworkReading = "sites=io,input=mean-in,coincidence=consecutive"
        .parse()
        .unwrap();
    let io_pairs = [
        (NodeRef::Input(0), NodeRef::Output(0)),
        (NodeRef::Input(0), NodeRef::Output(1)),
        (NodeRef::Input(3), NodeRef::Output(1)),
    ];
    for synapse in SynapseType::ALL {
        let text = format!(
            r#"{{"version":1,"synapse":"{synapse}","hidden":[{{"excitatory":true}},{{"excitatory":false}}],
            "connections":{connections},"rates":{{"mu":0,"tau":0,"omega":0,"psi":0}}}}"#
        );
        let g = Genome::from_json(&text, SiteRule::Io).unwrap();
        for reading in [io, io_mean] {
            check_same_under(&g, reading, &rows)
                .unwrap_or_else(|e| panic!("{synapse} {reading}: {e}"));
        }
        let mut net = Network::with_reading(&g, io);
        assert_eq!(net.synapse_count(), 8, "{synapse}");
        let start: Vec<f64> = io_pairs
            .iter()
            .map(|&(f, t)| net.weight(f, t).unwrap())
            .collect();
        for row in &rows {
            net.robot_step(row);
        }
        if synapse != SynapseType::Constant {
            let moved = io_pairs
                .iter()
                .zip(&start)
                .any(|(&(f, t), &w)| net.weight(f, t) != Some(w));
            assert!(moved, "{synapse}: an input→output weight moved");
        }
        let no_io = Network::with_reading(&g, NetworkReading::spec());
        assert_eq!(no_io.synapse_count(), 5, "{synapse}");
        assert!(io_pairs.iter().all(|&(f, t)| no_io.weight(f, t).is_none()));
    }
}
