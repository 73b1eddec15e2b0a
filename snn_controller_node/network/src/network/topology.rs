//! The network's fixed structure, compiled from a genome for fast stepping.
//!
//! Neurons get one index each: inputs 0–5, hidden 6..6+H by position, outputs after.
//! Synapses are stored sorted by (postsynaptic index, presynaptic index), so the bits of
//! a bitset over synapses that belong to one postsynaptic neuron are contiguous and in
//! the summation order of MODEL.md §3.1. Per neuron there is a dense bitset (`words`
//! words) of its outgoing synapses and one of its incoming synapses, and per delay one
//! of the synapses with that delay: every bitset operation of a step is a fixed number
//! of whole-word operations.

use crate::genome::{is_legal_site, Genome, NodeRef, SynapseType, INPUTS, OUTPUTS};
use crate::reading::NetworkReading;

/// Entries of padding after the last synapse in the per-synapse weight arrays that the sums
/// (`sum::Inputs`) read, so that every neuron's window of 64 synapses from its first one is
/// in bounds and the miss loop indexes a fixed-size array (no bounds check per arrival).
pub(super) const WINDOW: usize = 64;

/// The largest word count W that the step is monomorphised for (a power of two: up to
/// 256 synapses, most of the GA's networks).
pub(super) const MAX_FIXED_WORDS: usize = 4;

/// The ring slots of a step with W fixed (a power of two: delays up to 63, so up to 64
/// hidden neurons): a fixed length lets every slot index be shown in bounds.
pub(super) const FIXED_RING: usize = 64;

impl Topology {
    /// Whether the step runs monomorphised for this network's word count: at most
    /// [`MAX_FIXED_WORDS`] words and a ring of at most [`FIXED_RING`] slots.
    pub fn fixed(&self) -> bool {
        self.words <= MAX_FIXED_WORDS && self.ring <= FIXED_RING
    }

    /// Ring slots the step keeps: [`FIXED_RING`] when [`Topology::fixed`], else `ring`.
    pub fn ring_slots(&self) -> usize {
        if self.fixed() {
            FIXED_RING
        } else {
            self.ring
        }
    }
}

/// Where neuron k's incoming synapses are in storage order: `lo..lo + len`; for
/// len ≤ 64 their bits in a bitset are `(word, word + 1) >> offset & mask` (mask = 0
/// without incoming synapses).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct InSpan {
    pub lo: u32,
    pub len: u32,
    pub word: u32,
    pub offset: u32,
    pub mask: u64,
}

/// What plasticity needs of a synapse: the sign of its presynaptic neuron (a bipolar
/// signed weight is sign × w) and, for a unipolar toggle, its postsynaptic neuron's index
/// among the non-input neurons (`u32::MAX` in the padding) and its place among that
/// neuron's incoming synapses (from `InSpan::lo`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SignPost {
    pub sign: f64,
    pub post: u32,
    pub rank: u32,
}

/// Immutable structure of a network.
#[derive(Debug, Clone)]
pub(super) struct Topology {
    pub synapse: SynapseType,
    pub hidden: usize,
    pub neurons: usize,
    /// Words of a bitset over synapses (at least 1).
    pub words: usize,
    /// Per synapse, in storage order.
    pub pre: Vec<u32>,
    pub post: Vec<u32>,
    pub sign: Vec<f64>,
    pub genome_weight: Vec<f64>,
    /// Per synapse, its delay (§3.4; for the device kernel, `device`).
    pub delay: Vec<u32>,
    /// Unipolar: per synapse, sign × (0.1, 0.9), the signed weight in HRS and LRS;
    /// padded by `WINDOW` entries (see `sum`).
    pub signed_states: Vec<[f64; 2]>,
    /// Per synapse, padded to `words · 64` entries (so that a bitset bit indexes a
    /// 64-entry window): the sign of its presynaptic neuron and where it is at its post.
    pub sign_post: Vec<SignPost>,
    /// Per neuron, its incoming synapses.
    pub spans: Vec<InSpan>,
    /// The most incoming synapses of any neuron.
    pub widest: usize,
    /// `out[k·words..]`: the synapses whose presynaptic neuron is k.
    pub out: Vec<u64>,
    /// `input_out[mask·words..]` for each of the 64 sets `mask` of input neurons (bit
    /// k: input k): the synapses whose presynaptic neuron is in the set.
    pub input_out: Vec<u64>,
    /// `inc[k·words..]`: the synapses whose postsynaptic neuron is k.
    pub inc: Vec<u64>,
    /// The delays that occur, ascending, and `delay_masks[i·words..]`: the synapses of
    /// delay `delays[i]`.
    pub delays: Vec<u32>,
    pub delay_masks: Vec<u64>,
    /// Ring length (a power of two greater than the largest delay).
    pub ring: usize,
    /// The §3.1/§3.5 reading the network runs under (MODEL.md's by default).
    pub reading: NetworkReading,
}

/// Index of a neuron in the network (see the module doc).
pub(super) fn neuron_index(r: NodeRef, hidden: usize) -> usize {
    match r {
        NodeRef::Input(k) => k as usize,
        NodeRef::Hidden(p) => INPUTS + p as usize,
        NodeRef::Output(o) => INPUTS + hidden + o as usize,
    }
}

/// MODEL.md §3.4: d = 1 for input→hidden and hidden→output, |pos_i − pos_j| hidden→hidden;
/// d = 1 for input→output too (`sites=io`: no neuron lies between the two layers' ends,
/// and the two delays of one are the other sites' 1).
pub(super) fn delay(from: NodeRef, to: NodeRef) -> u32 {
    match (from, to) {
        (NodeRef::Hidden(a), NodeRef::Hidden(b)) => u32::from(a.abs_diff(b)),
        _ => 1,
    }
}

fn set(bits: &mut [u64], s: usize) {
    bits[s / 64] |= 1 << (s % 64);
}

impl Topology {
    /// Compiles a genome. Connections at sites that are not legal for the genome under
    /// the reading's `sites`, and repeated sites after the first, are ignored
    /// ([`Genome::validate`] refuses both). An input→output synapse (`sites=io`)
    /// is one more synapse of its output, first in its sum with the other inputs'.
    pub fn new(genome: &Genome, reading: NetworkReading) -> Topology {
        let h = genome.hidden.len();
        let neurons = INPUTS + h + OUTPUTS;
        let mut seen = std::collections::HashSet::new();
        let mut syn: Vec<(usize, usize, u32, f64)> = genome
            .connections
            .iter()
            .filter(|c| {
                is_legal_site(c.from, c.to, h, reading.sites) && seen.insert((c.from, c.to))
            })
            .map(|c| {
                (
                    neuron_index(c.to, h),
                    neuron_index(c.from, h),
                    delay(c.from, c.to),
                    c.weight,
                )
            })
            .collect();
        syn.sort_by_key(|&(post, pre, _, _)| (post, pre));

        let excitatory = |pre: usize| pre < INPUTS || genome.hidden[pre - INPUTS].excitatory;
        let words = syn.len().div_ceil(64).max(1);
        let max_delay = syn.iter().map(|s| s.2).max().unwrap_or(1);
        let mut out = vec![0u64; neurons * words];
        let mut inc = vec![0u64; neurons * words];
        let mut by_delay = vec![0u64; (max_delay as usize + 1) * words];
        let mut spans = vec![
            InSpan {
                lo: 0,
                len: 0,
                word: 0,
                offset: 0,
                mask: 0
            };
            neurons
        ];
        for (s, &(post, pre, d, _)) in syn.iter().enumerate() {
            set(&mut out[pre * words..], s);
            set(&mut inc[post * words..], s);
            set(&mut by_delay[d as usize * words..], s);
            if spans[post].len == 0 {
                spans[post].lo = s as u32;
            }
            spans[post].len += 1;
        }
        for span in &mut spans {
            span.word = span.lo / 64;
            span.offset = span.lo % 64;
            span.mask = match span.len {
                0 => 0,
                len @ 1..=64 => u64::MAX >> (64 - len),
                _ => u64::MAX,
            };
        }
        let mut input_out = vec![0u64; (1 << INPUTS) * words];
        for (mask, row) in input_out.chunks_exact_mut(words).enumerate() {
            for k in (0..INPUTS).filter(|k| mask >> k & 1 == 1) {
                for (w, &o) in row.iter_mut().zip(&out[k * words..(k + 1) * words]) {
                    *w |= o;
                }
            }
        }
        let (mut delays, mut delay_masks) = (Vec::new(), Vec::new());
        for (d, mask) in by_delay.chunks_exact(words).enumerate() {
            if mask.iter().any(|&m| m != 0) {
                delays.push(d as u32);
                delay_masks.extend_from_slice(mask);
            }
        }
        let sign: Vec<f64> = syn
            .iter()
            .map(|s| if excitatory(s.1) { 1.0 } else { -1.0 })
            .collect();
        Topology {
            synapse: genome.synapse,
            hidden: h,
            neurons,
            words,
            pre: syn.iter().map(|s| s.1 as u32).collect(),
            post: syn.iter().map(|s| s.0 as u32).collect(),
            signed_states: (sign.iter())
                .map(|s| [s * super::UNIPOLAR_HRS, s * super::UNIPOLAR_LRS])
                .chain([[0.0; 2]; WINDOW])
                .collect(),
            sign_post: (sign.iter().zip(&syn).enumerate())
                .map(|(i, (&sign, s))| SignPost {
                    sign,
                    post: (s.0 - INPUTS) as u32,
                    rank: i as u32 - spans[s.0].lo,
                })
                .chain(std::iter::repeat(SignPost {
                    sign: 0.0,
                    post: u32::MAX,
                    rank: 0,
                }))
                .take(words * 64)
                .collect(),
            sign,
            genome_weight: syn.iter().map(|s| s.3).collect(),
            delay: syn.iter().map(|s| s.2).collect(),
            widest: spans.iter().map(|s| s.len as usize).max().unwrap_or(0),
            spans,
            out,
            input_out,
            inc,
            delays,
            delay_masks,
            ring: (max_delay as usize + 1).next_power_of_two(),
            reading,
        }
    }

    /// Number of synapses.
    pub fn synapses(&self) -> usize {
        self.pre.len()
    }

    /// Storage index of the synapse `from → to`, if present.
    pub fn find(&self, from: NodeRef, to: NodeRef) -> Option<usize> {
        let (pre, post) = (
            neuron_index(from, self.hidden) as u32,
            neuron_index(to, self.hidden) as u32,
        );
        (0..self.synapses()).find(|&s| self.pre[s] == pre && self.post[s] == post)
    }

    /// Index of a neuron, if it exists in this network.
    pub fn neuron(&self, r: NodeRef) -> Option<usize> {
        let ok = match r {
            NodeRef::Input(k) => (k as usize) < INPUTS,
            NodeRef::Hidden(p) => (p as usize) < self.hidden,
            NodeRef::Output(o) => (o as usize) < OUTPUTS,
        };
        ok.then(|| neuron_index(r, self.hidden))
    }
}
