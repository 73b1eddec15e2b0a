//! §3.1 input sums of hidden and output neurons, with a cache of recurring patterns.
//!
//! I_j is the sum, over the synapses into j with a spike arriving now, of the signed
//! weights, in ascending presynaptic order, from 0.0. A sum that starts from +0.0 is
//! never −0.0 (x + (−x) = +0.0 and +0.0 + −0.0 = +0.0 under round-to-nearest), so adding
//! +0.0 for a synapse without an arrival leaves it unchanged bit for bit: the masked
//! loop below, and 0.0 for "nothing arrived", are that same ordered sum. With fixed
//! weights the sum depends on the arrival pattern only, so it can be cached; unipolar
//! weights are one of two values chosen by the LRS bit, so there the key is the arrival
//! pattern plus the LRS bits of the synapses that arrived, and a toggle needs no
//! invalidation.

/// Per-neuron state, kept together (one cache line holds a neuron).
#[derive(Debug, Clone, Copy)]
pub(super) struct Neuron {
    /// Membrane potential m_k.
    pub m: f64,
    /// Step of the last spike (u64::MAX: never), for LS and the outputs.
    pub last_spike: u64,
    /// Two recent keys (arrival bits over k's incoming synapses, and for unipolar the
    /// LRS bits of those) and their sums; key (0, _) never enters, so it means empty.
    pub cache_key: [(u64, u64); 2],
    pub cache_sum: [f64; 2],
    /// The slot to replace next.
    pub cache_next: u8,
    /// An incoming weight changed since the cached sums were computed (bipolar).
    pub dirty: bool,
}

impl Neuron {
    /// Trial start: m = 0, never spiked, empty cache.
    pub const START: Neuron = Neuron {
        m: 0.0,
        last_spike: u64::MAX,
        cache_key: [(0, 0); 2],
        cache_sum: [0.0; 2],
        cache_next: 0,
        dirty: false,
    };
}

/// The `len` (1..=64) bits of a bitset starting at bit `lo`; `bits` has one zero word
/// of padding at the end.
#[inline(always)]
pub(super) fn extract(bits: &[u64], lo: usize, len: usize) -> u64 {
    let (word, offset) = (lo / 64, lo % 64);
    let pair = (u128::from(bits[word + 1]) << 64) | u128::from(bits[word]);
    (pair >> offset) as u64 & (u64::MAX >> (64 - len))
}

/// Bit `s` of a bitset.
pub(super) fn bit(bits: &[u64], s: usize) -> bool {
    bits[s / 64] >> (s % 64) & 1 == 1
}

/// Where a neuron's inputs come from: `arrivals` (synapses with a spike arriving now)
/// and, for unipolar networks, `lrs` (synapses in the LRS), both padded by one word;
/// `signed` the signed weights (bipolar, constant) or `states` the signed HRS and LRS
/// weights (unipolar), all in storage order.
pub(super) struct Inputs<'a> {
    pub arrivals: &'a [u64],
    pub lrs: &'a [u64],
    pub signed: &'a [f64],
    pub states: &'a [[f64; 2]],
}

impl Inputs<'_> {
    /// I_k for the neuron whose incoming synapses are `lo..lo + len`; `unipolar` is a
    /// constant at every (inlined) call.
    #[inline(always)]
    pub fn current(&self, unipolar: bool, lo: usize, len: usize, n: &mut Neuron) -> f64 {
        if len == 0 {
            return 0.0;
        }
        if len > 64 {
            return self.wide(unipolar, lo, len);
        }
        let bits = extract(self.arrivals, lo, len);
        if bits == 0 {
            return 0.0;
        }
        let lrs = if unipolar {
            extract(self.lrs, lo, len) & bits
        } else {
            0
        };
        if !unipolar && n.dirty {
            n.cache_key = [(0, 0); 2];
            n.dirty = false;
        }
        let key = (bits, lrs);
        if key == n.cache_key[0] {
            return n.cache_sum[0];
        }
        if key == n.cache_key[1] {
            return n.cache_sum[1];
        }
        let mut current = 0.0;
        if unipolar {
            for (i, states) in self.states[lo..lo + len].iter().enumerate() {
                let w = if lrs >> i & 1 == 1 { states[1] } else { states[0] };
                current += f64::from_bits(w.to_bits() & (bits >> i & 1).wrapping_neg());
            }
        } else {
            for (i, w) in self.signed[lo..lo + len].iter().enumerate() {
                current += f64::from_bits(w.to_bits() & (bits >> i & 1).wrapping_neg());
            }
        }
        let slot = usize::from(n.cache_next & 1);
        n.cache_key[slot] = key;
        n.cache_sum[slot] = current;
        n.cache_next ^= 1;
        current
    }

    /// More than 64 synapses into one neuron (only with H > 58): bit by bit, uncached.
    #[cold]
    fn wide(&self, unipolar: bool, lo: usize, len: usize) -> f64 {
        let mut current = 0.0;
        for s in lo..lo + len {
            if bit(self.arrivals, s) {
                current += if unipolar {
                    self.states[s][usize::from(bit(self.lrs, s))]
                } else {
                    self.signed[s]
                };
            }
        }
        current
    }
}
