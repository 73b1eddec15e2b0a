//! Random genomes and mutation (MODEL.md §8, §8a).
//!
//! All draws come from the generator passed in, in a fixed order, so an experiment is
//! reproducible from its seed (§10). The order of draws is part of the behaviour:
//!
//! - [`random_genome`]: the four rates μ, τ, ω, ψ (each U[0, 0.5]); then each of the 9 hidden
//!   neurons' types (excitatory with P = 0.5); then, for every legal site in canonical order
//!   (`snn_network::genome::sites`), one occupancy draw (P = 0.5) and, for constant
//!   synapses only, if occupied, one weight draw U[0, 1].
//! - [`mutate`]: exactly the order of §8 (see its doc).
//!
//! Which sites are legal is the reading `sites` ([`SiteRule`]). Under `sites=io` the 12
//! input→output sites come last in the canonical order (i0→o0, i0→o1, i1→o0, …, i5→o1), so
//! their draws follow all of MODEL.md's sites' draws in both orders above; under `no-io`
//! every draw is the one MODEL.md's code made. A new hidden neuron's sites never include
//! them, so the node event draws the same under both rules.
//!
//! Weights of unipolar and bipolar connections are not used by the network (their trial-start
//! weight is fixed by §2) and are never mutated; they are stored as that trial-start weight,
//! 0.9 and 0.5 ([`stored_weight`]), so a genome file shows what the network starts with.

use std::fmt;
use std::str::FromStr;

use rand::Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};
use snn_network::genome::{
    site_count, site_index, sites, Connection, Genome, HiddenNeuron, NodeRef, Rates, SiteRule,
    SynapseType, MAX_HIDDEN,
};

/// Hidden neurons of a random genome (MODEL.md §1).
pub const INITIAL_HIDDEN: usize = 9;
/// Probability that a site holds a connection at creation, and that a new neuron's site does.
pub const SITE_PROBABILITY: f64 = 0.5;
/// Upper bound of the initial rates, drawn U[0, 0.5] (§8).
pub const INITIAL_RATE_MAX: f64 = 0.5;
/// Half-width of the constant-weight perturbation U[−0.1, 0.1] (§8 step 2).
pub const WEIGHT_STEP: f64 = 0.1;

/// How the node event decides between adding and removing a hidden neuron (MODEL.md §8a).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NodeRule {
    /// The paper's text: the event adds or removes with equal probability (the default).
    #[default]
    Text,
    /// The tables' names: ω is the probability that the event is an addition.
    Tables,
}

impl NodeRule {
    /// The command-line / JSON spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            NodeRule::Text => "text",
            NodeRule::Tables => "tables",
        }
    }
}

impl fmt::Display for NodeRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for NodeRule {
    type Err = crate::EvolverError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "text" => Ok(NodeRule::Text),
            "tables" => Ok(NodeRule::Tables),
            _ => Err(crate::EvolverError::Parse {
                what: "node rule",
                text: s.to_owned(),
                expected: "text or tables",
            }),
        }
    }
}

/// What the node event of one mutation did (§8 step 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeEvent {
    /// ψ did not fire.
    None,
    /// A neuron was inserted at this position.
    Added(usize),
    /// The neuron at this position was removed.
    Removed(usize),
    /// The event fired but could not act: removal at H = 1, or addition at `MAX_HIDDEN`.
    Refused,
}

/// The weight stored for a new connection of a memristive genome: its trial-start weight
/// (§2: unipolar 0.9, bipolar 0.5). Constant connections draw theirs instead.
pub fn stored_weight(synapse: SynapseType) -> f64 {
    match synapse {
        SynapseType::Unipolar => 0.9,
        SynapseType::Bipolar | SynapseType::Constant => 0.5,
    }
}

fn new_weight(synapse: SynapseType, rng: &mut impl Rng) -> f64 {
    match synapse {
        SynapseType::Constant => rng.random::<f64>(),
        other => stored_weight(other),
    }
}

/// A random genome of generation 0 (§1, §8): H = 9, each hidden neuron excitatory with
/// P = 0.5, each site legal under `sites` occupied with P = 0.5, constant weights U[0, 1],
/// rates U[0, 0.5].
///
/// ```
/// use evolver::{mutation::random_genome, seeds::experiment_rng};
/// use snn_network::genome::{SiteRule, SynapseType};
/// let g = random_genome(SynapseType::Constant, SiteRule::NoIo, &mut experiment_rng(1));
/// assert_eq!(g.hidden_count(), 9);
/// assert!(g.validate(SiteRule::NoIo).is_ok());
/// ```
pub fn random_genome(synapse: SynapseType, sites_rule: SiteRule, rng: &mut impl Rng) -> Genome {
    let mut rate = || rng.random::<f64>() * INITIAL_RATE_MAX;
    let rates = Rates {
        mu: rate(),
        tau: rate(),
        omega: rate(),
        psi: rate(),
    };
    let hidden: Vec<HiddenNeuron> = (0..INITIAL_HIDDEN)
        .map(|_| HiddenNeuron {
            excitatory: rng.random_bool(0.5),
        })
        .collect();
    let mut connections = Vec::new();
    for (from, to) in sites(INITIAL_HIDDEN, sites_rule) {
        if rng.random_bool(SITE_PROBABILITY) {
            connections.push(Connection {
                from,
                to,
                weight: new_weight(synapse, rng),
            });
        }
    }
    Genome {
        synapse,
        hidden,
        connections,
        rates,
    }
}

/// Mutates a child copied from its parent, in the order of §8:
///
/// 1. each rate μ, τ, ω, ψ (in that order) r ← r·exp(N(0, 1)), clamped to [0, 1];
/// 2. constant synapses only: for each connection in canonical order, if U < μ,
///    w ← w + U[−0.1, 0.1], clamped to [0, 1];
/// 3. node event: one draw U < ψ; if it fires, one draw chooses add or remove (add if
///    U < 0.5 under [`NodeRule::Text`], if U < ω under [`NodeRule::Tables`]); an addition
///    inserts at a uniform position 0..=H a neuron of random type whose sites (canonical
///    order) are each occupied with P = 0.5; a removal deletes a uniform hidden neuron and
///    its connections. Positions are renumbered. A removal at H = 1 is refused (H never
///    drops below 1), as is an addition at `MAX_HIDDEN`;
/// 4. for every site legal under `sites` in canonical order (after the node event), if
///    U < τ the site is flipped: a vacant site gets a connection (constant: weight
///    U[0, 1]), an occupied one loses it.
///
/// The genome must be valid under `sites` on entry (every genome this crate makes is); it
/// is valid on exit, with connections in canonical order. Returns what the node event did.
pub fn mutate(
    genome: &mut Genome,
    rule: NodeRule,
    sites_rule: SiteRule,
    rng: &mut impl Rng,
) -> NodeEvent {
    // 1. Self-adaptive rates.
    let r = &mut genome.rates;
    for rate in [&mut r.mu, &mut r.tau, &mut r.omega, &mut r.psi] {
        let z: f64 = rng.sample(StandardNormal);
        *rate = (*rate * z.exp()).clamp(0.0, 1.0);
    }
    genome.sort_connections();

    // 2. Constant weights.
    if genome.synapse == SynapseType::Constant {
        let mu = genome.rates.mu;
        for c in &mut genome.connections {
            if rng.random::<f64>() < mu {
                let delta = rng.random_range(-WEIGHT_STEP..=WEIGHT_STEP);
                c.weight = (c.weight + delta).clamp(0.0, 1.0);
            }
        }
    }

    // 3. Node event.
    let event = node_event(genome, rule, rng);

    // 4. Connection flips over every legal site.
    let h = genome.hidden.len();
    let mut slots = occupancy(genome, sites_rule);
    let tau = genome.rates.tau;
    for slot in slots.iter_mut() {
        if rng.random::<f64>() < tau {
            *slot = match slot {
                Some(_) => None,
                None => Some(new_weight(genome.synapse, rng)),
            };
        }
    }
    genome.connections = sites(h, sites_rule)
        .zip(slots)
        .filter_map(|((from, to), w)| w.map(|weight| Connection { from, to, weight }))
        .collect();
    event
}

fn node_event(genome: &mut Genome, rule: NodeRule, rng: &mut impl Rng) -> NodeEvent {
    if rng.random::<f64>() >= genome.rates.psi {
        return NodeEvent::None;
    }
    let p_add = match rule {
        NodeRule::Text => 0.5,
        NodeRule::Tables => genome.rates.omega,
    };
    let h = genome.hidden.len();
    if rng.random::<f64>() < p_add {
        if h >= MAX_HIDDEN {
            return NodeEvent::Refused;
        }
        let position = rng.random_range(0..=h);
        add_neuron(genome, position, rng);
        NodeEvent::Added(position)
    } else {
        if h <= 1 {
            return NodeEvent::Refused;
        }
        let position = rng.random_range(0..h);
        remove_neuron(genome, position);
        NodeEvent::Removed(position)
    }
}

/// Occupancy of every site legal under `rule` in canonical order (`Some(weight)` if
/// occupied).
fn occupancy(genome: &Genome, rule: SiteRule) -> Vec<Option<f64>> {
    let h = genome.hidden.len();
    let mut slots = vec![None; site_count(h, rule)];
    for c in &genome.connections {
        // A valid genome has only legal sites; an illegal one would be dropped here.
        if let Some(k) = site_index(c.from, c.to, h, rule) {
            slots[k] = Some(c.weight);
        }
    }
    slots
}

fn shift_hidden(node: NodeRef, f: impl Fn(u16) -> u16) -> NodeRef {
    match node {
        NodeRef::Hidden(k) => NodeRef::Hidden(f(k)),
        other => other,
    }
}

fn add_neuron(genome: &mut Genome, position: usize, rng: &mut impl Rng) {
    let p = position as u16;
    genome.hidden.insert(
        position,
        HiddenNeuron {
            excitatory: rng.random_bool(0.5),
        },
    );
    let bump = |k: u16| if k >= p { k + 1 } else { k };
    for c in &mut genome.connections {
        c.from = shift_hidden(c.from, bump);
        c.to = shift_hidden(c.to, bump);
    }
    let h = genome.hidden.len();
    let new = NodeRef::Hidden(p);
    // Input→output sites (`sites=io`) hold no hidden neuron: the same sites under both rules.
    for (from, to) in sites(h, SiteRule::NoIo).filter(|&(from, to)| from == new || to == new) {
        if rng.random_bool(SITE_PROBABILITY) {
            genome.connections.push(Connection {
                from,
                to,
                weight: new_weight(genome.synapse, rng),
            });
        }
    }
    genome.sort_connections();
}

fn remove_neuron(genome: &mut Genome, position: usize) {
    let p = position as u16;
    genome.hidden.remove(position);
    let gone = NodeRef::Hidden(p);
    genome
        .connections
        .retain(|c| c.from != gone && c.to != gone);
    let drop = |k: u16| if k > p { k - 1 } else { k };
    for c in &mut genome.connections {
        c.from = shift_hidden(c.from, drop);
        c.to = shift_hidden(c.to, drop);
    }
}

#[cfg(test)]
#[path = "mutation_tests.rs"]
mod tests;
