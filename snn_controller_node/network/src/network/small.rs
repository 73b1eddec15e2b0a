//! The neuron-major kernel for networks of at most 64 neurons (H ≤ 56): every set of
//! neurons is one `u64` (bit k: neuron k, in the index order of `topology`), and every
//! per-synapse quantity is kept per postsynaptic neuron as a word over its presynaptic
//! neurons. Bit for bit the same as `step` (and §3): only the bookkeeping differs.
//!
//! - Spikes: `s_prev` holds the neurons that spiked at t − 1. Inputs → hidden and hidden
//!   → outputs have delay 1, so those arrivals are `s_prev ∧ in1`.
//! - Hidden → hidden has delay |k − j| (k, j neuron indices of hidden neurons, whose
//!   difference is the position difference). Two rings of 64 words hold the spikes in
//!   flight as diagonals: bit k of `x[u]` = "k spiked at u + k", bit k of `y[u]` = "k
//!   spiked at u − k". The spikes from below that arrive at j at step t are then
//!   `x[t − j] ∧ inl[j]` (k spiked at t − (j − k)), those from above `y[t + j] ∧ inr[j]`;
//!   and j's own spike at t is bit j of exactly those two words. So a neuron reads and
//!   writes the same two words, and there is no fan-out over synapses at all. A slot is
//!   cleared one step before its first write (see `step`); 64 slots outlive every
//!   reader for any network of ≤ 64 neurons.
//! - Plasticity per postsynaptic neuron j: the coincident presynaptic neurons are
//!   `all[j] ∧ (s ∨ s_prev) ∧ (post now ∨ post prev) ∧ (s ∨ post now)` with the post
//!   terms all-ones or zero; unipolar S_c and LRS are per-post bit planes, bipolar
//!   `at_one` / `at_zero` as in `step`.
//! - Input sums: the ordered sum over the arrived presynaptic neurons (ascending index =
//!   §3.1's order), from a per-post cache keyed by the arrival pattern and the LRS bits
//!   (unipolar) or a per-post weight version (bipolar; plastic networks run here only in
//!   the tests that check both kernels).

use super::input::{input_train, membrane_step, INPUT_TRAIN};
use super::topology::Topology;
use super::{BIPOLAR_START, DELTA_W, UNIPOLAR_HRS, UNIPOLAR_LRS};
use crate::genome::{SynapseType, INPUTS, OUTPUTS};

/// Largest network this kernel runs.
pub(super) const MAX_NEURONS: usize = 64;

/// Entries of a neuron's input-sum cache (a power of two; 128 since issue 10 part 6, as
/// `sum.rs`: constant networks' sums miss less than with 64, at 3 KB per neuron).
const CACHE: usize = 128;
/// The cache index: the top log2(CACHE) bits of the key's hash.
const INDEX_SHIFT: u32 = 64 - CACHE.trailing_zeros();

const CONSTANT: u8 = 0;
const BIPOLAR: u8 = 1;
const UNIPOLAR: u8 = 2;

/// One cached input sum (key (0, _) never enters: it means empty).
#[derive(Debug, Clone, Copy)]
struct Entry {
    key: (u64, u64),
    sum: f64,
}

const EMPTY: Entry = Entry {
    key: (0, 0),
    sum: 0.0,
};

/// A hidden or output neuron: its wiring (words over presynaptic neurons) and state.
#[derive(Debug, Clone)]
struct Post {
    /// Presynaptic neurons with delay 1 (inputs of a hidden neuron, hidden of an output).
    in1: u64,
    /// Hidden presynaptic neurons below / above this one (hidden → hidden).
    inl: u64,
    inr: u64,
    /// All presynaptic neurons.
    all: u64,
    m: f64,
    /// Bipolar: bumped on every change of an incoming weight (part of the cache key).
    version: u64,
    /// Unipolar S_c = c0 + 2·c1 and the LRS plane, per presynaptic neuron.
    c0: u64,
    c1: u64,
    lrs: u64,
    /// Bipolar: incoming weights exactly 1.0 / 0.0.
    at_one: u64,
    at_zero: u64,
    cache: [Entry; CACHE],
}

/// §3 state of a network of at most [`MAX_NEURONS`] neurons.
#[derive(Debug, Clone)]
pub(super) struct State {
    pub t: u64,
    inputs: [f64; INPUTS],
    /// Membranes of the input neurons.
    m_in: [f64; INPUTS],
    posts: Vec<Post>,
    /// Neurons that spiked at t − 1 and t − 2.
    s_prev: u64,
    s_prev2: u64,
    x: [u64; 64],
    y: [u64; 64],
    /// Per presynaptic neuron: its sign, and the signed unipolar weights (HRS, LRS).
    sign: [f64; 64],
    states: [[f64; 2]; 64],
    /// Bipolar / constant, per post: weights and signed weights by presynaptic neuron.
    weight: Vec<[f64; 64]>,
    signed: Vec<[f64; 64]>,
    neurons: usize,
    stats: Option<(f64, u32)>,
}

impl State {
    /// Trial-start state; `None` if the network has more than [`MAX_NEURONS`] neurons.
    pub fn new(topo: &Topology) -> Option<State> {
        let n = topo.neurons;
        if n > MAX_NEURONS {
            return None;
        }
        let blank = Post {
            in1: 0,
            inl: 0,
            inr: 0,
            all: 0,
            m: 0.0,
            version: 0,
            c0: 0,
            c1: 0,
            lrs: 0,
            at_one: 0,
            at_zero: 0,
            cache: [EMPTY; CACHE],
        };
        let mut posts = vec![blank; n - INPUTS];
        let mut sign = [0.0; 64];
        let mut weight = vec![[0.0; 64]; n - INPUTS];
        let first_output = n - OUTPUTS;
        let hidden = |k: usize| (INPUTS..first_output).contains(&k);
        for s in 0..topo.synapses() {
            let (pre, post) = (topo.pre[s] as usize, topo.post[s] as usize);
            let p = &mut posts[post - INPUTS];
            let bit = 1u64 << pre;
            if hidden(pre) && hidden(post) {
                if pre < post {
                    p.inl |= bit;
                } else {
                    p.inr |= bit;
                }
            } else {
                p.in1 |= bit;
            }
            p.all |= bit;
            sign[pre] = topo.sign[s];
            weight[post - INPUTS][pre] = match topo.synapse {
                SynapseType::Constant => topo.genome_weight[s],
                _ => BIPOLAR_START,
            };
        }
        if topo.synapse == SynapseType::Unipolar {
            for p in &mut posts {
                p.lrs = p.all;
            }
        }
        let signed = (weight.iter())
            .map(|row| std::array::from_fn(|i| sign[i] * row[i]))
            .collect();
        Some(State {
            t: 0,
            inputs: [0.0; INPUTS],
            m_in: [0.0; INPUTS],
            posts,
            s_prev: 0,
            s_prev2: 0,
            x: [0; 64],
            y: [0; 64],
            sign,
            states: std::array::from_fn(|i| [sign[i] * UNIPOLAR_HRS, sign[i] * UNIPOLAR_LRS]),
            weight,
            signed,
            neurons: n,
            stats: None,
        })
    }

    pub fn set_inputs(&mut self, inputs: &[f64; 6]) {
        self.inputs = *inputs;
    }

    pub fn run(&mut self, synapse: SynapseType, steps: u32) -> ([u32; 2], u32) {
        match synapse {
            SynapseType::Constant => self.run_kind::<CONSTANT>(steps),
            SynapseType::Bipolar => self.run_kind::<BIPOLAR>(steps),
            SynapseType::Unipolar => self.run_kind::<UNIPOLAR>(steps),
        }
    }

    fn run_kind<const K: u8>(&mut self, steps: u32) -> ([u32; 2], u32) {
        let (mut spikes, mut changes) = ([0u32; 2], 0);
        let mut done = 0;
        while done < steps {
            let chunk = (steps - done).min(INPUT_TRAIN as u32) as usize;
            let trains = self.input_trains(chunk);
            for &input_spikes in &trains[..chunk] {
                let (s, c) = self.step::<K>(u64::from(input_spikes));
                spikes[0] += s[0];
                spikes[1] += s[1];
                changes += c;
            }
            done += chunk as u32;
        }
        if changes > 0 {
            self.stats = None;
        }
        (spikes, changes)
    }

    /// The input neurons ahead of the rest for the next `steps` processing steps (see
    /// `input`): element r holds the inputs that spike at step t + r (bit k: input k).
    fn input_trains(&mut self, steps: usize) -> [u8; INPUT_TRAIN] {
        let mut trains = [0u8; INPUT_TRAIN];
        for (k, (m, &s_k)) in self.m_in.iter_mut().zip(&self.inputs).enumerate() {
            input_train(m, s_k, steps, 1 << k, &mut trains);
        }
        trains
    }

    /// One processing step with the input neurons' spikes `s` (bits 0–5) given.
    #[inline(always)]
    fn step<const K: u8>(&mut self, input_spikes: u64) -> ([u32; 2], u32) {
        let t = self.t as usize;
        let n = self.neurons;
        let sp = self.s_prev;
        let mut s = input_spikes;
        // Slots whose first write is now (x: the lowest hidden neuron; y: the highest
        // neuron); their previous occupants are finished.
        self.x[t.wrapping_sub(INPUTS) & 63] = 0;
        self.y[t.wrapping_add(n - 1) & 63] = 0;
        for (j, p) in (INPUTS..).zip(self.posts.iter_mut()) {
            let xs = t.wrapping_sub(j) & 63;
            let ys = t.wrapping_add(j) & 63;
            let arrived = (sp & p.in1) | (self.x[xs] & p.inl) | (self.y[ys] & p.inr);
            let current = if arrived == 0 {
                0.0
            } else {
                let key1 = match K {
                    UNIPOLAR => p.lrs & arrived,
                    BIPOLAR => p.version,
                    _ => 0,
                };
                let hash = (arrived ^ key1.rotate_left(32)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
                // The top bits of the product depend on every bit of the key.
                let entry = &mut p.cache[(hash >> INDEX_SHIFT) as usize % CACHE];
                if entry.key == (arrived, key1) {
                    entry.sum
                } else {
                    let mut sum = 0.0;
                    let mut bits = arrived;
                    if K == UNIPOLAR {
                        while bits != 0 {
                            let i = bits.trailing_zeros() as usize % 64;
                            sum += self.states[i][(key1 >> i & 1) as usize];
                            bits &= bits - 1;
                        }
                    } else {
                        let row = &self.signed[j - INPUTS];
                        while bits != 0 {
                            sum += row[bits.trailing_zeros() as usize % 64];
                            bits &= bits - 1;
                        }
                    }
                    *entry = Entry {
                        key: (arrived, key1),
                        sum,
                    };
                    sum
                }
            };
            let bit = update(&mut p.m, current) & (1 << j);
            s |= bit;
            self.x[xs] |= bit;
            self.y[ys] |= bit;
        }
        let spiked = [(s >> (n - 2) & 1) as u32, (s >> (n - 1) & 1) as u32];

        // §3.5 Plasticity.
        let mut changes = 0;
        if K == UNIPOLAR {
            for (j, p) in (INPUTS..).zip(self.posts.iter_mut()) {
                let (now, prev) = (mask(s >> j & 1), mask(sp >> j & 1));
                let c = p.all & (s | sp) & (now | prev) & (s | now);
                let (b0, b1) = (p.c0, p.c1);
                let toggle = c & b0 & b1;
                p.c0 = !b0 & (c | b1);
                p.c1 = (c & (b1 ^ b0)) | (!c & b1 & b0);
                p.lrs ^= toggle;
                changes += toggle.count_ones();
            }
        } else if K == BIPOLAR {
            // Only posts that spiked at t or t − 1 have coincidences.
            let mut active = (s | sp) >> INPUTS;
            while active != 0 {
                let j = active.trailing_zeros() as usize + INPUTS;
                active &= active - 1;
                let p = &mut self.posts[j - INPUTS];
                let now = mask(s >> j & 1);
                // Post now, pre at t − 1 only: up; pre now, post at t − 1 only: down.
                let up = now & sp & !s & p.all & !p.at_one;
                let down = !now & s & p.all & !p.at_zero;
                if up | down == 0 {
                    continue;
                }
                let moved = (up | down).count_ones();
                changes += moved;
                p.version += u64::from(moved);
                p.at_zero &= !up;
                p.at_one &= !down;
                let weight = &mut self.weight[j - INPUTS];
                let signed = &mut self.signed[j - INPUTS];
                let mut bits = up;
                while bits != 0 {
                    let i = bits.trailing_zeros() as usize % 64;
                    let x = weight[i] + DELTA_W;
                    let new = if x < 1.0 { x } else { 1.0 };
                    if new == 1.0 {
                        p.at_one |= 1 << i;
                    }
                    weight[i] = new;
                    signed[i] = self.sign[i] * new;
                    bits &= bits - 1;
                }
                let mut bits = down;
                while bits != 0 {
                    let i = bits.trailing_zeros() as usize % 64;
                    let x = weight[i] - DELTA_W;
                    let new = if x > 0.0 { x } else { 0.0 };
                    if new == 0.0 {
                        p.at_zero |= 1 << i;
                    }
                    weight[i] = new;
                    signed[i] = self.sign[i] * new;
                    bits &= bits - 1;
                }
            }
        }
        self.s_prev2 = sp;
        self.s_prev = s;
        self.t += 1;
        (spiked, changes)
    }

    /// Weight of the synapse `pre → post` (it exists).
    pub fn weight(&self, synapse: SynapseType, pre: usize, post: usize) -> f64 {
        let p = &self.posts[post - INPUTS];
        match synapse {
            SynapseType::Unipolar if p.lrs >> pre & 1 == 1 => UNIPOLAR_LRS,
            SynapseType::Unipolar => UNIPOLAR_HRS,
            _ => self.weight[post - INPUTS][pre],
        }
    }

    /// (mean weight, synapses with w > 0.5), in storage order (post, then pre
    /// ascending); recomputed only after a weight changed.
    pub fn weight_stats(&mut self, synapse: SynapseType) -> (f64, u32) {
        if let Some(stats) = self.stats {
            return stats;
        }
        let (mut sum, mut count, mut lrs) = (0.0, 0u32, 0u32);
        if synapse == SynapseType::Unipolar {
            // The same sum, with the weight chosen by the LRS bit.
            for p in &self.posts {
                let mut bits = p.all;
                while bits != 0 {
                    let i = bits.trailing_zeros() as usize % 64;
                    sum += [UNIPOLAR_HRS, UNIPOLAR_LRS][(p.lrs >> i & 1) as usize];
                    bits &= bits - 1;
                }
                count += p.all.count_ones();
                lrs += (p.lrs & p.all).count_ones();
            }
            let stats = match count {
                0 => (0.0, 0),
                _ => (sum / f64::from(count), lrs),
            };
            self.stats = Some(stats);
            return stats;
        }
        for (p, row) in self.posts.iter().zip(&self.weight) {
            let mut bits = p.all;
            while bits != 0 {
                let i = bits.trailing_zeros() as usize % 64;
                let w = match synapse {
                    SynapseType::Unipolar if p.lrs >> i & 1 == 1 => UNIPOLAR_LRS,
                    SynapseType::Unipolar => UNIPOLAR_HRS,
                    _ => row[i],
                };
                sum += w;
                count += 1;
                lrs += u32::from(w > 0.5);
                bits &= bits - 1;
            }
        }
        let stats = if count == 0 {
            (0.0, 0)
        } else {
            (sum / f64::from(count), lrs)
        };
        self.stats = Some(stats);
        stats
    }

    /// LS of neuron `k` after the last step's decay.
    pub fn ls(&self, k: usize) -> u8 {
        if self.s_prev >> k & 1 == 1 {
            2
        } else {
            (self.s_prev2 >> k & 1) as u8
        }
    }

    pub fn membrane(&self, k: usize) -> f64 {
        match k.checked_sub(INPUTS) {
            None => self.m_in[k],
            Some(j) => self.posts[j].m,
        }
    }

    /// Unipolar S_c of `pre → post` (0 for the other types).
    pub fn counter(&self, pre: usize, post: usize) -> u8 {
        let p = &self.posts[post - INPUTS];
        (p.c0 >> pre & 1) as u8 + 2 * (p.c1 >> pre & 1) as u8
    }
}

/// §3.2–§3.3 for one neuron with input `current` ([`membrane_step`]); all ones if it
/// spiked, else 0.
#[inline(always)]
fn update(m: &mut f64, current: f64) -> u64 {
    mask(u64::from(membrane_step(m, current)))
}

/// All ones if `b` is 1, 0 if it is 0.
#[inline(always)]
fn mask(b: u64) -> u64 {
    b.wrapping_neg()
}
