//! The mutable state of a network and its processing steps (MODEL.md §3.1–§3.6).
//!
//! The step is generic over the number of bitset words `W` (1–4 cover networks of up
//! to 256 synapses, so most of the GA's; 0 = any, read from the topology) and over the
//! synapse kind, so that for small networks every bitset operation is a few unrolled
//! word operations without loops or bounds checks, and the spike/no-spike choice of a
//! neuron is a mask rather than a branch.
//!
//! Data layout: every per-synapse array is in storage order (postsynaptic-major,
//! presynaptic ascending, see `topology`), and every bitset has `words` words over
//! those synapses. The ring holds one bitset per step slot (synapses whose presynaptic
//! neuron spiked then); `post_now` / `post_prev` the synapses whose postsynaptic neuron
//! spiked at t / t − 1; unipolar S_c and LRS are bit planes; bipolar keeps `at_one` /
//! `at_zero` planes (w exactly 1 / 0) so that plasticity visits only the synapses whose
//! weight really moves. The bipolar and constant weight arrays and `topology`'s
//! `sign_post` are padded to whole words, so that a bit position indexes a fixed
//! 64-entry window with no bounds check.
//!
//! §3.5's two plasticity rules, the unipolar switch and the bipolar step, are `Run`'s
//! methods in [`plasticity`].

use super::input::{input_train, membrane_step, INPUT_TRAIN};
use super::sum::{bit, key_fits, Inputs, Neuron};
use super::topology::Topology;
use super::topology::{FIXED_RING, MAX_FIXED_WORDS, WINDOW};
use super::{BIPOLAR_START, UNIPOLAR_HRS, UNIPOLAR_LRS};
use crate::genome::{SynapseType, INPUTS, OUTPUTS};

mod plasticity;

/// Synapse kinds as const-generic parameters.
const CONSTANT: u8 = 0;
const BIPOLAR: u8 = 1;
const UNIPOLAR: u8 = 2;

/// §3 state. Bitsets are over synapses in storage order, `words` words each.
#[derive(Debug, Clone)]
pub(super) struct State {
    /// Processing steps done since the trial start.
    pub t: u64,
    /// s_k of the current robot step (§3.1: I_k = s_k for input neurons).
    inputs: [f64; INPUTS],
    neurons: Vec<Neuron>,
    /// Bipolar and constant: weight per synapse, padded by zeros to whole words, and
    /// weight × (−1 if the presynaptic neuron is inhibitory), padded by `WINDOW` zeros
    /// (so at least to whole words too). Unipolar weights are read from `lrs`.
    weight: Vec<f64>,
    signed: Vec<f64>,
    /// `ring[slot·words..]`: synapses whose presynaptic neuron spiked at step
    /// slot (mod the ring's slots, `Topology::ring_slots`). Holds the spikes in flight.
    ring: Vec<u64>,
    /// Synapses whose postsynaptic neuron spiked at this step / the previous step
    /// (kept for plastic networks only).
    post_now: Vec<u64>,
    post_prev: Vec<u64>,
    /// Synapses with a spike arriving at this step (and one zero word of padding);
    /// only with W = 0 (with W fixed they are a local of the step).
    arrivals: Vec<u64>,
    /// Unipolar S_c as two bit planes (S_c = c0 + 2·c1, never 4: that toggles) and
    /// the LRS plane (w = 0.9 where set), padded by one zero word.
    c0: Vec<u64>,
    c1: Vec<u64>,
    lrs: Vec<u64>,
    /// Bipolar: synapses whose weight is exactly 1.0 / exactly 0.0, where a +Δw / −Δw
    /// clamps back to the same value and changes nothing.
    at_one: Vec<u64>,
    at_zero: Vec<u64>,
    /// (mean weight, LRS count): valid until a weight changes.
    stats: Option<(f64, u32)>,
}

impl State {
    /// Trial-start state (§3 "starts 0", weights per §2).
    pub fn new(topo: &Topology) -> State {
        let n = topo.synapses();
        let words = topo.words;
        let weight: Vec<f64> = match topo.synapse {
            SynapseType::Unipolar => Vec::new(),
            SynapseType::Bipolar => vec![BIPOLAR_START; n],
            SynapseType::Constant => topo.genome_weight.clone(),
        };
        // Padded with zeros to whole words (see `bipolar`).
        let mut weight = weight;
        if topo.synapse != SynapseType::Unipolar {
            weight.resize(words * 64, 0.0);
        }
        let mut lrs = vec![0u64; words + 1];
        if topo.synapse == SynapseType::Unipolar {
            for s in 0..n {
                lrs[s / 64] |= 1 << (s % 64);
            }
        }
        let mut neurons = vec![Neuron::START; topo.neurons];
        for (n, span) in neurons.iter_mut().zip(&topo.spans) {
            n.load_lrs(&lrs, span);
        }
        State {
            t: 0,
            inputs: [0.0; INPUTS],
            neurons,
            signed: (weight.iter().zip(&topo.sign).map(|(w, s)| s * w))
                .chain([0.0; WINDOW])
                .collect(),
            weight,
            ring: vec![0; topo.ring_slots() * words],
            post_now: vec![0; words],
            post_prev: vec![0; words],
            arrivals: vec![0; words + 1],
            c0: vec![0; words],
            c1: vec![0; words],
            lrs,
            at_one: vec![0; words],
            at_zero: vec![0; words],
            stats: None,
        }
    }

    /// §3.1 for input neurons: I_k = s_k.
    pub fn set_inputs(&mut self, inputs: &[f64; 6]) {
        self.inputs = *inputs;
    }

    /// `steps` processing steps; returns the spike counts of o0, o1 and the number of
    /// weight changes.
    pub fn run(&mut self, topo: &Topology, steps: u32) -> ([u32; 2], u32) {
        match topo.synapse {
            SynapseType::Constant => self.run_kind::<CONSTANT>(topo, steps),
            SynapseType::Bipolar => self.run_kind::<BIPOLAR>(topo, steps),
            SynapseType::Unipolar => self.run_kind::<UNIPOLAR>(topo, steps),
        }
    }

    fn run_kind<const K: u8>(&mut self, topo: &Topology, steps: u32) -> ([u32; 2], u32) {
        // With W fixed the step does not check each neuron's span against its sum's key
        // (`Inputs::fixed`): networks with a neuron too wide for it take the general step.
        let fixed = topo.fixed() && key_fits(K == UNIPOLAR, topo.widest);
        match if fixed { topo.words } else { 0 } {
            1 => self.run_words::<1, K>(topo, steps),
            2 => self.run_words::<2, K>(topo, steps),
            3 => self.run_words::<3, K>(topo, steps),
            4 => self.run_words::<4, K>(topo, steps),
            _ => self.run_words::<0, K>(topo, steps),
        }
    }

    fn run_words<const W: usize, const K: u8>(
        &mut self,
        topo: &Topology,
        steps: u32,
    ) -> ([u32; 2], u32) {
        let words = if W == 0 { topo.words } else { W };
        let (input_neurons, neurons) = self.neurons.split_at_mut(INPUTS);
        let mut run = Run::<W, K> {
            topo,
            t: self.t,
            neurons,
            ring: &mut self.ring[..ring_slots::<W>(topo) * words],
            post_now: &mut self.post_now[..words],
            post_prev: &mut self.post_prev[..words],
            arrivals: &mut self.arrivals,
            c0: &mut self.c0[..words],
            c1: &mut self.c1[..words],
            lrs: &mut self.lrs,
            at_one: &mut self.at_one[..words],
            at_zero: &mut self.at_zero[..words],
            weight: &mut self.weight,
            signed: &mut self.signed,
        };
        let (mut spikes, mut changes) = ([0u32; 2], 0);
        let mut done = 0;
        while done < steps {
            let chunk = (steps - done).min(INPUT_TRAIN as u32) as usize;
            let trains = input_trains(input_neurons, &self.inputs, run.t, chunk);
            for &input_spikes in &trains[..chunk] {
                let (s, c) = run.step(input_spikes);
                spikes[0] += u32::from(s[0]);
                spikes[1] += u32::from(s[1]);
                changes += c;
            }
            done += chunk as u32;
        }
        let ran = run.t - self.t;
        self.t = run.t;
        // Each step swapped the run's two post planes (see `Run::step`): after an odd
        // number of steps the one the last step wrote is `self.post_now`'s.
        if K != CONSTANT && ran % 2 == 1 {
            std::mem::swap(&mut self.post_now, &mut self.post_prev);
        }
        if changes > 0 {
            self.stats = None;
        }
        (spikes, changes)
    }

    /// Weight of synapse `s` now.
    pub fn weight(&self, topo: &Topology, s: usize) -> f64 {
        match topo.synapse {
            SynapseType::Unipolar if bit(&self.lrs, s) => UNIPOLAR_LRS,
            SynapseType::Unipolar => UNIPOLAR_HRS,
            _ => self.weight[s],
        }
    }

    /// (mean weight, synapses with w > 0.5) after the step; recomputed (without
    /// allocating) only after a weight changed.
    pub fn weight_stats(&mut self, topo: &Topology) -> (f64, u32) {
        if let Some(stats) = self.stats {
            return stats;
        }
        let n = topo.synapses();
        // The sum in storage order, and the count of w > 0.5 in a pass of its own, which
        // (for a slice) vectorises.
        let (sum, lrs) = match topo.synapse {
            SynapseType::Unipolar => (
                unipolar_sum(&self.lrs, n),
                // LRS (0.9) is w > 0.5, HRS (0.1) not; the plane is zero past synapse n.
                self.lrs.iter().map(|w| w.count_ones()).sum(),
            ),
            _ => {
                let weights = &self.weight[..n];
                let lrs = weights.iter().filter(|&&w| w > 0.5).count();
                (ordered_sum(weights.iter().copied()), lrs as u32)
            }
        };
        let stats = match n {
            0 => (0.0, 0),
            _ => (sum / n as f64, lrs),
        };
        self.stats = Some(stats);
        stats
    }

    /// LS of neuron `k` after the last step's decay: 2 if it spiked at the last step,
    /// 1 the step before, else 0.
    pub fn ls(&self, k: usize) -> u8 {
        match self.neurons[k].last_spike {
            u64::MAX => 0,
            last => 2u64.saturating_sub(self.t - 1 - last) as u8,
        }
    }

    /// Membrane potential of neuron `k`.
    pub fn membrane(&self, k: usize) -> f64 {
        self.neurons[k].m
    }

    /// Unipolar S_c of synapse `s` (0 for the other types).
    pub fn counter(&self, s: usize) -> u8 {
        u8::from(bit(&self.c0, s)) + 2 * u8::from(bit(&self.c1, s))
    }
}

/// §3.1–§3.3 of the input neurons for the next `steps` (≤ [`INPUT_TRAIN`]) processing
/// steps from step `t`, ahead of the others (see `input`). Element r holds the inputs that
/// spike at step t + r (bit k: input k).
fn input_trains(
    input_neurons: &mut [Neuron],
    inputs: &[f64; INPUTS],
    t: u64,
    steps: usize,
) -> [u8; INPUT_TRAIN] {
    let mut trains = [0u8; INPUT_TRAIN];
    for (k, (n, &s_k)) in input_neurons.iter_mut().zip(inputs).enumerate() {
        if let Some(last) = input_train(&mut n.m, s_k, steps, 1 << k, &mut trains) {
            n.last_spike = t + last as u64;
        }
    }
    trains
}

/// A run of processing steps: the state's arrays, each borrowed and sliced to its length
/// once per run (so that with W fixed the steps index them without a bounds check or a
/// reload), and the step count `t`, written back when the run ends.
struct Run<'a, const W: usize, const K: u8> {
    topo: &'a Topology,
    t: u64,
    /// The hidden and output neurons (the input neurons' trains are computed ahead).
    neurons: &'a mut [Neuron],
    ring: &'a mut [u64],
    /// The post planes of this step and the previous one (see [`State`]); each step
    /// swaps the two references.
    post_now: &'a mut [u64],
    post_prev: &'a mut [u64],
    arrivals: &'a mut [u64],
    c0: &'a mut [u64],
    c1: &'a mut [u64],
    /// The whole LRS plane, padded by one word (`Inputs::lrs`).
    lrs: &'a mut [u64],
    at_one: &'a mut [u64],
    at_zero: &'a mut [u64],
    weight: &'a mut [f64],
    signed: &'a mut [f64],
}

impl<const W: usize, const K: u8> Run<'_, W, K> {
    /// One processing step, §3.1–§3.6 in order, with the input neurons already
    /// updated (`input_spikes`: those that spike now, see [`input_trains`]).
    /// Returns whether o0, o1 spiked and the number of weight changes.
    #[inline(always)]
    fn step(&mut self, input_spikes: u8) -> ([bool; 2], u32) {
        let topo = self.topo;
        let words = if W == 0 { topo.words } else { W };
        let ring_mask = ring_slots::<W>(topo) - 1;
        let t = self.t;
        let now = (t as usize & ring_mask) * words;
        let prev = (t.wrapping_sub(1) as usize & ring_mask) * words;

        // §3.1 Input: spikes sent at t − d arrive now. With W fixed they are gathered in
        // registers, in an array of a fixed length that every neuron's two words are
        // within (so that reading them needs no bounds check, see `sum::extract`).
        let (delays, masks) = (&topo.delays[..], &topo.delay_masks[..]);
        let mut fixed = [0u64; MAX_FIXED_WORDS + 1];
        let arrivals: &[u64] = if W > 0 {
            // Gathered in an array of its own, which stays in registers (`fixed` is read
            // through a reference, so writes to it would be stores).
            let mut arrived = [0u64; W];
            gather_arrivals(&mut arrived, delays, masks, self.ring, t, ring_mask);
            fixed[..W].copy_from_slice(&arrived);
            &fixed
        } else {
            let arrived = &mut self.arrivals[..words];
            arrived.fill(0);
            gather_arrivals(arrived, delays, masks, self.ring, t, ring_mask);
            self.arrivals
        };

        // §3.1–§3.4 per neuron: input, membrane, spike, send. The input neurons are
        // done: their spikes are sent by one table row. With W fixed, the spikes sent
        // now and the synapses whose post spiked now are gathered in registers (`sent`,
        // `post_spiked`) and stored once below; else in place.
        let (mut sent, mut post_spiked) = ([0u64; W], [0u64; W]);
        let (slot, post_now): (&mut [u64], &mut [u64]) = if W > 0 {
            (&mut sent, &mut post_spiked)
        } else {
            self.post_now.fill(0);
            (&mut self.ring[now..now + words], &mut *self.post_now)
        };
        let sent_by_inputs = usize::from(input_spikes) * words;
        slot.copy_from_slice(&topo.input_out[sent_by_inputs..sent_by_inputs + words]);
        let out = &topo.out[INPUTS * words..];
        let inputs = Inputs {
            arrivals,
            fixed: W > 0,
            rule: topo.reading.input,
            lrs: self.lrs,
            signed: self.signed,
            states: &topo.signed_states,
        };
        let wiring = topo.spans[INPUTS..]
            .iter()
            .zip(out.chunks_exact(words))
            .zip(topo.inc[INPUTS * words..].chunks_exact(words));
        for (n, ((span, out), inc)) in self.neurons.iter_mut().zip(wiring) {
            let current = inputs.current(K == UNIPOLAR, K != BIPOLAR, span, n);
            let spiked = update(n, current, t);
            for w in 0..words {
                slot[w] |= out[w] & spiked;
            }
            if K != CONSTANT {
                for w in 0..words {
                    post_now[w] |= inc[w] & spiked;
                }
            }
        }
        if W > 0 {
            self.ring[now..now + W].copy_from_slice(&sent);
            if K != CONSTANT {
                self.post_now[..W].copy_from_slice(&post_spiked);
            }
        }
        let first_output = topo.neurons - OUTPUTS - INPUTS;
        let output_spiked = [
            self.neurons[first_output].last_spike == t,
            self.neurons[first_output + 1].last_spike == t,
        ];

        // §3.5 Plasticity.
        let changes = match K {
            UNIPOLAR => self.unipolar(now, prev),
            BIPOLAR => self.bipolar(now, prev),
            _ => 0,
        };

        // §3.6 Decay: LS = 3 now becomes "spiked at the previous step".
        if K != CONSTANT {
            std::mem::swap(&mut self.post_now, &mut self.post_prev);
        }
        self.t += 1;
        (output_spiked, changes)
    }
}

/// §3.2–§3.3 for one neuron with input `current`: membrane update, clamp, spike and
/// reset. Returns all ones if it spiked, else 0.
#[inline(always)]
fn update(n: &mut Neuron, current: f64, t: u64) -> u64 {
    let spiked = membrane_step(&mut n.m, current);
    n.last_spike = if spiked { t } else { n.last_spike };
    mask(spiked)
}

/// ORs into `arrived` (one bitset, zero on entry) the synapses of each delay d in
/// `delays` (their bitsets in `masks`) whose presynaptic neuron spiked at t − d (ring
/// slot t − d mod its length, `ring_mask` + 1).
#[inline(always)]
fn gather_arrivals(
    arrived: &mut [u64],
    delays: &[u32],
    masks: &[u64],
    ring: &[u64],
    t: u64,
    ring_mask: usize,
) {
    let words = arrived.len();
    for (&d, mask) in delays.iter().zip(masks.chunks_exact(words)) {
        let slot = (t.wrapping_sub(u64::from(d)) as usize & ring_mask) * words;
        let sent = &ring[slot..slot + words];
        for w in 0..words {
            arrived[w] |= mask[w] & sent[w];
        }
    }
}

/// Slots of the ring for the step with W words: [`FIXED_RING`] with W fixed (a constant,
/// so that slot indices are seen to be in bounds), else the topology's.
#[inline(always)]
fn ring_slots<const W: usize>(topo: &Topology) -> usize {
    if W > 0 {
        FIXED_RING
    } else {
        topo.ring_slots()
    }
}

/// The 64 entries of a per-synapse array (padded to whole words) of word `base / 64`.
#[inline(always)]
fn window_mut(padded: &mut [f64], base: usize) -> &mut [f64; 64] {
    (&mut padded[base..base + 64])
        .try_into()
        .expect("per-synapse arrays are padded to whole words")
}

/// All ones if `b`, else 0.
#[inline(always)]
fn mask(b: bool) -> u64 {
    u64::from(b).wrapping_neg()
}

/// Σ w from 0.0 in storage order over the `n` unipolar synapses, w chosen by the LRS
/// bit; word by word, so that a bit is a shift of a word already loaded.
fn unipolar_sum(lrs: &[u64], n: usize) -> f64 {
    let mut sum = 0.0;
    for (w, &bits) in lrs[..n.div_ceil(64)].iter().enumerate() {
        for b in 0..(n - w * 64).min(64) {
            sum += [UNIPOLAR_HRS, UNIPOLAR_LRS][(bits >> b & 1) as usize];
        }
    }
    sum
}

/// Σ w from 0.0 in the iterator's order (the reported mean weight sums in storage order,
/// see [`crate::network::StepReport::mean_weight`]).
fn ordered_sum(weights: impl Iterator<Item = f64>) -> f64 {
    weights.fold(0.0, |sum, w| sum + w)
}
