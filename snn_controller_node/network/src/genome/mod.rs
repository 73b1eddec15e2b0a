//! The genome of a controller (MODEL.md §1, §2, §8) and its JSON format.
//!
//! The JSON format is fixed: it travels over a ROS service and into bags.
//! ```json
//! {"version": 1, "synapse": "unipolar",
//!  "hidden": [{"excitatory": true}, {"excitatory": false}],
//!  "connections": [{"from": "i0", "to": "h1", "weight": 0.42}],
//!  "rates": {"mu": 0.1, "tau": 0.2, "omega": 0.3, "psi": 0.4}}
//! ```
//! [`Genome::from_json`] validates everything and never panics; [`Genome::to_json`]
//! writes connections in canonical site order with weights as shortest round-trip f64.
//! Which sites are legal is the reading `sites` ([`SiteRule`]), and [`Genome::from_json`]
//! and [`Genome::validate`] take it, always: MODEL.md's is [`SiteRule::NoIo`], so a genome
//! with input→output connections loads only where the reading it was made under is known to
//! be `sites=io`.

mod error;
mod json;
mod sites;

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

pub use error::GenomeError;
pub use sites::{
    is_legal_site, site_count, site_index, sites, NodeRef, NodeRefParseError, SiteRule, INPUTS,
    OUTPUTS,
};

/// Genome JSON text larger than this (1 MiB) is refused before parsing.
pub const MAX_GENOME_JSON_BYTES: usize = 1 << 20;
/// The most hidden neurons a genome may have.
pub const MAX_HIDDEN: usize = 512;
/// The genome format version this library reads and writes.
pub const GENOME_VERSION: u64 = 1;

/// The synapse type of a whole network (MODEL.md §2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SynapseType {
    /// Unipolar memristor: 0.9 (LRS) at trial start, toggles 0.9 ↔ 0.1.
    Unipolar,
    /// Bipolar memristor: 0.5 at trial start, ±0.001 steps in [0, 1].
    Bipolar,
    /// Constant: the genome's weight, never changes during a trial.
    Constant,
}

impl SynapseType {
    /// All three types, in the order of MODEL.md §2.
    pub const ALL: [SynapseType; 3] = [
        SynapseType::Unipolar,
        SynapseType::Bipolar,
        SynapseType::Constant,
    ];

    /// The JSON / command-line spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            SynapseType::Unipolar => "unipolar",
            SynapseType::Bipolar => "bipolar",
            SynapseType::Constant => "constant",
        }
    }
}

impl fmt::Display for SynapseType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Why a synapse type string could not be parsed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{text}` is not a synapse type: expected unipolar, bipolar or constant")]
pub struct SynapseTypeParseError {
    /// The text that was given.
    pub text: String,
}

impl FromStr for SynapseType {
    type Err = SynapseTypeParseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        SynapseType::ALL
            .into_iter()
            .find(|t| t.as_str() == s)
            .ok_or_else(|| SynapseTypeParseError { text: s.to_owned() })
    }
}

/// A hidden neuron; its position in [`Genome::hidden`] sets delays (MODEL.md §3.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct HiddenNeuron {
    /// Excitatory (+w) or inhibitory (−w) outgoing spikes.
    pub excitatory: bool,
}

/// One occupied connection site. The weight matters for constant synapses only (§2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Connection {
    /// Presynaptic neuron.
    pub from: NodeRef,
    /// Postsynaptic neuron.
    pub to: NodeRef,
    /// Weight in [0, 1].
    pub weight: f64,
}

/// The four self-adaptive mutation rates (MODEL.md §8), each in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rates {
    /// Weight mutation rate μ.
    pub mu: f64,
    /// Connection mutation rate τ.
    pub tau: f64,
    /// Node addition rate ω.
    pub omega: f64,
    /// Node event rate ψ.
    pub psi: f64,
}

/// A controller's genome.
///
/// ```
/// use snn_network::genome::{Genome, SynapseType};
/// let text = r#"{"version":1,"synapse":"constant","hidden":[{"excitatory":true}],
///   "connections":[{"from":"i0","to":"h0","weight":0.5},{"from":"h0","to":"o1","weight":1}],
///   "rates":{"mu":0.1,"tau":0.1,"omega":0.1,"psi":0.1}}"#;
/// let g = Genome::from_json(text, snn_network::genome::SiteRule::NoIo).unwrap();
/// assert_eq!(g.synapse, SynapseType::Constant);
/// assert_eq!(g.node_count(), 9);
/// assert_eq!(Genome::from_json(&g.to_json(), snn_network::genome::SiteRule::NoIo).unwrap(), g);
/// // errors name the field:
/// let bad = text.replace("\"o1\"", "\"i1\"");
/// assert!(Genome::from_json(&bad, snn_network::genome::SiteRule::NoIo).unwrap_err().to_string().starts_with("connections[1]"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Genome {
    /// One synapse type for the whole network.
    pub synapse: SynapseType,
    /// Hidden neurons in position order.
    pub hidden: Vec<HiddenNeuron>,
    /// Occupied sites with their weights.
    pub connections: Vec<Connection>,
    /// Self-adaptive mutation rates.
    pub rates: Rates,
}

impl Genome {
    /// Parses and validates genome JSON with the connection sites of `sites` legal (MODEL.md's
    /// are [`SiteRule::NoIo`]; a reading's are `reading.sites`). Never panics.
    pub fn from_json(text: &str, sites: SiteRule) -> Result<Genome, GenomeError> {
        json::from_json(text, sites)
    }

    /// Pretty JSON, version 1, connections in canonical site order.
    pub fn to_json(&self) -> String {
        json::to_json(self)
    }

    /// Checks everything [`Genome::from_json`] checks after parsing: hidden count,
    /// references, sites (those `sites` makes legal: an input→output connection is refused
    /// under [`SiteRule::NoIo`], naming the reading that allows it), duplicates, weights and
    /// rates in [0, 1] and finite.
    pub fn validate(&self, sites: SiteRule) -> Result<(), GenomeError> {
        let rule = sites;
        let h = self.hidden.len();
        if h == 0 || h > MAX_HIDDEN {
            return Err(GenomeError::HiddenCount {
                count: h,
                max: MAX_HIDDEN,
            });
        }
        let mut first_at_site = vec![usize::MAX; site_count(h, rule)];
        for (k, c) in self.connections.iter().enumerate() {
            sites::check_ref(c.from, h, || format!("connections[{k}].from"))?;
            sites::check_ref(c.to, h, || format!("connections[{k}].to"))?;
            if let Some(reason) = sites::site_problem(c.from, c.to, h, rule) {
                return Err(GenomeError::IllegalSite {
                    field: format!("connections[{k}]"),
                    from: c.from.to_string(),
                    to: c.to.to_string(),
                    reason,
                });
            }
            check_unit(c.weight, || format!("connections[{k}].weight"))?;
            // site_problem returned None, so the site has an index.
            if let Some(site) = site_index(c.from, c.to, h, rule) {
                if first_at_site[site] != usize::MAX {
                    return Err(GenomeError::DuplicateSite {
                        field: format!("connections[{k}]"),
                        from: c.from.to_string(),
                        to: c.to.to_string(),
                        first: first_at_site[site],
                    });
                }
                first_at_site[site] = k;
            }
        }
        let r = &self.rates;
        for (name, value) in [
            ("mu", r.mu),
            ("tau", r.tau),
            ("omega", r.omega),
            ("psi", r.psi),
        ] {
            check_unit(value, || format!("rates.{name}"))?;
        }
        Ok(())
    }

    /// Number of hidden neurons H.
    pub fn hidden_count(&self) -> usize {
        self.hidden.len()
    }

    /// All neurons: 6 + H + 2 (MODEL.md §1 "Nodes").
    pub fn node_count(&self) -> usize {
        INPUTS + self.hidden.len() + OUTPUTS
    }

    /// Occupied sites / all sites of `sites` × 100 (MODEL.md §1 "Connectivity"); 0 if
    /// there are no sites.
    pub fn connectivity_percent(&self, sites: SiteRule) -> f64 {
        let all = site_count(self.hidden.len(), sites);
        if all == 0 {
            0.0
        } else {
            self.connections.len() as f64 / all as f64 * 100.0
        }
    }

    /// Sorts the connections into canonical site order (see [`sites`]: input→output
    /// connections after all others, as under `sites=io`); illegal sites last.
    pub fn sort_connections(&mut self) {
        sort_canonical(&mut self.connections, self.hidden.len());
    }
}

fn sort_canonical(connections: &mut [Connection], hidden: usize) {
    // The order of `sites=io`, which is `no-io`'s with input→output appended.
    connections
        .sort_by_key(|c| site_index(c.from, c.to, hidden, SiteRule::Io).unwrap_or(usize::MAX));
}

fn check_unit(value: f64, field: impl Fn() -> String) -> Result<(), GenomeError> {
    if value.is_finite() && (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(GenomeError::OutOfRange {
            field: field(),
            value,
        })
    }
}

impl Serialize for Genome {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        json::GenomeOut::new(self).serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Genome {
    /// Deserializes and validates, with the same checks as [`Genome::from_json`]
    /// (MODEL.md's sites).
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let value = serde_json::Value::deserialize(deserializer)?;
        json::from_value(&value, SiteRule::NoIo).map_err(serde::de::Error::custom)
    }
}
