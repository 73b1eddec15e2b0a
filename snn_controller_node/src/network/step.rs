//! The mutable state of a network and one processing step (MODEL.md §3.1–§3.6).

use super::topology::{NodeSpan, Topology};
use super::{A, B, BIPOLAR_START, C, DELTA_W, M_THETA, UNIPOLAR_HRS, UNIPOLAR_LRS};
use crate::genome::{SynapseType, INPUTS, OUTPUTS};

/// Per-neuron state, kept together (one cache line holds several neurons).
#[derive(Debug, Clone, Copy)]
struct Neuron {
    /// Membrane potential m_k.
    m: f64,
    /// Two recent arrival patterns (bits over k's incoming synapses; 0 = empty) and
    /// their sums, valid unless `dirty`; `cache_next` is the slot to replace.
    cache_bits: [u64; 2],
    cache_sum: [f64; 2],
    cache_next: u8,
    /// Step of the last spike (u64::MAX: never), for [`State::ls`] and the outputs.
    last_spike: u64,
    /// An incoming weight changed since the cached sums were computed.
    dirty: bool,
}

/// §3 state. Bitsets are over synapses in storage order, `words` words each.
#[derive(Debug, Clone)]
pub(super) struct State {
    /// Processing steps done since the trial start.
    pub t: u64,
    /// s_k of the current robot step (§3.1: I_k = s_k for input neurons).
    inputs: [f64; INPUTS],
    neurons: Vec<Neuron>,
    /// Weight per synapse, and weight × (−1 if the presynaptic neuron is inhibitory).
    pub weight: Vec<f64>,
    signed: Vec<f64>,
    /// `ring[slot·words..]`: synapses whose presynaptic neuron spiked at step
    /// slot (mod ring length). Holds the spikes in flight.
    ring: Vec<u64>,
    /// Synapses whose postsynaptic neuron spiked at this step / the previous step
    /// (kept for plastic networks only).
    post_now: Vec<u64>,
    post_prev: Vec<u64>,
    /// Synapses with a spike arriving at this step.
    arrivals: Vec<u64>,
    /// Unipolar S_c as two bit planes (S_c = c0 + 2·c1, never 4: that toggles) and
    /// the LRS plane (w = 0.9 where set).
    c0: Vec<u64>,
    c1: Vec<u64>,
    lrs: Vec<u64>,
    /// Constant networks: (mean weight, LRS count) never change.
    constant_stats: (f64, u32),
}

/// §3.1 I_k of a hidden or output neuron: the sum over the synapses into k that have
/// a spike arriving now (storage range `span.in_lo..in_hi`, presynaptic ascending),
/// in order, from 0.0. Adding +0.0 for a synapse without an arrival leaves a sum that
/// started from +0.0 unchanged (such a sum is never −0.0), so the masked loop, the
/// all-arrived sum and 0.0 for none arrived are all that same sum, bit for bit; and
/// for fixed weights the sum depends on the arrival pattern only, so it can be cached.
#[inline(always)]
fn current(arrivals: &[u64], signed: &[f64], span: &NodeSpan, n: &mut Neuron) -> f64 {
    let (lo, hi) = (span.in_lo as usize, span.in_hi as usize);
    let weights = &signed[lo..hi];
    let len = weights.len();
    if len == 0 {
        return 0.0;
    }
    if len > 64 {
        // More than 64 synapses into one neuron (only with H > 56): bit by bit.
        let mut current = 0.0;
        for (s, w) in (lo..hi).zip(weights) {
            let arrived = (arrivals[s / 64] >> (s % 64)) & 1;
            current += f64::from_bits(w.to_bits() & arrived.wrapping_neg());
        }
        return current;
    }
    let all = u64::MAX >> (64 - len);
    let (word, offset) = (lo / 64, lo % 64);
    let low = u128::from(arrivals[word]);
    let high = u128::from(arrivals.get(word + 1).copied().unwrap_or(0));
    let mut bits = (((high << 64) | low) >> offset) as u64 & all;
    if bits == 0 {
        return 0.0;
    }
    // Arrival patterns recur (spiking is often periodic): remember the sums of the last
    // two patterns seen, until one of k's incoming weights changes.
    if n.dirty {
        n.cache_bits = [0, 0]; // pattern 0 never reaches the cache, so 0 means empty
        n.dirty = false;
    }
    if bits == n.cache_bits[0] {
        return n.cache_sum[0];
    }
    if bits == n.cache_bits[1] {
        return n.cache_sum[1];
    }
    let pattern = bits;
    let current = if bits == all {
        weights.iter().fold(0.0, |acc, w| acc + w)
    } else {
        let mut current = 0.0;
        for w in weights {
            current += f64::from_bits(w.to_bits() & (bits & 1).wrapping_neg());
            bits >>= 1;
        }
        current
    };
    let slot = usize::from(n.cache_next);
    n.cache_bits[slot] = pattern;
    n.cache_sum[slot] = current;
    n.cache_next ^= 1;
    current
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
            inputs: [0.0; INPUTS],
            neurons: vec![
                Neuron {
                    m: 0.0,
                    cache_bits: [0, 0],
                    cache_sum: [0.0, 0.0],
                    cache_next: 0,
                    last_spike: u64::MAX,
                    dirty: true
                };
                topo.neurons
            ],
            signed: weight.iter().zip(&topo.sign).map(|(w, s)| s * w).collect(),
            weight,
            ring: vec![0; topo.ring * words],
            post_now: vec![0; words],
            post_prev: vec![0; words],
            arrivals: vec![0; words],
            c0: vec![0; words],
            c1: vec![0; words],
            lrs,
            constant_stats: (0.0, 0),
        };
        state.constant_stats = state.sum_stats(topo);
        state
    }

    /// §3.1 for input neurons: I_k = s_k.
    pub fn set_inputs(&mut self, inputs: &[f64; 6]) {
        self.inputs = *inputs;
    }

    /// One processing step, §3.1–§3.6 in order. Returns whether o0, o1 spiked and
    /// the number of weight changes.
    pub fn step(&mut self, topo: &Topology) -> ([bool; 2], u32) {
        let words = topo.words;
        let ring_mask = topo.ring - 1;
        let t = self.t;

        // §3.1 Input: spikes sent at t − d arrive now.
        self.arrivals.fill(0);
        for d in &topo.delays {
            let slot = (t.wrapping_sub(u64::from(d.delay)) as usize) & ring_mask;
            self.arrivals[d.word as usize] |= d.mask & self.ring[slot * words + d.word as usize];
        }
        let now = (t as usize & ring_mask) * words;
        let prev = (t.wrapping_sub(1) as usize & ring_mask) * words;
        self.ring[now..now + words].fill(0);
        self.post_now.fill(0);

        // §3.1–§3.4 per neuron: input, membrane, spike, send.
        let plastic = topo.synapse != SynapseType::Constant;
        let (arrivals, signed) = (&self.arrivals, &self.signed);
        let slot = &mut self.ring[now..now + words];
        for (k, (span, n)) in topo.nodes.iter().zip(self.neurons.iter_mut()).enumerate() {
            let current = match self.inputs.get(k) {
                Some(&s_k) => s_k,
                None => current(arrivals, signed, span, n),
            };
            let v = (n.m + ((current + A) - B * n.m)).max(0.0);
            if v > M_THETA {
                n.m = C;
                n.last_spike = t;
                for e in &topo.out[span.out_lo as usize..span.out_hi as usize] {
                    slot[e.word as usize] |= e.mask;
                }
                // The post-spiked bitset is needed by plasticity only.
                if plastic {
                    for e in &topo.inc[span.inc_lo as usize..span.inc_hi as usize] {
                        self.post_now[e.word as usize] |= e.mask;
                    }
                }
            } else {
                n.m = v;
            }
        }
        let first_output = topo.neurons - OUTPUTS;
        let output_spiked = [
            self.neurons[first_output].last_spike == t,
            self.neurons[first_output + 1].last_spike == t,
        ];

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
                    self.neurons[topo.post[s] as usize].dirty = true;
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
                        self.neurons[topo.post[s] as usize].dirty = true;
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
