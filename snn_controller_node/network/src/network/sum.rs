//! §3.1 input sums of hidden and output neurons, with a cache of recurring patterns.
//!
//! I_j is the sum, over the synapses into j with a spike arriving now, of the signed
//! weights, in ascending presynaptic order, from 0.0 (under the readings `input=mean-in` /
//! `mean-arrived`, that sum divided once by the synapses into j / the spikes arrived,
//! [`crate::reading::InputRule`]). A sum that starts from +0.0 is
//! never −0.0 (x + (−x) = +0.0 and +0.0 + −0.0 = +0.0 under round-to-nearest), so adding
//! +0.0 for a synapse without an arrival leaves it unchanged bit for bit: the loop below,
//! which skips them, and 0.0 for "nothing arrived" are that same ordered sum. With fixed
//! weights the sum depends on the arrival pattern only, so it can be cached; unipolar
//! weights are one of two values chosen by the LRS bit, so there the key is the arrival
//! pattern plus the LRS bits of the synapses that arrived, and a toggle needs no
//! invalidation. Both fit one word: the arrival bits of a neuron's (at most 64) synapses,
//! and for unipolar neurons of at most [`KEYED_UNIPOLAR`] synapses the LRS bits above them;
//! a unipolar neuron with more (only with H > 24) sums uncached. Bipolar sums are not
//! cached: a bipolar post's weights move at nearly every step in trials, so a cache keyed
//! with a weight version hit only 31–39 % of lookups and cost more than it saved
//! (docs/model-notes/network.md, part 10).

use super::topology::{InSpan, MAX_FIXED_WORDS, WINDOW};
use crate::reading::InputRule;

/// Entries of a neuron's input-sum cache (a power of two; 128 since issue 10 part 5:
/// unipolar sums miss less than with 64, at 2 KB per neuron).
const CACHE: usize = 128;
/// The cache index: the top log2(CACHE) bits of the key's hash.
const INDEX_SHIFT: u32 = 64 - CACHE.trailing_zeros();
/// The most incoming synapses of a unipolar neuron whose sums are cached: its key holds
/// the arrival bits in the low half and their LRS bits in the high half of one word.
pub(super) const KEYED_UNIPOLAR: usize = 32;

/// Whether the sums of a neuron of `len` incoming synapses take the one-word key (and
/// the 64-bit arrival window): a unipolar key holds at most [`KEYED_UNIPOLAR`] synapses.
#[inline(always)]
pub(super) fn key_fits(unipolar: bool, len: usize) -> bool {
    len <= if unipolar { KEYED_UNIPOLAR } else { 64 }
}

/// One cached input sum: key (arrival bits over a neuron's incoming synapses, and for
/// unipolar neurons the LRS bits of those, shifted up by [`KEYED_UNIPOLAR`]) and its sum.
/// Key 0 never enters (a lookup has an arrival): it means empty.
#[derive(Debug, Clone, Copy)]
pub(super) struct Entry {
    key: u64,
    sum: f64,
}

/// Per-neuron state, kept together.
#[derive(Debug, Clone, Copy)]
pub(super) struct Neuron {
    /// Membrane potential m_k.
    pub m: f64,
    /// Step of the last spike (u64::MAX: never), for LS and the outputs.
    pub last_spike: u64,
    /// Unipolar: the LRS bits of k's incoming synapses (as they sit in the LRS plane
    /// from k's first synapse on, see [`Neuron::load_lrs`]), read by every lookup; the
    /// plane changes only on a toggle, so a copy here saves extracting them at every
    /// step.
    lrs: u64,
    /// Direct-mapped cache of recent input sums, indexed by a hash of the key.
    cache: [Entry; CACHE],
}

const EMPTY: Entry = Entry { key: 0, sum: 0.0 };

impl Neuron {
    /// Trial start: m = 0, never spiked, empty cache.
    pub const START: Neuron = Neuron {
        m: 0.0,
        last_spike: u64::MAX,
        lrs: 0,
        cache: [EMPTY; CACHE],
    };

    /// Flips the copied LRS bit of k's incoming synapse number `r` (from its first).
    #[inline(always)]
    pub fn toggle_lrs(&mut self, r: usize) {
        self.lrs ^= 1u64.wrapping_shl(r as u32);
    }

    /// Copies the LRS bits of the synapses `span` (k's incoming ones) from the LRS plane
    /// `lrs` (padded by one zero word), at the trial start; after that each toggle
    /// flips its bit ([`Neuron::toggle_lrs`]).
    #[inline]
    pub fn load_lrs(&mut self, lrs: &[u64], span: &InSpan) {
        if span.len <= 64 {
            self.lrs = extract(lrs, span, false);
        }
    }
}

/// The bits of a neuron's incoming synapses (at most 64) in a bitset padded by one
/// zero word; with `fixed`, one of MAX_FIXED_WORDS + 1 words or more (see
/// [`Inputs::fixed`]).
#[inline(always)]
fn extract(bits: &[u64], span: &InSpan, fixed: bool) -> u64 {
    // With `fixed`, every word index is below MAX_FIXED_WORDS: the remainder changes
    // nothing and shows the compiler both reads in bounds.
    let word = match fixed {
        true => span.word as usize % MAX_FIXED_WORDS,
        false => span.word as usize,
    };
    let pair = (u128::from(bits[word + 1]) << 64) | u128::from(bits[word]);
    (pair >> (span.offset & 63)) as u64 & span.mask
}

/// The [`WINDOW`] entries of a padded per-synapse array from synapse `lo` on.
#[inline(always)]
fn window<T>(padded: &[T], lo: usize) -> &[T; WINDOW] {
    padded[lo..lo + WINDOW]
        .try_into()
        .expect("per-synapse arrays are padded by WINDOW entries")
}

/// Bit `s` of a bitset.
pub(super) fn bit(bits: &[u64], s: usize) -> bool {
    bits[s / 64] >> (s % 64) & 1 == 1
}

/// Where a neuron's inputs come from: `arrivals` (synapses with a spike arriving now)
/// and, for unipolar networks, `lrs` (synapses in the LRS; read only for a neuron with
/// more than 64 incoming synapses, the others keep a copy of their bits), both padded
/// by one word; `signed` the signed weights (bipolar, constant) or `states` the signed HRS and LRS
/// weights (unipolar), all in storage order and padded by [`WINDOW`] entries.
pub(super) struct Inputs<'a> {
    pub arrivals: &'a [u64],
    /// The step's word count W is fixed (≤ [`MAX_FIXED_WORDS`]), `arrivals` has
    /// MAX_FIXED_WORDS + 1 words, and every neuron's sum fits its one-word key (the step
    /// takes W fixed only then, see [`key_fits`]).
    pub fixed: bool,
    /// §3.1 under the network's reading: the sum itself (MODEL.md) or a mean of it.
    pub rule: InputRule,
    pub lrs: &'a [u64],
    pub signed: &'a [f64],
    pub states: &'a [[f64; 2]],
}

impl Inputs<'_> {
    /// I_k for the neuron whose incoming synapses are `span`; `unipolar` (weights from
    /// the LRS bits) and `cached` (look the sum up in the neuron's cache: constant and
    /// unipolar, not bipolar) are constants at every (inlined) call.
    #[inline(always)]
    pub fn current(&self, unipolar: bool, cached: bool, span: &InSpan, n: &mut Neuron) -> f64 {
        let (lo, len) = (span.lo as usize, span.len as usize);
        if !self.fixed && !key_fits(unipolar, len) {
            return self.uncached(unipolar, span, n);
        }
        let bits = extract(self.arrivals, span, self.fixed);
        if bits == 0 {
            return 0.0;
        }
        if !cached {
            return self.scaled(self.signed_sum(lo, bits), len, bits);
        }
        let lrs = if unipolar { n.lrs & bits } else { 0 };
        let key = bits | lrs << KEYED_UNIPOLAR;
        // The top bits of the product depend on every bit of the key (as in `small`).
        let hash = key.wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let entry = &mut n.cache[(hash >> INDEX_SHIFT) as usize % CACHE];
        if entry.key == key {
            return entry.sum;
        }
        let sum = if unipolar {
            self.states_sum(lo, bits, lrs)
        } else {
            self.signed_sum(lo, bits)
        };
        // The key fixes the arrivals and so the divisor: the cache keeps the input itself.
        let current = self.scaled(sum, len, bits);
        *entry = Entry { key, sum: current };
        current
    }

    /// I_k of a neuron whose key would not fit a word: any of more than 64 synapses, or a
    /// unipolar one of more than [`KEYED_UNIPOLAR`] (the only kind that gets here with 64
    /// or fewer, see [`key_fits`]).
    #[cold]
    #[inline(never)]
    fn uncached(&self, unipolar: bool, span: &InSpan, n: &Neuron) -> f64 {
        let (lo, len) = (span.lo as usize, span.len as usize);
        if len > 64 {
            return self.wide(unipolar, lo, len);
        }
        let bits = extract(self.arrivals, span, self.fixed);
        if bits == 0 {
            return 0.0;
        }
        self.scaled(self.states_sum(lo, bits, n.lrs & bits), len, bits)
    }

    /// I_k from the sum of the arrived signed weights `sum` (`bits` the arrivals, not
    /// none; `len` the neuron's incoming synapses) under the reading's input rule,
    /// divided once.
    #[inline(always)]
    fn scaled(&self, sum: f64, len: usize, bits: u64) -> f64 {
        self.divided(sum, len, || bits.count_ones())
    }

    /// [`Inputs::scaled`] with the arrivals counted by `arrived` (called only under
    /// `input=mean-arrived`).
    #[inline(always)]
    fn divided(&self, sum: f64, len: usize, arrived: impl FnOnce() -> u32) -> f64 {
        match self.rule {
            InputRule::Sum => sum,
            InputRule::MeanIn => sum / len as f64,
            InputRule::MeanArrived => sum / f64::from(arrived()),
        }
    }

    /// Σ unipolar signed weight (HRS or LRS as `lrs` says) over the arrived synapses
    /// `bits` (from the neuron's first, `lo`), in ascending order from 0.0.
    #[inline(always)]
    fn states_sum(&self, lo: usize, bits: u64, lrs: u64) -> f64 {
        let states: &[[f64; 2]; WINDOW] = window(self.states, lo);
        let (mut current, mut arrived) = (0.0, bits);
        while arrived != 0 {
            let i = arrived.trailing_zeros() as usize % WINDOW;
            current += states[i][(lrs >> i & 1) as usize];
            arrived &= arrived - 1;
        }
        current
    }

    /// Σ signed weight over the arrived synapses `bits` (from the neuron's first, `lo`),
    /// in ascending order from 0.0.
    #[inline(always)]
    fn signed_sum(&self, lo: usize, bits: u64) -> f64 {
        let signed: &[f64; WINDOW] = window(self.signed, lo);
        let (mut current, mut arrived) = (0.0, bits);
        while arrived != 0 {
            current += signed[arrived.trailing_zeros() as usize % WINDOW];
            arrived &= arrived - 1;
        }
        current
    }

    /// More than 64 synapses into one neuron (only with H > 58): bit by bit, uncached.
    #[cold]
    fn wide(&self, unipolar: bool, lo: usize, len: usize) -> f64 {
        let (mut current, mut arrived) = (0.0, 0u32);
        for s in lo..lo + len {
            if bit(self.arrivals, s) {
                arrived += 1;
                current += if unipolar {
                    self.states[s][usize::from(bit(self.lrs, s))]
                } else {
                    self.signed[s]
                };
            }
        }
        if arrived == 0 {
            return 0.0;
        }
        self.divided(current, len, || arrived)
    }
}
