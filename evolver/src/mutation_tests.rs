//! Tests of random genomes and mutation (MODEL.md §8, §8a).

use super::*;
use crate::seeds::experiment_rng;
use proptest::prelude::*;
use snn_network::genome::NodeRef::{Hidden, Input, Output};
use snn_network::genome::SiteRule;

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
        let g = random_genome(SynapseType::Constant, SiteRule::NoIo, &mut rng);
        assert_eq!(g.hidden_count(), 9);
        assert_eq!(site_count(9, SiteRule::NoIo), 144);
        g.validate(SiteRule::NoIo).unwrap();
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
    let u = random_genome(SynapseType::Unipolar, SiteRule::NoIo, &mut rng);
    assert!(u.connections.iter().all(|c| c.weight == 0.9));
    let b = random_genome(SynapseType::Bipolar, SiteRule::NoIo, &mut rng);
    assert!(b.connections.iter().all(|c| c.weight == 0.5));
    let c = random_genome(SynapseType::Constant, SiteRule::NoIo, &mut rng);
    let distinct: std::collections::BTreeSet<u64> =
        c.connections.iter().map(|c| c.weight.to_bits()).collect();
    assert!(distinct.len() > c.connections.len() / 2);
}

/// §8: rates of 0 stay 0 under r·exp(N(0,1)), so nothing else can change either.
#[test]
fn zero_rates_leave_the_genome_unchanged() {
    let mut rng = experiment_rng(5);
    let mut g = random_genome(SynapseType::Constant, SiteRule::NoIo, &mut rng);
    g.rates = ZERO;
    let before = g.clone();
    for _ in 0..50 {
        assert_eq!(
            mutate(&mut g, NodeRule::Text, SiteRule::NoIo, &mut rng),
            NodeEvent::None
        );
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
    g.validate(SiteRule::NoIo).unwrap();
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
        g.validate(SiteRule::NoIo).unwrap();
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
        match mutate(&mut g, rule, SiteRule::NoIo, &mut rng) {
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
    /// sites, under either `sites` rule), H ≥ 1, weights and rates lie in [0, 1], connections are in canonical order.
    #[test]
    fn mutation_keeps_genomes_valid(seed in any::<u64>(), synapse in 0usize..3, steps in 1usize..40, tables in any::<bool>(), io in any::<bool>()) {
        let synapse = SynapseType::ALL[synapse];
        let rule = if tables { NodeRule::Tables } else { NodeRule::Text };
        let sites = if io { SiteRule::Io } else { SiteRule::NoIo };
        let mut rng = experiment_rng(seed);
        let mut g = random_genome(synapse, sites, &mut rng);
        for _ in 0..steps {
            mutate(&mut g, rule, sites, &mut rng);
            prop_assert!(g.validate(sites).is_ok(), "{:?}", g.validate(sites));
            prop_assert!(g.hidden_count() >= 1);
            let h = g.hidden_count();
            let idx: Vec<usize> = g.connections.iter().map(|c| site_index(c.from, c.to, h, sites).unwrap()).collect();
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

/// FNV-1a over the JSON of a genome after creation and after each of 150 mutations, for
/// seeds 0–1, every synapse type and both node rules, under `sites=no-io`.
fn no_io_digest() -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |text: &str| {
        for b in text.bytes() {
            hash ^= u64::from(b);
            hash = hash.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for seed in 0..2 {
        for synapse in SynapseType::ALL {
            for rule in [NodeRule::Text, NodeRule::Tables] {
                let mut rng = experiment_rng(seed);
                let mut g = random_genome(synapse, SiteRule::NoIo, &mut rng);
                eat(&g.to_json());
                for _ in 0..150 {
                    mutate(&mut g, rule, SiteRule::NoIo, &mut rng);
                    eat(&g.to_json());
                }
            }
        }
    }
    hash
}

/// Under `sites=no-io` creation and mutation draw exactly as before the reading existed:
/// the digest of 1812 genomes is the one the code before `sites` gave (the same loop, run
/// on that code).
#[test]
fn no_io_creation_and_mutation_are_unchanged() {
    assert_eq!(no_io_digest(), NO_IO_DIGEST);
}

/// [`no_io_digest`] as the code before the reading `sites` computed it.
const NO_IO_DIGEST: u64 = 7_879_865_234_415_141_805;

/// Generation 0 of committed runs (`results/runs`, made before the reading `sites`): its
/// genomes re-created under `sites=no-io` give the figures of the run's first
/// `generations.csv` row that depend on the genomes only (nodes, connectivity, rates), to
/// the bit.
#[test]
fn committed_generation_0_is_recreated_under_no_io() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../results/runs");
    for run in [
        "phototaxis-bipolar-00",
        "phototaxis-constant-00",
        "tmaze-unipolar-00",
    ] {
        let folder = root.join(run);
        let summary = std::fs::read_to_string(folder.join("summary.json")).unwrap();
        let summary: serde_json::Value = serde_json::from_str(&summary).unwrap();
        let config = &summary["config"];
        let seed = config["seed"].as_u64().unwrap();
        let synapse: SynapseType = config["synapse"].as_str().unwrap().parse().unwrap();
        let population = config["population"].as_u64().unwrap() as usize;
        let csv = std::fs::read_to_string(folder.join("generations.csv")).unwrap();
        let rows = crate::generations_csv::parse(&csv).unwrap();
        let row0 = &rows[0];
        let (genomes, _) = crate::ga::initial_genomes(synapse, SiteRule::NoIo, population, seed);
        let n = genomes.len() as f64;
        let mean = |f: &dyn Fn(&Genome) -> f64| genomes.iter().map(f).sum::<f64>() / n;
        let got = [
            mean(&|g| g.node_count() as f64),
            mean(&|g| g.connectivity_percent(SiteRule::NoIo)),
            mean(&|g| g.rates.mu),
            mean(&|g| g.rates.tau),
            mean(&|g| g.rates.omega),
            mean(&|g| g.rates.psi),
        ];
        let want = [
            row0.nodes_mean,
            row0.connectivity_mean,
            row0.mu_mean,
            row0.tau_mean,
            row0.omega_mean,
            row0.psi_mean,
        ];
        assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{run}");
    }
}

fn io_sites(g: &Genome) -> Vec<(NodeRef, NodeRef)> {
    pairs(g)
        .into_iter()
        .filter(|p| matches!(p, (Input(_), Output(_))))
        .collect()
}

/// `sites=io`: the 12 input→output sites are drawn after MODEL.md's, so a random genome
/// is the `no-io` one from the same seed plus its input→output connections (about half of
/// the 12), and one mutation flips MODEL.md's sites as under `no-io` before it flips any
/// input→output one.
#[test]
fn io_sites_are_drawn_after_model_sites() {
    let (mut io_total, n) = (0, 200);
    for seed in 0..n {
        for synapse in SynapseType::ALL {
            let no_io = random_genome(synapse, SiteRule::NoIo, &mut experiment_rng(seed));
            let io = random_genome(synapse, SiteRule::Io, &mut experiment_rng(seed));
            io.validate(SiteRule::Io).unwrap();
            io_total += io_sites(&io).len();
            let mut rest = io.clone();
            rest.connections
                .retain(|c| !matches!((c.from, c.to), (Input(_), Output(_))));
            assert_eq!(rest, no_io, "seed {seed} {synapse}");
            if !io_sites(&io).is_empty() {
                assert!(
                    no_io.validate(SiteRule::NoIo).is_ok() && io.validate(SiteRule::NoIo).is_err()
                );
            }
            // One mutation from the same generator state.
            let (mut a, mut b) = (no_io.clone(), rest.clone());
            let (mut ra, mut rb) = (experiment_rng(1000 + seed), experiment_rng(1000 + seed));
            let ea = mutate(&mut a, NodeRule::Text, SiteRule::NoIo, &mut ra);
            let eb = mutate(&mut b, NodeRule::Text, SiteRule::Io, &mut rb);
            assert_eq!(ea, eb);
            b.connections
                .retain(|c| !matches!((c.from, c.to), (Input(_), Output(_))));
            assert_eq!(a, b, "seed {seed} {synapse}: MODEL.md's sites flip alike");
        }
    }
    let share = io_total as f64 / (n as f64 * 3.0 * 12.0);
    assert!((share - 0.5).abs() < 0.03, "input→output occupancy {share}");
}

/// `sites=io`: mutation adds and removes input→output connections (τ draws over them as
/// over every site), and under `sites=no-io` never makes one.
#[test]
fn io_mutation_adds_and_removes_input_to_output_connections() {
    let rates = Rates {
        mu: 0.0,
        tau: 0.6,
        omega: 0.0,
        psi: 0.0,
    };
    let start = genome(
        SynapseType::Bipolar,
        1,
        &[
            (Input(0), Hidden(0)),
            (Hidden(0), Output(0)),
            (Input(0), Output(0)),
        ],
        rates,
    );
    start.validate(SiteRule::Io).unwrap();
    let (mut removed, mut added) = (false, false);
    for seed in 0..40 {
        let mut g = start.clone();
        mutate(
            &mut g,
            NodeRule::Text,
            SiteRule::Io,
            &mut experiment_rng(seed),
        );
        g.validate(SiteRule::Io).unwrap();
        let io = io_sites(&g);
        removed |= !io.contains(&(Input(0), Output(0)));
        added |= io.iter().any(|&p| p != (Input(0), Output(0)));
        let mut plain = start.clone();
        plain
            .connections
            .retain(|c| c.from != Input(0) || c.to != Output(0));
        mutate(
            &mut plain,
            NodeRule::Text,
            SiteRule::NoIo,
            &mut experiment_rng(seed),
        );
        assert!(io_sites(&plain).is_empty(), "no-io makes none");
    }
    assert!(removed && added, "removed {removed}, added {added}");
}
