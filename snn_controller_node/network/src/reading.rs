//! The network's *readings*: the choices MODEL.md §3 made where the paper is loose, as typed
//! options whose default is MODEL.md's choice (the reading `spec`). [`NetworkReading`]
//! combines them; [`crate::network::Network::with_reading`] builds a network under one.
//!
//! - `input` (§3.1): how the arriving signed weights become a neuron's input. MODEL.md sums
//!   them; the paper's "the receiving neuron receives a constant input of 0.1 + 0.9 / 2 =
//!   0.5" reads as an average. `mean-in` divides the sum once by the number of synapses into
//!   the neuron, `mean-arrived` by the number that arrived at this processing step (0 when
//!   none did). The sum itself is today's, in today's order.
//! - `coincidence` (§3.5): MODEL.md's LS_i + LS_j > θ_LS also counts two spikes at the same
//!   step (3 + 3); the paper defines a coincidence as "two spikes arriving at the synapse at
//!   consecutive processing steps", so `consecutive` counts only LS_i + LS_j = 5 (one spike
//!   this step, the other the step before). Bipolar synapses never change on equal LS, so
//!   only unipolar networks see the difference.
//! - `sites` (§1): which pairs of neurons are connection sites ([`SiteRule`]). MODEL.md has
//!   none from an input to an output; the paper's "each possible connection site" reads as
//!   every pair the layers allow, so `io` adds the 12 input→output sites. An input→output
//!   synapse is like any other: its spike arrives one step later (d = 1, as input→hidden
//!   and hidden→output), its weight adds into the output's sum in the sender's place
//!   (inputs before hidden neurons), and it is plastic under the network's type. It also
//!   decides which genomes are valid ([`crate::genome::Genome::validate`]).
//!
//! - the device models ([`device::DeviceReading`], keys `d2d`, `c2c`, `stuck-lrs`,
//!   `stuck-hrs`, `levels`, `sn`, `device-seed`): the memristors as imperfect devices,
//!   every model off by default; a network with any on runs on the device kernel.
//!
//! The text form is the grammar of [`snn_msgs::reading`]; it travels to the controller node
//! in `SetGenome.reading` (`""` or `spec` = MODEL.md).
//!
//! ```
//! use snn_network::reading::{CoincidenceRule, InputRule, NetworkReading};
//! use snn_network::genome::SiteRule;
//! let r: NetworkReading = "coincidence=consecutive,sites=io,input=mean-in".parse().unwrap();
//! assert_eq!(r.input, InputRule::MeanIn);
//! assert_eq!(r.coincidence, CoincidenceRule::Consecutive);
//! assert_eq!(r.sites, SiteRule::Io);
//! assert_eq!(r.to_string(), "input=mean-in,coincidence=consecutive,sites=io");
//! assert_eq!(NetworkReading::spec().to_string(), "spec");
//! assert!("input=median".parse::<NetworkReading>().is_err());
//! ```

use std::fmt;
use std::str::FromStr;

use snn_msgs::reading::{split_reading_text, Choice, ReadingTextError};

use crate::action::LowLow;
pub use device::DeviceReading;

pub mod device;
pub use crate::genome::SiteRule;
use snn_msgs::reading_choice;

reading_choice! {
    /// §3.1: how the signed weights of the spikes arriving at a neuron become its input.
    InputRule {
        /// MODEL.md: their sum, in ascending presynaptic order from 0.0.
        Sum = "sum",
        /// That sum divided once by the number of synapses into the neuron.
        MeanIn = "mean-in",
        /// That sum divided once by the number of spikes that arrived (0 when none did).
        MeanArrived = "mean-arrived",
    }
}

reading_choice! {
    /// §3.5: which LS pairs are a coincidence.
    CoincidenceRule {
        /// MODEL.md: LS_i + LS_j > θ_LS (both at this step, or one now and one the step
        /// before).
        Any = "any",
        /// LS_i + LS_j = θ_LS + 1 only: one spike this step, the other the step before.
        Consecutive = "consecutive",
    }
}

/// The network's part of a reading. `Default` is MODEL.md (`spec`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct NetworkReading {
    /// §3.1 input rule.
    pub input: InputRule,
    /// §3.5 coincidence rule.
    pub coincidence: CoincidenceRule,
    /// §1 connection sites.
    pub sites: SiteRule,
    /// §2–§3.5 device models (every one off by default).
    pub device: DeviceReading,
}

impl NetworkReading {
    /// The options' keys in the text form, in canonical order.
    pub const KEYS: [&'static str; 3] = ["input", "coincidence", "sites"];

    /// MODEL.md's reading.
    pub fn spec() -> NetworkReading {
        NetworkReading::default()
    }

    /// Whether this is `spec`.
    pub fn is_spec(&self) -> bool {
        *self == NetworkReading::spec()
    }

    /// Whether a processing step is MODEL.md's §3 (`input` and `coincidence` at `spec`'s,
    /// every device model off; `sites` changes which synapses there are, not how one is
    /// stepped, and the device seed alone changes nothing).
    pub fn steps_as_spec(&self) -> bool {
        NetworkReading {
            sites: SiteRule::NoIo,
            device: DeviceReading::default(),
            ..*self
        }
        .is_spec()
            && self.device.models_off()
    }

    /// The value of option `key` (one of [`NetworkReading::KEYS`]).
    fn value(&self, key: &str) -> Option<&'static str> {
        match key {
            "input" => Some(self.input.name()),
            "coincidence" => Some(self.coincidence.name()),
            "sites" => Some(self.sites.name()),
            _ => None,
        }
    }
}

/// The controller's whole reading: the network's ([`NetworkReading`]) and §4's (low, low)
/// mapping ([`LowLow`]), which travel together with the genome (`SetGenome.reading` and
/// `SetGenome.low_low`). A [`LowLow`] alone is that mapping under MODEL.md's network.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct ControllerReading {
    /// §4 (low, low).
    pub low_low: LowLow,
    /// §1, §3.1, §3.5.
    pub network: NetworkReading,
}

impl From<LowLow> for ControllerReading {
    fn from(low_low: LowLow) -> ControllerReading {
        ControllerReading {
            low_low,
            network: NetworkReading::spec(),
        }
    }
}

impl fmt::Display for NetworkReading {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let spec = NetworkReading::spec();
        let parts: Vec<String> = NetworkReading::KEYS
            .iter()
            .filter(|k| self.value(k) != spec.value(k))
            .map(|k| format!("{k}={}", self.value(k).unwrap_or_default()))
            .chain(
                self.device
                    .parts()
                    .into_iter()
                    .map(|(k, v)| format!("{k}={v}")),
            )
            .collect();
        if parts.is_empty() {
            return f.write_str("spec");
        }
        f.write_str(&parts.join(","))
    }
}

impl FromStr for NetworkReading {
    type Err = ReadingTextError;
    fn from_str(text: &str) -> Result<NetworkReading, ReadingTextError> {
        let mut reading = NetworkReading::spec();
        let keys: Vec<&str> = (NetworkReading::KEYS.iter())
            .chain(&DeviceReading::KEYS)
            .copied()
            .collect();
        let refuse = |problem| ReadingTextError {
            text: text.trim().to_owned(),
            problem,
        };
        for (key, value) in split_reading_text(text, &keys)? {
            if DeviceReading::KEYS.contains(&key) {
                reading.device.set(key, value).map_err(refuse)?;
                continue;
            }
            let (ok, valid) = match key {
                "input" => (reading.input.set_named(value), InputRule::names()),
                "sites" => (reading.sites.set_named(value), SiteRule::names()),
                _ => (
                    reading.coincidence.set_named(value),
                    CoincidenceRule::names(),
                ),
            };
            if !ok {
                return Err(refuse(format!(
                    "unknown value `{value}` for `{key}`: expected one of {}",
                    valid.join(", ")
                )));
            }
        }
        reading.device.check().map_err(refuse)?;
        Ok(reading)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_round_trips_and_bad_text_names_the_valid_ones() {
        for input in InputRule::ALL {
            for coincidence in CoincidenceRule::ALL {
                for sites in SiteRule::ALL {
                    let r = NetworkReading {
                        input: *input,
                        coincidence: *coincidence,
                        sites: *sites,
                        device: DeviceReading::default(),
                    };
                    assert_eq!(r.to_string().parse::<NetworkReading>().unwrap(), r);
                    assert_eq!(
                        r.steps_as_spec(),
                        r.input == InputRule::Sum && r.coincidence == CoincidenceRule::Any
                    );
                }
            }
        }
        assert_eq!(
            "sites=io".parse::<NetworkReading>().unwrap().to_string(),
            "sites=io"
        );
        let e = "sites=all".parse::<NetworkReading>().unwrap_err();
        assert!(e.problem.contains("no-io, io"), "{e}");
        assert_eq!(
            "".parse::<NetworkReading>().unwrap(),
            NetworkReading::spec()
        );
        let e = "input=median".parse::<NetworkReading>().unwrap_err();
        assert!(e.problem.contains("sum, mean-in, mean-arrived"), "{e}");
        let e = "lowlow=keep".parse::<NetworkReading>().unwrap_err();
        assert!(e.problem.contains("input, coincidence, sites"), "{e}");
    }

    #[test]
    fn device_options_travel_in_the_network_text() {
        let text = "input=mean-in,d2d=0.2,stuck-hrs=0.1,device-seed=3";
        let r: NetworkReading = text.parse().unwrap();
        assert_eq!(r.input, InputRule::MeanIn);
        assert_eq!(r.device.seed, 3);
        assert_eq!(r.to_string(), text);
        assert!(!r.steps_as_spec());
        let seed_only: NetworkReading = "device-seed=3".parse().unwrap();
        assert!(seed_only.steps_as_spec() && !seed_only.is_spec());
        let e = "levels=0".parse::<NetworkReading>().unwrap_err();
        assert!(e.problem.contains("`levels`"), "{e}");
        let e = "stuck-lrs=0.7,stuck-hrs=0.7"
            .parse::<NetworkReading>()
            .unwrap_err();
        assert!(e.problem.contains("`stuck-lrs` + `stuck-hrs`"), "{e}");
    }
}
