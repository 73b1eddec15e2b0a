//! The controller as every path runs it: the network and its §4 wheel mapping, one
//! [`Controller::step`] from the six scaled inputs to the wheel speeds (MODEL.md §1–§4).
//!
//! The in-process runner (`evolver::runner`), the `snn_controller` node (its
//! `state.rs` decodes a message, calls [`Controller::step`], encodes the answer) and
//! `evolver_node replay --drive` all step this one type, so the tree holds one
//! spikes → action → wheel speeds mapping. Pure: no DDS, no clock.
//!
//! Two kinds of reset, as the paper's evaluation needs them (§7 retests):
//! - [`Controller::new_trial`]: a new trial starts; the (low, low) mapping forgets the
//!   previous trial's wheel speeds, the network keeps its state;
//! - [`Controller::reset`]: the network back to its trial-start state too.
//!
//! ```
//! use snn_network::action::LowLow;
//! use snn_network::controller::Controller;
//! use snn_network::genome::Genome;
//! let genome = Genome::from_json(r#"{"version":1,"synapse":"unipolar","hidden":[{"excitatory":true}],
//!     "connections":[{"from":"i0","to":"h0","weight":1.0},{"from":"h0","to":"o0","weight":1.0}],
//!     "rates":{"mu":0,"tau":0,"omega":0,"psi":0}}"#, snn_network::genome::SiteRule::NoIo).unwrap();
//! let mut c = Controller::new(&genome, LowLow::Forward);
//! let step = c.step(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
//! assert_eq!(step.report.action.as_str(), "left");
//! assert_eq!(step.wheels, (1.425, 2.85)); // left: the left wheel at half speed
//! ```

use crate::action::{Drive, LowLow, WHEEL_SPEED_MAX};
use crate::genome::{Genome, GenomeError};
use crate::network::{Network, StepReport};
use crate::reading::ControllerReading;

/// What one robot step of the controller produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerStep {
    /// The network's report: action, output spikes, weight statistics.
    pub report: StepReport,
    /// The (left, right) wheel speeds, rad/s, commanded from it under the (low, low) reading.
    pub wheels: (f64, f64),
}

/// A network and its wheel mapping ([`Drive`] under a [`LowLow`] reading, at
/// [`WHEEL_SPEED_MAX`]).
#[derive(Debug, Clone)]
pub struct Controller {
    network: Network,
    low_low: LowLow,
    drive: Drive,
}

impl Controller {
    /// The controller of `genome` in its trial-start state (the genome should be valid,
    /// see [`Network::new`]) under `reading`: a [`LowLow`] alone, or a
    /// [`ControllerReading`] that also reads §3 ([`Network::with_reading`]).
    pub fn new(genome: &Genome, reading: impl Into<ControllerReading>) -> Controller {
        let reading = reading.into();
        let network = Network::with_reading(genome, reading.network);
        Controller::with_network(network, reading.low_low)
    }

    /// Like [`Controller::new`], but refuses a genome that is not valid under the
    /// reading's sites ([`Genome::validate`]).
    pub fn try_new(
        genome: &Genome,
        reading: impl Into<ControllerReading>,
    ) -> Result<Controller, GenomeError> {
        let reading = reading.into();
        genome.validate(reading.network.sites)?;
        Ok(Controller::new(genome, reading))
    }

    /// A controller driving with `network` as it is.
    pub fn with_network(network: Network, low_low: LowLow) -> Controller {
        Controller {
            network,
            low_low,
            drive: Drive::new(low_low, WHEEL_SPEED_MAX),
        }
    }

    /// One robot step (§3, §4): the network on `inputs` (§1 order, scaled to [0, 1]),
    /// then its action to wheel speeds.
    pub fn step(&mut self, inputs: &[f64; 6]) -> ControllerStep {
        let report = self.network.robot_step(inputs);
        let wheels = self.drive.wheels(report.action, report.output_spikes);
        ControllerStep { report, wheels }
    }

    /// [`Controller::step`] without the network's weight statistics: the wheel speeds
    /// only, for a caller that records nothing (the evolver's trials; see
    /// [`Network::robot_step_counts`]). The same state afterwards, bit for bit.
    pub fn step_wheels(&mut self, inputs: &[f64; 6]) -> (f64, f64) {
        let counts = self.network.robot_step_counts(inputs);
        self.drive.wheels(counts.action, counts.output_spikes)
    }

    /// A new trial starts: the wheel mapping starts afresh (nothing driven yet), the
    /// network keeps its state.
    pub fn new_trial(&mut self) {
        self.drive = Drive::new(self.low_low, WHEEL_SPEED_MAX);
    }

    /// The network back to its trial-start state, and a new trial ([`Controller::new_trial`]).
    pub fn reset(&mut self) {
        self.network.reset();
        self.new_trial();
    }

    /// The (low, low) reading the wheel mapping follows.
    pub fn low_low(&self) -> LowLow {
        self.low_low
    }

    /// The network.
    pub fn network(&self) -> &Network {
        &self.network
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn genome() -> Genome {
        Genome::from_json(
            r#"{"version":1,"synapse":"unipolar","hidden":[{"excitatory":true}],
            "connections":[{"from":"i0","to":"h0","weight":0.5},{"from":"h0","to":"o0","weight":0.5}],
            "rates":{"mu":0,"tau":0,"omega":0,"psi":0}}"#,
            crate::genome::SiteRule::NoIo,
        )
        .unwrap()
    }

    const LIGHT: [f64; 6] = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    const DARK: [f64; 6] = [0.0; 6];

    /// The step is the network's report and the §4 wheels of it; under `keep` a new
    /// trial forgets the previous wheels but not the network.
    #[test]
    fn a_step_is_the_network_then_the_wheel_mapping() {
        let mut net = Network::new(&genome());
        let mut c = Controller::new(&genome(), LowLow::Keep);
        let s = c.step(&LIGHT);
        assert_eq!(s.report, net.robot_step(&LIGHT));
        assert_eq!(s.wheels, (1.425, 2.85));
        assert_eq!(c.step(&DARK).wheels, (1.425, 2.85), "kept");
        c.new_trial();
        let s = c.step(&DARK);
        assert_eq!(s.wheels, (0.0, 0.0), "a new trial starts stopped");
        net.robot_step(&DARK);
        assert_eq!(s.report, net.robot_step(&DARK), "the network went on");
        c.reset();
        let mut fresh = Controller::new(&genome(), LowLow::Keep);
        assert_eq!(c.step(&LIGHT), fresh.step(&LIGHT));
    }

    /// Driving without the weight statistics gives the same wheels and leaves the
    /// same network: a recorded step after it reports what a fully reported run does.
    #[test]
    fn driving_only_is_the_step_without_its_statistics() {
        let (mut full, mut lean) = (
            Controller::new(&genome(), LowLow::Keep),
            Controller::new(&genome(), LowLow::Keep),
        );
        for inputs in [LIGHT, DARK, LIGHT, LIGHT, DARK] {
            assert_eq!(lean.step_wheels(&inputs), full.step(&inputs).wheels);
        }
        assert_eq!(lean.step(&LIGHT), full.step(&LIGHT));
    }
}
