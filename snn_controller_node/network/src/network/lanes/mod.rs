//! The lane kernel: `L` networks stepped together, one per lane, each the §3 network of its
//! own genome, bit for bit what [`super::Network`] computes for it (MODEL.md §3–§4).
//!
//! # Layout
//! Every lane holds a network of one *bucket*: at most [`LaneNetworks::hidden`] hidden
//! neurons, laid out densely over every connection site of the bucket ([`layout`]) in the
//! scalar kernel's storage order. Every array is `[value; L]` per site or per neuron, lanes
//! innermost, so that each operation of a processing step is one operation over `L`
//! lanes, which the compiler turns into SIMD instructions (no `unsafe`, no intrinsics): a
//! step does the same work for every lane, whatever its network, and nothing in it
//! branches on a lane's state but the rare weight changes (below). Bit planes over the
//! sites (`present`, spikes sent and in flight, the post planes, the unipolar S_c and LRS)
//! are one 64-bit word per 64 sites and lane.
//!
//! # The same operations in the same order
//! A neuron's input is the sum, from +0.0 in ascending presynaptic order, of the signed
//! weights `w · sign` of its synapses whose spike arrives now, as in the scalar kernel;
//! here every site of the neuron is added, its term masked to +0.0 where nothing arrived
//! (or there is no synapse). That is the same sum bit for bit: a partial sum from +0.0 is
//! never −0.0 (x + y is −0.0 only if both are), and x + (+0.0) = x for every other x, NaN
//! included. The membrane step is [`super::input::membrane_step`]'s, element by element;
//! `mean-in` and `mean-arrived` divide the same sum by the same count; the coincidences of
//! both `coincidence` rules, the unipolar S_c and its toggle are whole-word bit operations
//! on the LS planes (LS 3: spiked now; LS 2: spiked at the previous step only); a weight
//! that moves (a unipolar toggle, a bipolar step, each clamped as the scalar kernel does)
//! is written lane by lane, visiting only the set bits of the planes that say which.
//!
//! # What it covers
//! Every synapse type and every [`NetworkReading`] (`input`, `coincidence`, `sites`) the
//! scalar kernel runs. It refuses ([`LaneRefusal`]) a genome of another synapse type than
//! the lanes', one invalid under the reading's sites, and one with more hidden neurons than
//! its bucket; [`bucket`] says which bucket a genome takes (`None` past [`MAX_BUCKET`]
//! hidden neurons, whose delays the ring does not hold: those run on the scalar kernel).

mod layout;
mod plasticity;

use super::input::membrane_step;
use super::UNIPOLAR_LRS;
use super::{StepCounts, BIPOLAR_START, HIGH_SPIKES, STEPS_PER_ROBOT_STEP};
use crate::action::Action;
use crate::genome::{Genome, GenomeError, NodeRef, SynapseType, INPUTS};
use crate::reading::{InputRule, NetworkReading};
use layout::Layout;

/// Lanes the evaluators step together: 4 `f64` are one AVX2 register and two SSE2 ones.
pub const LANES: usize = 4;

/// The hidden-neuron capacities of the buckets, ascending.
pub const BUCKETS: [usize; 8] = [4, 8, 12, 16, 24, 32, 48, 64];

/// The largest bucket.
pub const MAX_BUCKET: usize = BUCKETS[BUCKETS.len() - 1];

/// The bucket (hidden-neuron capacity) of a network with `hidden` hidden neurons: the
/// smallest that holds it, `None` past [`MAX_BUCKET`].
pub fn bucket(hidden: usize) -> Option<usize> {
    BUCKETS.iter().copied().find(|&b| b >= hidden)
}

/// Why a genome cannot take a lane.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LaneRefusal {
    /// More hidden neurons than the lanes' bucket holds.
    #[error("{hidden} hidden neurons do not fit lanes of {capacity}")]
    TooWide {
        /// The genome's hidden neurons.
        hidden: usize,
        /// The bucket's.
        capacity: usize,
    },
    /// Another synapse type than the lanes'.
    #[error("a {genome} genome in {lanes} lanes")]
    Synapse {
        /// The genome's type.
        genome: SynapseType,
        /// The lanes' type.
        lanes: SynapseType,
    },
    /// The genome is not valid under the lanes' reading.
    #[error("invalid genome")]
    Invalid(#[source] GenomeError),
    /// The lanes' reading has a device model on: those run on the device kernel only
    /// (`Network::with_reading` chooses it), not in lanes.
    #[error("device models (`{device}`) run on the device kernel, not in lanes: evaluate with the in-process backend")]
    Devices {
        /// The device models' text.
        device: String,
    },
}

/// `L` networks of one synapse type, bucket and reading, stepped together.
#[derive(Debug, Clone)]
pub struct LaneNetworks<const L: usize> {
    layout: Layout,
    synapse: SynapseType,
    reading: NetworkReading,
    /// Processing steps since the lanes were made (the ring's clock; a lane's own start is
    /// a ring of zeros).
    t: u64,
    /// Hidden neurons of each lane's genome.
    hidden: [usize; L],
    /// Per neuron: membrane, spike now (all ones), the last two steps' spikes (bit 0: the
    /// last step; for LS).
    m: Vec<[f64; L]>,
    spiked: Vec<[u64; L]>,
    history: Vec<[u64; L]>,
    /// Per site plane word: the lane's synapses, spikes arriving now, sent now, post
    /// neuron spiked now / at the previous step, unipolar S_c (c0 + 2·c1) and LRS.
    present: Vec<[u64; L]>,
    arrived: Vec<[u64; L]>,
    sent: Vec<[u64; L]>,
    post_now: Vec<[u64; L]>,
    post_prev: Vec<[u64; L]>,
    c0: Vec<[u64; L]>,
    c1: Vec<[u64; L]>,
    lrs: Vec<[u64; L]>,
    /// `ring[slot · words..]`: the sent plane of step slot (mod the ring's slots).
    ring: Vec<[u64; L]>,
    /// Per site: trial-start weight, weight, sign (−1 for an inhibitory presynaptic
    /// neuron), and weight × sign (0.0 where there is no synapse).
    start: Vec<[f64; L]>,
    weight: Vec<[f64; L]>,
    sign: Vec<[f64; L]>,
    signed: Vec<[f64; L]>,
    /// Per postsynaptic neuron: its synapses, as `f64` (`mean-in`).
    into: Vec<[f64; L]>,
}

impl<const L: usize> LaneNetworks<L> {
    /// `L` empty lanes (no synapses) of networks of `synapse` type with up to `hidden`
    /// hidden neurons (a [`bucket`]'s capacity, or any), under `reading`.
    pub fn new(synapse: SynapseType, hidden: usize, reading: NetworkReading) -> Self {
        let layout = Layout::new(hidden, reading.sites == crate::genome::SiteRule::Io);
        let (n, e, w) = (layout.neurons, layout.entries, layout.words);
        let posts = layout.ranges.len();
        LaneNetworks {
            synapse,
            reading,
            t: 0,
            hidden: [0; L],
            m: vec![[0.0; L]; n],
            spiked: vec![[0; L]; n],
            history: vec![[0; L]; n],
            present: vec![[0; L]; w],
            arrived: vec![[0; L]; w],
            sent: vec![[0; L]; w],
            post_now: vec![[0; L]; w],
            post_prev: vec![[0; L]; w],
            c0: vec![[0; L]; w],
            c1: vec![[0; L]; w],
            lrs: vec![[0; L]; w],
            ring: vec![[0; L]; layout.ring * w],
            start: vec![[0.0; L]; e],
            weight: vec![[0.0; L]; e],
            sign: vec![[1.0; L]; e],
            signed: vec![[0.0; L]; e],
            into: vec![[0.0; L]; posts],
            layout,
        }
    }

    /// The hidden-neuron capacity of every lane.
    pub fn hidden(&self) -> usize {
        self.layout.hidden
    }

    /// The synapse type of every lane.
    pub fn synapse_type(&self) -> SynapseType {
        self.synapse
    }

    /// Puts `genome`'s network, in its trial-start state, into `lane` (< `L`).
    pub fn load(&mut self, lane: usize, genome: &Genome) -> Result<(), LaneRefusal> {
        let hidden = genome.hidden.len();
        if hidden > self.layout.hidden {
            return Err(LaneRefusal::TooWide {
                hidden,
                capacity: self.layout.hidden,
            });
        }
        if !self.reading.device.models_off() {
            return Err(LaneRefusal::Devices {
                device: self.reading.device.to_string(),
            });
        }
        if genome.synapse != self.synapse {
            return Err(LaneRefusal::Synapse {
                genome: genome.synapse,
                lanes: self.synapse,
            });
        }
        genome
            .validate(self.reading.sites)
            .map_err(LaneRefusal::Invalid)?;
        self.clear(lane);
        self.hidden[lane] = hidden;
        for c in &genome.connections {
            let (pre, post) = (self.neuron(c.from), self.neuron(c.to));
            let e = self
                .layout
                .entry(pre, post)
                .expect("a valid genome's sites");
            let plane = &mut self.present[e / 64][lane];
            if *plane >> (e % 64) & 1 == 1 {
                continue;
            }
            *plane |= 1 << (e % 64);
            self.start[e][lane] = match self.synapse {
                SynapseType::Unipolar => UNIPOLAR_LRS,
                SynapseType::Bipolar => BIPOLAR_START,
                SynapseType::Constant => c.weight,
            };
            self.sign[e][lane] = match c.from {
                NodeRef::Hidden(p) if !genome.hidden[p as usize].excitatory => -1.0,
                _ => 1.0,
            };
            self.into[post - INPUTS][lane] += 1.0;
        }
        self.reset(lane);
        Ok(())
    }

    /// Empties `lane`: no synapses (its neurons still step, reaching nothing).
    pub fn clear(&mut self, lane: usize) {
        self.hidden[lane] = 0;
        for w in &mut self.present {
            w[lane] = 0;
        }
        for (s, g) in self.start.iter_mut().zip(&mut self.sign) {
            (s[lane], g[lane]) = (0.0, 1.0);
        }
        for i in &mut self.into {
            i[lane] = 0.0;
        }
        self.reset(lane);
    }

    /// `lane` back to its trial-start state (membranes, LS, S_c 0, nothing in flight,
    /// weights per §2), as [`super::Network::reset`].
    pub fn reset(&mut self, lane: usize) {
        for k in 0..self.layout.neurons {
            self.m[k][lane] = 0.0;
            self.history[k][lane] = 0;
        }
        let unipolar = self.synapse == SynapseType::Unipolar;
        for w in 0..self.layout.words {
            for plane in [&mut self.post_prev, &mut self.c0, &mut self.c1] {
                plane[w][lane] = 0;
            }
            self.lrs[w][lane] = if unipolar { self.present[w][lane] } else { 0 };
        }
        for slot in &mut self.ring {
            slot[lane] = 0;
        }
        for e in 0..self.layout.entries {
            self.weight[e][lane] = self.start[e][lane];
            self.signed[e][lane] = self.start[e][lane] * self.sign[e][lane];
        }
    }

    /// One robot step of every lane: 21 processing steps with lane l's inputs
    /// `inputs[l]`, as [`super::Network::robot_step_counts`].
    pub fn robot_step(&mut self, inputs: &[[f64; INPUTS]; L]) -> [StepCounts; L] {
        let (mut spikes, mut changes) = ([[0u32; 2]; L], [0u32; L]);
        for _ in 0..STEPS_PER_ROBOT_STEP {
            self.step(inputs, &mut spikes, &mut changes);
        }
        std::array::from_fn(|l| StepCounts {
            action: Action::from_outputs(spikes[l][0] >= HIGH_SPIKES, spikes[l][1] >= HIGH_SPIKES),
            output_spikes: spikes[l],
            weight_changes: changes[l],
        })
    }

    /// One processing step of every lane; per lane whether o0 and o1 spiked and the
    /// weight changes, as [`super::Network::processing_step`].
    pub fn processing_step(&mut self, inputs: &[[f64; INPUTS]; L]) -> [([bool; 2], u32); L] {
        let (mut spikes, mut changes) = ([[0u32; 2]; L], [0u32; L]);
        self.step(inputs, &mut spikes, &mut changes);
        std::array::from_fn(|l| ([spikes[l][0] == 1, spikes[l][1] == 1], changes[l]))
    }

    /// §3.1–§3.6 once for every lane, adding the output spikes and weight changes.
    fn step(
        &mut self,
        inputs: &[[f64; INPUTS]; L],
        spikes: &mut [[u32; 2]; L],
        changes: &mut [u32; L],
    ) {
        let lay = &self.layout;
        let words = lay.words;
        let ring_mask = lay.ring - 1;
        let t = self.t;
        let now = (t as usize & ring_mask) * words;
        let prev = (t.wrapping_sub(1) as usize & ring_mask) * words;

        // §3.1: the spikes sent at t − d arrive now.
        let arrived = &mut self.arrived[..words];
        arrived.fill([0; L]);
        for (&d, mask) in lay.delays.iter().zip(lay.delay_masks.chunks_exact(words)) {
            let slot = (t.wrapping_sub(u64::from(d)) as usize & ring_mask) * words;
            for ((a, &m), s) in arrived.iter_mut().zip(mask).zip(&self.ring[slot..]) {
                for l in 0..L {
                    a[l] |= m & s[l];
                }
            }
        }

        // §3.1–§3.3: inputs, membranes, spikes.
        let input_neurons = self.m[..INPUTS].iter_mut().zip(&mut self.spiked);
        for (k, (m, spiked)) in input_neurons.enumerate() {
            *spiked = membranes(m, &std::array::from_fn(|l| inputs[l][k]));
        }
        let rule = self.reading.input;
        for (j, &(start, end)) in lay.ranges.iter().enumerate() {
            let (sum, count) = match rule {
                InputRule::MeanArrived => sum_range::<L, true>(arrived, &self.signed, start, end),
                _ => sum_range::<L, false>(arrived, &self.signed, start, end),
            };
            let into = &self.into[j];
            let current = std::array::from_fn(|l| match rule {
                InputRule::Sum => sum[l],
                InputRule::MeanIn if into[l] == 0.0 => 0.0,
                InputRule::MeanIn => sum[l] / into[l],
                InputRule::MeanArrived if count[l] == 0 => 0.0,
                InputRule::MeanArrived => sum[l] / f64::from(count[l]),
            });
            self.spiked[INPUTS + j] = membranes(&mut self.m[INPUTS + j], &current);
        }
        for (h, s) in self.history.iter_mut().zip(&self.spiked) {
            for l in 0..L {
                h[l] = (h[l] << 1 | s[l] & 1) & 3;
            }
        }
        let first_output = INPUTS + lay.hidden;
        for (l, counts) in spikes.iter_mut().enumerate() {
            counts[0] += (self.spiked[first_output][l] & 1) as u32;
            counts[1] += (self.spiked[first_output + 1][l] & 1) as u32;
        }

        // §3.4: send; the sent plane is also "presynaptic LS = 3" for §3.5.
        let sent = &mut self.sent[..words];
        sent.copy_from_slice(&self.present[..words]);
        for (w, s) in sent.iter_mut().enumerate() {
            let mut from = [0u64; L];
            for (i, spiked) in self.spiked[..INPUTS + lay.hidden].iter().enumerate() {
                let m = lay.pre_masks[i * words + w];
                for l in 0..L {
                    from[l] |= m & spiked[l];
                }
            }
            for l in 0..L {
                s[l] &= from[l];
            }
        }
        self.ring[now..now + words].copy_from_slice(sent);

        // §3.5 plasticity, §3.6 decay (the post planes move on).
        if self.synapse != SynapseType::Constant {
            for (w, p) in self.post_now.iter_mut().enumerate() {
                let mut to = [0u64; L];
                for (j, spiked) in self.spiked[INPUTS..].iter().enumerate() {
                    let m = lay.post_masks[j * words + w];
                    for l in 0..L {
                        to[l] |= m & spiked[l];
                    }
                }
                *p = to;
            }
            match self.synapse {
                SynapseType::Unipolar => self.unipolar(prev, changes),
                _ => self.bipolar(prev, changes),
            }
            self.post_prev.copy_from_slice(&self.post_now);
        }
        self.t += 1;
    }

    fn set_weight(&mut self, e: usize, lane: usize, w: f64) {
        self.weight[e][lane] = w;
        self.signed[e][lane] = w * self.sign[e][lane];
    }

    /// The kernel's number of a neuron.
    fn neuron(&self, r: NodeRef) -> usize {
        match r {
            NodeRef::Input(k) => k as usize,
            NodeRef::Hidden(p) => INPUTS + p as usize,
            NodeRef::Output(o) => INPUTS + self.layout.hidden + o as usize,
        }
    }

    /// The kernel's number of `lane`'s neuron `r`, if its genome has it.
    fn lane_neuron(&self, lane: usize, r: NodeRef) -> Option<usize> {
        match r {
            NodeRef::Input(k) if (k as usize) < INPUTS => Some(k as usize),
            NodeRef::Hidden(p) if (p as usize) < self.hidden[lane] => Some(self.neuron(r)),
            NodeRef::Output(o) if o < 2 => Some(self.neuron(r)),
            _ => None,
        }
    }

    /// Membrane potential of `lane`'s neuron `r`, as [`super::Network::membrane`].
    pub fn membrane(&self, lane: usize, r: NodeRef) -> Option<f64> {
        self.lane_neuron(lane, r).map(|k| self.m[k][lane])
    }

    /// LS of `lane`'s neuron `r` after the last step's decay, as [`super::Network::ls`].
    pub fn ls(&self, lane: usize, r: NodeRef) -> Option<u8> {
        self.lane_neuron(lane, r)
            .map(|k| match self.history[k][lane] {
                h if h & 1 == 1 => 2,
                h if h & 2 == 2 => 1,
                _ => 0,
            })
    }

    /// `lane`'s weights in storage order, as [`super::Network::weights`] lists them.
    pub fn weights(&self, lane: usize) -> Vec<f64> {
        (0..self.layout.entries)
            .filter(|&e| self.present[e / 64][lane] >> (e % 64) & 1 == 1)
            .map(|e| self.weight[e][lane])
            .collect()
    }
}

/// §3.2–§3.3 for one neuron of every lane: [`membrane_step`] lane by lane; all ones where
/// it spiked.
#[inline(always)]
fn membranes<const L: usize>(m: &mut [f64; L], current: &[f64; L]) -> [u64; L] {
    std::array::from_fn(|l| u64::from(membrane_step(&mut m[l], current[l])).wrapping_neg())
}

/// The sum from +0.0, per lane, of `signed` over the entries `start..end` whose spike
/// arrived (the others add +0.0), in entry order; with `COUNT`, also how many arrived.
#[inline(always)]
fn sum_range<const L: usize, const COUNT: bool>(
    arrived: &[[u64; L]],
    signed: &[[f64; L]],
    start: usize,
    end: usize,
) -> ([f64; L], [u32; L]) {
    let (mut sum, mut count) = ([0.0f64; L], [0u32; L]);
    for (e, w) in (start..end).zip(&signed[start..end]) {
        let word = &arrived[e / 64];
        let shift = e % 64;
        for l in 0..L {
            let bit = word[l] >> shift & 1;
            sum[l] += f64::from_bits(w[l].to_bits() & bit.wrapping_neg());
            if COUNT {
                count[l] += bit as u32;
            }
        }
    }
    (sum, count)
}
