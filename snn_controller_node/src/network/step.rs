//! The mutable state of a network and one processing step (MODEL.md §3.1–§3.6).

use super::topology::Topology;
use super::{A, B, BIPOLAR_START, C, DELTA_W, M_THETA, UNIPOLAR_HRS, UNIPOLAR_LRS};
use crate::genome::{SynapseType, INPUTS, OUTPUTS};

/// §3 state. Bitsets are over synapses in storage order, `words` words each.
#[derive(Debug, Clone)]
pub(super) struct State {
    /// Processing steps done since the trial start.
    pub t: u64,
    /// I_k of the current step; inputs at 0..6 hold s_k.
    current: Vec<f64>,
    pub membrane: Vec<f64>,
    /// Step of each neuron's last spike (u64::MAX: never), for [`State::ls`].
    last_spike: Vec<u64>,
    /// Weight per synapse, and weight × (−1 if the presynaptic neuron is inhibitory).
    pub weight: Vec<f64>,
    signed: Vec<f64>,
    /// `ring[slot·words..]`: synapses whose presynaptic neuron spiked at step
    /// slot (mod ring length). Holds the spikes in flight.
    ring: Vec<u64>,
    /// Synapses whose postsynaptic neuron spiked at this step / the previous step.
    post_now: Vec<u64>,
    post_prev: Vec<u64>,
    arrivals: Vec<u64>,
    /// Unipolar S_c as two bit planes (S_c = c0 + 2·c1, never 4: that toggles) and
    /// the LRS plane (w = 0.9 where set).
    c0: Vec<u64>,
    c1: Vec<u64>,
    lrs: Vec<u64>,
    /// Neurons that spiked at this step (scratch).
    spiked: Vec<u32>,
    /// Constant networks: (mean weight, LRS count) never change.
    constant_stats: (f64, u32),
}

fn bit(bits: &[u64], s: usize) -> bool {
    bits[s / 64] >> (s % 64) & 1 == 1
}

impl State {
    /// Trial-start state (§3 "starts 0", weights per §2).
    pub fn new(topo: &Topology) -> State {
        let n = topo.synapses();
        let words = topo.words;
        let weight: Vec<f64> = match topo.synapse {
            SynapseType::Unipolar => vec![UNIPOLAR_LRS; n],
            SynapseType::Bipolar => vec![BIPOLAR_START; n],
            SynapseType::Constant => topo.genome_weight.clone(),
        };
        let mut lrs = vec![0u64; words];
        if topo.synapse == SynapseType::Unipolar {
            for s in 0..n {
                lrs[s / 64] |= 1 << (s % 64);
            }
        }
        let mut state = State {
            t: 0,
            current: vec![0.0; topo.neurons],
            membrane: vec![0.0; topo.neurons],
            last_spike: vec![u64::MAX; topo.neurons],
            signed: weight.iter().zip(&topo.sign).map(|(w, s)| s * w).collect(),
            weight,
            ring: vec![0; topo.ring * words],
            post_now: vec![0; words],
            post_prev: vec![0; words],
            arrivals: vec![0; words],
            c0: vec![0; words],
            c1: vec![0; words],
            lrs,
            spiked: Vec::with_capacity(topo.neurons),
            constant_stats: (0.0, 0),
        };
        state.constant_stats = state.sum_stats(topo);
        state
    }

    /// §3.1 for input neurons: I_k = s_k.
    pub fn set_inputs(&mut self, inputs: &[f64; 6]) {
        self.current[..INPUTS].copy_from_slice(inputs);
    }

    /// One processing step, §3.1–§3.6 in order. Returns whether o0, o1 spiked and
    /// the number of weight changes.
    pub fn step(&mut self, topo: &Topology) -> ([bool; 2], u32) {
        let words = topo.words;
        let ring_mask = topo.ring - 1;
        let t = self.t;

        // §3.1 Input: spikes sent at t − d arrive now; sum in storage order, which is
        // ascending presynaptic index per postsynaptic neuron, from 0.0.
        self.arrivals.fill(0);
        for d in &topo.delays {
            let slot = (t.wrapping_sub(u64::from(d.delay)) as usize) & ring_mask;
            self.arrivals[d.word as usize] |= d.mask & self.ring[slot * words + d.word as usize];
        }
        self.current[INPUTS..].fill(0.0);
        for (w, &word) in self.arrivals.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let s = w * 64 + bits.trailing_zeros() as usize;
                self.current[topo.post[s] as usize] += self.signed[s];
                bits &= bits - 1;
            }
        }

        // §3.2 Membrane, §3.3 Spike.
        self.spiked.clear();
        for (k, (m, &i)) in self.membrane.iter_mut().zip(&self.current).enumerate() {
            let mut v = *m + ((i + A) - B * *m);
            v = v.max(0.0);
            if v > M_THETA {
                v = C;
                self.spiked.push(k as u32);
                self.last_spike[k] = t;
            }
            *m = v;
        }

        // §3.4 Send: mark the synapses whose presynaptic neuron spiked now (the ring slot
        // of step t) and, for plasticity, those whose postsynaptic neuron did.
        let now = (t as usize & ring_mask) * words;
        let prev = (t.wrapping_sub(1) as usize & ring_mask) * words;
        self.ring[now..now + words].fill(0);
        self.post_now.fill(0);
        let first_output = topo.neurons - OUTPUTS;
        let mut output_spiked = [false; 2];
        for &k in &self.spiked {
            let k = k as usize;
            for e in &topo.out[topo.out_start[k] as usize..topo.out_start[k + 1] as usize] {
                self.ring[now + e.word as usize] |= e.mask;
            }
            for e in &topo.inc[topo.in_start[k] as usize..topo.in_start[k + 1] as usize] {
                self.post_now[e.word as usize] |= e.mask;
            }
            if k >= first_output {
                output_spiked[k - first_output] = true;
            }
        }

        // §3.5 Plasticity.
        let changes = match topo.synapse {
            SynapseType::Constant => 0,
            SynapseType::Unipolar => self.unipolar(topo, now, prev),
            SynapseType::Bipolar => self.bipolar(topo, now, prev),
        };

        // §3.6 Decay: LS = 3 now becomes "spiked at the previous step".
        std::mem::swap(&mut self.post_now, &mut self.post_prev);
        self.t += 1;
        (output_spiked, changes)
    }

    /// Coincidence mask of word `w`: LS_i + LS_j > 4 ⇔ both spiked at t or t − 1 and
    /// at least one at t. Also returns (pre spiked now, post spiked now).
    #[inline]
    fn coincidence(&self, now: usize, prev: usize, w: usize) -> (u64, u64, u64) {
        let (pre, pre_prev) = (self.ring[now + w], self.ring[prev + w]);
        let (post, post_prev) = (self.post_now[w], self.post_prev[w]);
        (
            (pre | pre_prev) & (post | post_prev) & (pre | post),
            pre,
            post,
        )
    }

    /// §3.5 unipolar: S_c + 1 on coincidence, else max(S_c − 1, 0); at S_n = 4 toggle
    /// 0.9 ↔ 0.1 and S_c ← 0. S_c = c0 + 2·c1 as bit planes.
    fn unipolar(&mut self, topo: &Topology, now: usize, prev: usize) -> u32 {
        let mut changes = 0;
        for w in 0..topo.words {
            let (c, _, _) = self.coincidence(now, prev, w);
            let (b0, b1) = (self.c0[w], self.c1[w]);
            let toggle = c & b0 & b1;
            self.c0[w] = !b0 & (c | b1);
            self.c1[w] = (c & (b1 ^ b0)) | (!c & b1 & b0);
            if toggle != 0 {
                self.lrs[w] ^= toggle;
                let mut bits = toggle;
                while bits != 0 {
                    let s = w * 64 + bits.trailing_zeros() as usize;
                    let weight = if self.lrs[w] >> (s % 64) & 1 == 1 {
                        UNIPOLAR_LRS
                    } else {
                        UNIPOLAR_HRS
                    };
                    self.weight[s] = weight;
                    self.signed[s] = topo.sign[s] * weight;
                    changes += 1;
                    bits &= bits - 1;
                }
            }
        }
        changes
    }

    /// §3.5 bipolar: on coincidence, +Δw if LS_j > LS_i (post spiked now, pre the step
    /// before), −Δw if LS_i > LS_j, none if equal; clamp to [0, 1].
    fn bipolar(&mut self, topo: &Topology, now: usize, prev: usize) -> u32 {
        let mut changes = 0;
        for w in 0..topo.words {
            let (c, pre, post) = self.coincidence(now, prev, w);
            for (mut bits, delta) in [(c & post & !pre, DELTA_W), (c & pre & !post, -DELTA_W)] {
                while bits != 0 {
                    let s = w * 64 + bits.trailing_zeros() as usize;
                    let old = self.weight[s];
                    let new = (old + delta).clamp(0.0, 1.0);
                    if new != old {
                        self.weight[s] = new;
                        self.signed[s] = topo.sign[s] * new;
                        changes += 1;
                    }
                    bits &= bits - 1;
                }
            }
        }
        changes
    }

    /// (mean weight, synapses with w > 0.5) after the step.
    pub fn weight_stats(&self, topo: &Topology) -> (f64, u32) {
        match topo.synapse {
            SynapseType::Constant => self.constant_stats,
            _ => self.sum_stats(topo),
        }
    }

    fn sum_stats(&self, topo: &Topology) -> (f64, u32) {
        let n = topo.synapses();
        if n == 0 {
            return (0.0, 0);
        }
        let sum = self.weight.iter().fold(0.0, |acc, w| acc + w);
        let lrs = self.weight.iter().filter(|&&w| w > 0.5).count() as u32;
        (sum / n as f64, lrs)
    }

    /// LS of neuron `k` after the last step's decay: 2 if it spiked at the last step,
    /// 1 the step before, else 0.
    pub fn ls(&self, k: usize) -> u8 {
        match self.last_spike[k] {
            u64::MAX => 0,
            last => 2u64.saturating_sub(self.t - 1 - last) as u8,
        }
    }

    /// Unipolar S_c of synapse `s` (0 for the other types).
    pub fn counter(&self, s: usize) -> u8 {
        u8::from(bit(&self.c0, s)) + 2 * u8::from(bit(&self.c1, s))
    }
}
