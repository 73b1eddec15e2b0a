//! Tests of random genomes and mutation (MODEL.md §8, §8a).

use super::*;
use crate::seeds::experiment_rng;
use proptest::prelude::*;
use snn_controller_node::genome::NodeRef::{Hidden, Input, Output};

fn genome(
    synapse: SynapseType,
    hidden: usize,
    sites: &[(NodeRef, NodeRef)],
    rates: Rates,
) -> Genome {
    Genome {
        synapse,
        hidden: vec![HiddenNeuron { excitatory: true }; hidden],
        connections: sites
            .iter()
            .map(|&(from, to)| Connection {
                from,
                to,
                weight: 0.9,
            })
            .collect(),
        rates,
    }
}

const ZERO: Rates = Rates {
    mu: 0.0,
    tau: 0.0,
    omega: 0.0,
    psi: 0.0,
};

fn pairs(g: &Genome) -> Vec<(NodeRef, NodeRef)> {
    g.connections.iter().map(|c| (c.from, c.to)).collect()
}

/// §1, §8: a random genome has H = 9, rates in [0, 0.5], and about half of its 9 types
/// excitatory and half of its 6·9 + 9·8 + 2·9 = 144 sites occupied.
#[test]
fn random_genomes_follow_the_creation_probabilities() {
    let mut rng = experiment_rng(3);
    let (mut occupied, mut excitatory, mut rate_sum) = (0usize, 0usize, 0.0);
    let n = 400;
    for _ in 0..n {
        let g = random_genome(SynapseType::Constant, &mut rng);
        assert_eq!(g.hidden_count(), 9);
        assert_eq!(site_count(9), 144);
        g.validate().unwrap();
        occupied += g.connections.len();
        excitatory += g.hidden.iter().filter(|h| h.excitatory).count();
        for r in [g.rates.mu, g.rates.tau, g.rates.omega, g.rates.psi] {
            assert!((0.0..=INITIAL_RATE_MAX).contains(&r));
            rate_sum += r;
        }
    }
    let occupancy = occupied as f64 / (n * 144) as f64;
    let excitatory = excitatory as f64 / (n * 9) as f64;
    let rate_mean = rate_sum / (n * 4) as f64;
    assert!((occupancy - 0.5).abs() < 0.01, "occupancy {occupancy}");
    assert!((excitatory - 0.5).abs() < 0.03, "excitatory {excitatory}");
    assert!((rate_mean - 0.25).abs() < 0.01, "rate mean {rate_mean}");
}

/// §2, §8: memristive genomes store the trial-start weight (0.9 / 0.5); constant ones a
/// drawn U[0, 1] weight.
#[test]
fn stored_weights_by_synapse_type() {
    let mut rng = experiment_rng(4);
    let u = random_genome(SynapseType::Unipolar, &mut rng);
    assert!(u.connections.iter().all(|c| c.weight == 0.9));
    let b = random_genome(SynapseType::Bipolar, &mut rng);
    assert!(b.connections.iter().all(|c| c.weight == 0.5));
    let c = random_genome(SynapseType::Constant, &mut rng);
    let distinct: std::collections::BTreeSet<u64> =
        c.connections.iter().map(|c| c.weight.to_bits()).collect();
    assert!(distinct.len() > c.connections.len() / 2);
}

/// §8: rates of 0 stay 0 under r·exp(N(0,1)), so nothing else can change either.
#[test]
fn zero_rates_leave_the_genome_unchanged() {
    let mut rng = experiment_rng(5);
    let mut g = random_genome(SynapseType::Constant, &mut rng);
    g.rates = ZERO;
    let before = g.clone();
    for _ in 0..50 {
        assert_eq!(mutate(&mut g, NodeRule::Text, &mut rng), NodeEvent::None);
    }
    assert_eq!(g, before);
}

/// §8 step 3: removing hidden neuron 1 of 3 drops its connections and renumbers h2 → h1.
#[test]
fn removing_a_neuron_renumbers_positions() {
    let mut g = genome(
        SynapseType::Unipolar,
        3,
        &[
            (Input(0), Hidden(0)),
            (Hidden(0), Hidden(2)),
            (Hidden(2), Hidden(1)),
            (Hidden(1), Output(0)),
            (Hidden(2), Output(1)),
        ],
        ZERO,
    );
    remove_neuron(&mut g, 1);
    assert_eq!(g.hidden_count(), 2);
    assert_eq!(
        pairs(&g),
        vec![
            (Input(0), Hidden(0)),
            (Hidden(0), Hidden(1)),
            (Hidden(1), Output(1))
        ]
    );
    g.validate().unwrap();
}

/// §8 step 3: inserting at position 0 shifts h0, h1 to h1, h2; every other new
/// connection touches the new h0.
#[test]
fn adding_a_neuron_renumbers_positions() {
    let mut rng = experiment_rng(6);
    for _ in 0..20 {
        let mut g = genome(
            SynapseType::Unipolar,
            2,
            &[(Hidden(0), Hidden(1)), (Hidden(1), Output(1))],
            ZERO,
        );
        add_neuron(&mut g, 0, &mut rng);
        assert_eq!(g.hidden_count(), 3);
        g.validate().unwrap();
        let p = pairs(&g);
        assert!(p.contains(&(Hidden(1), Hidden(2))));
        assert!(p.contains(&(Hidden(2), Output(1))));
        let new: Vec<_> = p
            .iter()
            .filter(|&&(f, t)| f == Hidden(0) || t == Hidden(0))
            .collect();
        assert_eq!(new.len(), p.len() - 2);
    }
}

fn node_events(rule: NodeRule, omega: f64, hidden: usize, n: usize) -> (usize, usize, usize) {
    let mut rng = experiment_rng(7);
    let (mut added, mut removed, mut refused) = (0, 0, 0);
    for _ in 0..n {
        let mut g = genome(
            SynapseType::Unipolar,
            hidden,
            &[],
            Rates {
                mu: 0.0,
                tau: 0.0,
                omega,
                psi: 1.0,
            },
        );
        match mutate(&mut g, rule, &mut rng) {
            NodeEvent::Added(_) => added += 1,
            NodeEvent::Removed(_) => removed += 1,
            NodeEvent::Refused => refused += 1,
            NodeEvent::None => {}
        }
        assert!(g.hidden_count() >= 1);
    }
    (added, removed, refused)
}

/// §8a: under node_rule "text" an event adds or removes with equal probability, whatever ω.
#[test]
fn text_rule_is_equiprobable() {
    let (added, removed, _) = node_events(NodeRule::Text, 0.0, 5, 2000);
    let share = added as f64 / (added + removed) as f64;
    assert!((share - 0.5).abs() < 0.04, "share of additions {share}");
}

/// §8a: under node_rule "tables" ω is P(add): ω = 0 stays 0 after mutation, so every
/// event is a removal; at H = 1 each of those removals is refused.
#[test]
fn tables_rule_uses_omega() {
    let (added, removed, refused) = node_events(NodeRule::Tables, 0.0, 5, 500);
    assert_eq!(added, 0);
    assert!(removed > 100);
    assert_eq!(refused, 0);
    let (added, removed, refused) = node_events(NodeRule::Tables, 0.0, 1, 500);
    assert_eq!((added, removed), (0, 0));
    assert!(refused > 100);
}

proptest! {
    /// §8 invariants: after any number of mutations the genome validates (legal, unique
    /// sites), H ≥ 1, weights and rates lie in [0, 1], connections are in canonical order.
    #[test]
    fn mutation_keeps_genomes_valid(seed in any::<u64>(), synapse in 0usize..3, steps in 1usize..40, tables in any::<bool>()) {
        let synapse = SynapseType::ALL[synapse];
        let rule = if tables { NodeRule::Tables } else { NodeRule::Text };
        let mut rng = experiment_rng(seed);
        let mut g = random_genome(synapse, &mut rng);
        for _ in 0..steps {
            mutate(&mut g, rule, &mut rng);
            prop_assert!(g.validate().is_ok(), "{:?}", g.validate());
            prop_assert!(g.hidden_count() >= 1);
            let h = g.hidden_count();
            let idx: Vec<usize> = g.connections.iter().map(|c| site_index(c.from, c.to, h).unwrap()).collect();
            prop_assert!(idx.windows(2).all(|w| w[0] < w[1]));
            for c in &g.connections {
                prop_assert!((0.0..=1.0).contains(&c.weight));
                if synapse != SynapseType::Constant {
                    prop_assert_eq!(c.weight, stored_weight(synapse));
                }
            }
            let r = g.rates;
            for v in [r.mu, r.tau, r.omega, r.psi] {
                prop_assert!((0.0..=1.0).contains(&v));
            }
        }
    }
}
