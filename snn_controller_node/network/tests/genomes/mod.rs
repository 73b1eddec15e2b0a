//! Random genomes and network readings for the kernels' tests and the network bench
//! (`equivalence.rs`, `lanes.rs`, `no_alloc.rs`, `benches/network.rs`): one generator of
//! each, so every suite draws the same cases from the same seeds.

use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use snn_network::genome::{
    sites, Connection, Genome, HiddenNeuron, NodeRef, Rates, SiteRule, SynapseType,
};
use snn_network::reading::device::{DeviceReading, Magnitude, SwitchThreshold};
use snn_network::reading::{CoincidenceRule, InputRule, NetworkReading};

/// The rates every random genome carries (μ = τ = ω = ψ = 0.1).
pub const RATES: Rates = Rates {
    mu: 0.1,
    tau: 0.1,
    omega: 0.1,
    psi: 0.1,
};

/// A random valid genome over the sites of `rule`, each occupied with P = `density`.
pub fn random_genome(
    seed: u64,
    synapse: SynapseType,
    hidden: usize,
    density: f64,
    rule: SiteRule,
) -> Genome {
    random_genome_from(
        &mut ChaCha8Rng::seed_from_u64(seed),
        synapse,
        hidden,
        density,
        rule,
    )
}

/// [`random_genome`] drawn from an RNG the caller goes on using (the network bench draws
/// its inputs from the same stream): each hidden neuron's sign, then each site in
/// [`sites`] order, occupied with P = `density` and then its weight.
pub fn random_genome_from(
    rng: &mut ChaCha8Rng,
    synapse: SynapseType,
    hidden: usize,
    density: f64,
    rule: SiteRule,
) -> Genome {
    let hidden_neurons = (0..hidden)
        .map(|_| HiddenNeuron {
            excitatory: rng.random_bool(0.5),
        })
        .collect();
    let mut connections = Vec::new();
    for (from, to) in sites(hidden, rule) {
        if rng.random_bool(density) {
            let weight = rng.random::<f64>();
            connections.push(Connection { from, to, weight });
        }
    }
    let g = Genome {
        synapse,
        hidden: hidden_neurons,
        connections,
        rates: RATES,
    };
    g.validate(rule).expect("random genome is valid");
    g
}

/// Every node of a network with `hidden` hidden neurons, inputs first.
pub fn nodes(hidden: usize) -> impl Iterator<Item = NodeRef> {
    (0..6u8)
        .map(NodeRef::Input)
        .chain((0..hidden as u16).map(NodeRef::Hidden))
        .chain((0..2u8).map(NodeRef::Output))
}

/// Every network reading (§1's sites, §3.1's input, §3.5's coincidence), drawn evenly.
pub fn network_reading() -> impl Strategy<Value = NetworkReading> {
    let input = prop_oneof![
        Just(InputRule::Sum),
        Just(InputRule::MeanIn),
        Just(InputRule::MeanArrived)
    ];
    let coincidence = prop_oneof![
        Just(CoincidenceRule::Any),
        Just(CoincidenceRule::Consecutive)
    ];
    let sites = prop_oneof![Just(SiteRule::NoIo), Just(SiteRule::Io)];
    (input, coincidence, sites).prop_map(|(input, coincidence, sites)| NetworkReading {
        input,
        coincidence,
        sites,
        device: DeviceReading::default(),
    })
}

/// Device models (`snn_network::reading::device`): each model off or on with a value
/// from a small set (so that cases hit zero spreads, full shares and the extremes), and a
/// seed.
pub fn device_reading() -> impl Strategy<Value = DeviceReading> {
    let sigma = prop_oneof![Just(0.0), Just(0.05), Just(0.5), 0.0..=1.0f64];
    let share = prop_oneof![Just(0.0), Just(1.0), 0.0..=0.5f64];
    let levels = prop_oneof![
        Just(None),
        Just(Some(2)),
        Just(Some(16)),
        (2u32..=1001u32).prop_map(Some)
    ];
    let sn = prop_oneof![
        Just(SwitchThreshold::Fixed(4)),
        (1u8..=8).prop_map(SwitchThreshold::Fixed),
        (1u8..=4, 0u8..=4).prop_map(|(lo, n)| SwitchThreshold::Drawn(lo, lo + n)),
    ];
    (
        (sigma.clone(), sigma),
        (share.clone(), share),
        levels,
        sn,
        any::<u64>(),
    )
        .prop_map(|((d2d, c2c), (lrs, hrs), levels, sn, seed)| {
            let m = |x: f64| Magnitude::new(x).expect("a finite share or σ ≥ 0");
            DeviceReading {
                d2d: m(d2d),
                c2c: m(c2c),
                stuck_lrs: m(lrs),
                // The two shares add up to at most every device.
                stuck_hrs: m(hrs.min(1.0 - lrs)),
                levels,
                sn,
                seed,
            }
        })
}
