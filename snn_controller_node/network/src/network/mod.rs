//! The spiking network of MODEL.md §3 and its robot step (§4).
//!
//! [`Network::robot_step`] runs 21 processing steps with the same inputs and reports
//! the output spike counts, the action and weight statistics. Everything follows §3
//! to the bit: update order, summation order (ascending presynaptic index), delays,
//! LS traces, coincidences and the three synapse types of §2.
//!
//! # How it is fast
//! State is kept as flat arrays and as bitsets over synapses (storage order:
//! postsynaptic-major, presynaptic ascending; see `topology`). A ring holds, for each
//! of the last few steps, the bitset of synapses whose presynaptic neuron spiked; the
//! spikes arriving now are the OR over delays d of (synapses of delay d) ∧ ring[t − d].
//! Coincidences (LS_i + LS_j > θ_LS, i.e. both spiked at t or t − 1 and one at t) are
//! whole-word bit operations, and the unipolar counter S_c ∈ 0..3 is two bit planes;
//! unipolar weights are read from the LRS plane, so a toggle is a bit flip. The step
//! is monomorphised for 1–4 bitset words and per synapse type (`step`), and each
//! neuron's input sum sums only the synapses that arrived, from a small cache keyed by
//! the arrival pattern for constant and unipolar networks (`sum`).
//! The input neurons, which see s_k alone, are stepped ahead for the whole robot step
//! and only until their spikes become periodic (`input`).
//! Constant networks of at most 64 neurons run a neuron-major kernel
//! instead (`small`): neuron sets are one word, hidden → hidden spikes in flight are two
//! rings of diagonals, and nothing fans out over synapses.
//! `tests/reference/` holds a plain implementation; a property test checks both agree
//! bit for bit. [`lanes`] steps several networks together, one per SIMD lane, bit for bit
//! this kernel per lane (the lane evaluator's).
//! A network whose reading has a device model on runs on the device kernel (`device`),
//! one synapse at a time.

pub mod device;
mod input;
pub mod lanes;
mod small;
mod step;
mod sum;
mod topology;

use crate::action::Action;
use crate::genome::{Genome, GenomeError, NodeRef, SynapseType, INPUTS};
use crate::reading::NetworkReading;
use topology::Topology;

/// Membrane constant a (§3).
pub const A: f64 = 0.3;
/// Membrane leak b (§3).
pub const B: f64 = 0.05;
/// Reset potential c (§3).
pub const C: f64 = 0.0;
/// Firing threshold m_θ (§3).
pub const M_THETA: f64 = 0.6;
/// LS value set on a spike (§3).
pub const LS_ON_SPIKE: u8 = 3;
/// Coincidence threshold θ_LS (§3.5): LS_i + LS_j > θ_LS.
pub const THETA_LS: u8 = 4;
/// Unipolar coincidence count that toggles the weight, S_n (§3.5).
pub const S_N: u8 = 4;
/// Bipolar weight step Δw (§3.5).
pub const DELTA_W: f64 = 0.001;
/// Unipolar weight in the low-resistance state (§2).
pub const UNIPOLAR_LRS: f64 = 0.9;
/// Unipolar weight in the high-resistance state (§2).
pub const UNIPOLAR_HRS: f64 = 0.1;
/// Bipolar weight at trial start (§2).
pub const BIPOLAR_START: f64 = 0.5;
/// Processing steps per robot step (§4).
pub const STEPS_PER_ROBOT_STEP: u32 = 21;
// The §4 threshold of an output's spikes: the action mapping's (`action.rs`), named here too.
pub use crate::action::HIGH_SPIKES;
use crate::genome::SiteRule;

/// What one robot step produced (MODEL.md §4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// The action chosen from the output spike counts.
    pub action: Action,
    /// Spikes of outputs o0 and o1 during the 21 processing steps.
    pub output_spikes: [u32; 2],
    /// Mean weight over all synapses after the step (summed in storage order, see
    /// [`Network::weights`]); 0.0 if there are none.
    pub mean_weight: f64,
    /// Unipolar toggles plus bipolar steps that changed w, during this robot step.
    pub weight_changes: u32,
    /// Synapses with w > 0.5 (the low-resistance state) after the step.
    pub lrs_synapses: u32,
}

/// What one robot step produced, without the weight statistics of [`StepReport`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepCounts {
    /// The action chosen from the output spike counts.
    pub action: Action,
    /// Spikes of outputs o0 and o1 during the 21 processing steps.
    pub output_spikes: [u32; 2],
    /// Unipolar toggles plus bipolar steps that changed w, during this robot step.
    pub weight_changes: u32,
}

/// A running network: the genome's structure plus §3 state.
///
/// ```
/// use snn_network::genome::Genome;
/// use snn_network::network::Network;
/// use snn_network::action::Action;
/// let g = Genome::from_json(r#"{"version":1,"synapse":"unipolar",
///   "hidden":[{"excitatory":true}],
///   "connections":[{"from":"i0","to":"h0","weight":0.5},{"from":"h0","to":"o0","weight":0.5}],
///   "rates":{"mu":0,"tau":0,"omega":0,"psi":0}}"#, snn_network::genome::SiteRule::NoIo).unwrap();
/// let mut net = Network::new(&g);
/// let report = net.robot_step(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
/// // o1 has no input, so it spikes only every third step (a = 0.3): low. o0 is high.
/// assert_eq!(report.action, Action::Left);
/// assert_eq!(net.synapse_count(), 2);
/// ```
#[derive(Debug, Clone)]
pub struct Network {
    topo: Topology,
    state: Kernel,
    choice: Choice,
}

/// The state of one of the two kernels: neuron-major for constant networks of ≤ 64
/// neurons (`small`), the synapse-bitset one for any size (`step`). Unipolar and bipolar
/// take `step`: their plasticity is per word of synapses there (2 words for 9 hidden) and
/// per postsynaptic neuron in `small` (11), and in trials that costs more than `small`
/// saves (instr/robot step, phototaxis: unipolar 29 899 → 36 838, bipolar 32 966 → 38 285;
/// docs/model-notes/network.md, part 3). `small` runs both bit-exactly (the equivalence
/// tests check it through `new_small`).
// One per network, kept inline: a Box would add an indirection to every robot step.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
enum Kernel {
    Small(small::State),
    Wide(step::State),
    Device(device::State),
}

/// Which kernel a network gets.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Choice {
    Auto,
    Small,
    Wide,
    Device,
}

impl Kernel {
    fn new(topo: &Topology, choice: Choice) -> Kernel {
        // Device models run on the device kernel whatever the choice: the bit planes of the
        // others hold MODEL.md's ideal devices only.
        if choice == Choice::Device || !topo.reading.device.models_off() {
            return Kernel::Device(device::State::new(topo));
        }
        let small = match choice {
            Choice::Auto if topo.synapse != SynapseType::Constant => None,
            // The neuron-major kernel runs MODEL.md's §3 only (its delay-1 arrivals include
            // input→output synapses, `sites=io`); other readings of §3 take `step`.
            _ if !topo.reading.steps_as_spec() => None,
            Choice::Wide => None,
            _ => small::State::new(topo),
        };
        match small {
            Some(state) => Kernel::Small(state),
            None => Kernel::Wide(step::State::new(topo)),
        }
    }
}

impl Network {
    /// Builds a network in its trial-start state. The genome should be valid
    /// ([`Genome::validate`]); connections at illegal or repeated sites are ignored.
    pub fn new(genome: &Genome) -> Network {
        Network::with_kernel(genome, NetworkReading::spec(), Choice::Auto)
    }

    /// Like [`Network::with_reading`], but always with the general (synapse-bitset)
    /// kernel that plastic networks and networks of more than 64 neurons use; for tests
    /// that check both kernels.
    #[doc(hidden)]
    pub fn new_wide(genome: &Genome, reading: NetworkReading) -> Network {
        Network::with_kernel(genome, reading, Choice::Wide)
    }

    /// Like [`Network::with_reading`], but always with the device kernel, which networks
    /// with a device model on use (`device`), even with every model off (then it is the
    /// other kernels bit for bit, only slower): the kernel that counts each synapse's
    /// weight changes ([`Network::wear`]).
    pub fn new_device(genome: &Genome, reading: NetworkReading) -> Network {
        Network::with_kernel(genome, reading, Choice::Device)
    }

    /// Like [`Network::with_reading`], but with the neuron-major kernel whenever the
    /// network has at most 64 neurons and the reading steps as MODEL.md's §3
    /// ([`NetworkReading::steps_as_spec`]), plastic ones too; for tests that check both
    /// kernels.
    #[doc(hidden)]
    pub fn new_small(genome: &Genome, reading: NetworkReading) -> Network {
        Network::with_kernel(genome, reading, Choice::Small)
    }

    /// Like [`Network::new`], under a reading of §1/§3.1/§3.5 ([`NetworkReading`]; `spec`
    /// is [`Network::new`] exactly). The genome should be valid under the reading's sites
    /// ([`Genome::validate`]).
    pub fn with_reading(genome: &Genome, reading: NetworkReading) -> Network {
        Network::with_kernel(genome, reading, Choice::Auto)
    }

    /// The reading the network runs under.
    pub fn reading(&self) -> NetworkReading {
        self.topo.reading
    }

    fn with_kernel(genome: &Genome, reading: NetworkReading, choice: Choice) -> Network {
        let topo = Topology::new(genome, reading);
        let state = Kernel::new(&topo, choice);
        Network {
            topo,
            state,
            choice,
        }
    }

    /// Like [`Network::new`], but refuses an invalid genome.
    pub fn try_new(genome: &Genome) -> Result<Network, GenomeError> {
        genome.validate(SiteRule::NoIo)?;
        Ok(Network::new(genome))
    }

    /// Back to the trial-start state: membranes, LS, S_c 0, no spikes in flight,
    /// weights per §2.
    pub fn reset(&mut self) {
        let old = std::mem::replace(&mut self.state, Kernel::new(&self.topo, self.choice));
        if let (Kernel::Device(old), Kernel::Device(new)) = (old, &mut self.state) {
            new.keep_wear(old);
        }
    }

    /// Per synapse (storage order, as [`Network::weights`]), its weight changes (unipolar
    /// switches, bipolar steps that changed w) since the network was built, across
    /// [`Network::reset`]s: the devices' wear. Counted by the device kernel only
    /// ([`Network::new_device`], or a reading with a device model on); `None` on the
    /// others, which count changes per robot step only ([`StepReport::weight_changes`]).
    pub fn wear(&self) -> Option<&[u64]> {
        match &self.state {
            Kernel::Device(state) => Some(state.wear()),
            _ => None,
        }
    }

    /// One robot step: 21 processing steps with the same scaled inputs (§3, §4), and
    /// the weight statistics after it.
    pub fn robot_step(&mut self, inputs: &[f64; 6]) -> StepReport {
        let StepCounts {
            action,
            output_spikes,
            weight_changes,
        } = self.robot_step_counts(inputs);
        let (mean_weight, lrs_synapses) = self.weight_stats();
        StepReport {
            action,
            output_spikes,
            mean_weight,
            weight_changes,
            lrs_synapses,
        }
    }

    /// [`Network::robot_step`] without the weight statistics, which cost a pass over
    /// the synapses whenever a weight changed: for a caller that only drives (the
    /// evolver's unrecorded trials). The same state afterwards, bit for bit.
    pub fn robot_step_counts(&mut self, inputs: &[f64; 6]) -> StepCounts {
        let (output_spikes, weight_changes) = match &mut self.state {
            Kernel::Small(state) => {
                state.set_inputs(inputs);
                state.run(self.topo.synapse, STEPS_PER_ROBOT_STEP)
            }
            Kernel::Wide(state) => {
                state.set_inputs(inputs);
                state.run(&self.topo, STEPS_PER_ROBOT_STEP)
            }
            Kernel::Device(state) => {
                state.set_inputs(inputs);
                state.run(&self.topo, STEPS_PER_ROBOT_STEP)
            }
        };
        StepCounts {
            action: Action::from_outputs(
                output_spikes[0] >= HIGH_SPIKES,
                output_spikes[1] >= HIGH_SPIKES,
            ),
            output_spikes,
            weight_changes,
        }
    }

    /// (mean weight, synapses with w > 0.5) now, as [`StepReport`] gives them; kept
    /// until a weight changes.
    pub fn weight_stats(&mut self) -> (f64, u32) {
        match &mut self.state {
            Kernel::Small(state) => state.weight_stats(self.topo.synapse),
            Kernel::Wide(state) => state.weight_stats(&self.topo),
            Kernel::Device(state) => state.weight_stats(),
        }
    }

    /// One processing step (§3) with the given inputs; returns whether o0 and o1
    /// spiked and the number of weight changes. For inspection and tests;
    /// [`Network::robot_step`] is 21 of these.
    pub fn processing_step(&mut self, inputs: &[f64; 6]) -> ([bool; 2], u32) {
        let (spikes, changes) = match &mut self.state {
            Kernel::Small(state) => {
                state.set_inputs(inputs);
                state.run(self.topo.synapse, 1)
            }
            Kernel::Wide(state) => {
                state.set_inputs(inputs);
                state.run(&self.topo, 1)
            }
            Kernel::Device(state) => {
                state.set_inputs(inputs);
                state.run(&self.topo, 1)
            }
        };
        ([spikes[0] == 1, spikes[1] == 1], changes)
    }

    /// Number of synapses (occupied sites).
    pub fn synapse_count(&self) -> usize {
        self.topo.synapses()
    }

    /// The synapse type of the whole network.
    pub fn synapse_type(&self) -> SynapseType {
        self.topo.synapse
    }

    /// Processing steps run since the trial start.
    pub fn steps(&self) -> u64 {
        match &self.state {
            Kernel::Small(state) => state.t,
            Kernel::Wide(state) => state.t,
            Kernel::Device(state) => state.t,
        }
    }

    /// Membrane potential of a neuron, `None` if it does not exist.
    pub fn membrane(&self, node: NodeRef) -> Option<f64> {
        self.topo.neuron(node).map(|k| match &self.state {
            Kernel::Small(state) => state.membrane(k),
            Kernel::Wide(state) => state.membrane(k),
            Kernel::Device(state) => state.membrane(k),
        })
    }

    /// LS of a neuron after the last step's decay (§3.6), `None` if it does not exist.
    pub fn ls(&self, node: NodeRef) -> Option<u8> {
        self.topo.neuron(node).map(|k| match &self.state {
            Kernel::Small(state) => state.ls(k),
            Kernel::Wide(state) => state.ls(k),
            Kernel::Device(state) => state.ls(k),
        })
    }

    /// Current weight of the synapse `from → to`, `None` if there is none.
    pub fn weight(&self, from: NodeRef, to: NodeRef) -> Option<f64> {
        self.topo.find(from, to).map(|s| self.synapse_weight(s))
    }

    /// Unipolar coincidence counter S_c of `from → to` (0 for the other types).
    pub fn coincidence_count(&self, from: NodeRef, to: NodeRef) -> Option<u8> {
        self.topo.find(from, to).map(|s| match &self.state {
            Kernel::Small(state) => {
                state.counter(self.topo.pre[s] as usize, self.topo.post[s] as usize)
            }
            Kernel::Wide(state) => state.counter(s),
            Kernel::Device(state) => state.counter(s),
        })
    }

    /// Weight of synapse `s` (storage order).
    fn synapse_weight(&self, s: usize) -> f64 {
        match &self.state {
            Kernel::Small(state) => state.weight(
                self.topo.synapse,
                self.topo.pre[s] as usize,
                self.topo.post[s] as usize,
            ),
            Kernel::Wide(state) => state.weight(&self.topo, s),
            Kernel::Device(state) => state.weight(s),
        }
    }

    /// All synapses as (from, to, weight), in storage order: by postsynaptic neuron
    /// (inputs, hidden by position, outputs), then presynaptic neuron. `mean_weight`
    /// sums in this order.
    pub fn weights(&self) -> impl Iterator<Item = (NodeRef, NodeRef, f64)> + '_ {
        let h = self.topo.hidden;
        let node = move |k: u32| {
            let k = k as usize;
            if k < INPUTS {
                NodeRef::Input(k as u8)
            } else if k < INPUTS + h {
                NodeRef::Hidden((k - INPUTS) as u16)
            } else {
                NodeRef::Output((k - INPUTS - h) as u8)
            }
        };
        (0..self.topo.synapses()).map(move |s| {
            (
                node(self.topo.pre[s]),
                node(self.topo.post[s]),
                self.synapse_weight(s),
            )
        })
    }
}
