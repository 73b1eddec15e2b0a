//! Random genomes for the kernels' equivalence tests (`equivalence.rs`, `lanes.rs`): one
//! generator, so both suites draw the same genomes from the same seeds.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use snn_network::genome::{
    sites, Connection, Genome, HiddenNeuron, NodeRef, Rates, SiteRule, SynapseType,
};

/// A random valid genome over the sites of `rule`, each occupied with P = `density`.
pub fn random_genome(
    seed: u64,
    synapse: SynapseType,
    hidden: usize,
    density: f64,
    rule: SiteRule,
) -> Genome {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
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
        rates: Rates {
            mu: 0.1,
            tau: 0.1,
            omega: 0.1,
            psi: 0.1,
        },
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
