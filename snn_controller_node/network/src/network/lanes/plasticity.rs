//! §3.5 in the lanes: the unipolar switch and the bipolar step, as whole-word operations
//! on the LS planes; a weight that moves is written lane by lane, at the set bits of the
//! plane that says which.

use super::super::{DELTA_W, UNIPOLAR_HRS, UNIPOLAR_LRS};
use super::LaneNetworks;
use crate::reading::CoincidenceRule;

impl<const L: usize> LaneNetworks<L> {
    /// §3.5 unipolar: S_c counts coincidences up and their absence down; at S_n = 4 the
    /// weight toggles between LRS and HRS and S_c is 0 again.
    pub(super) fn unipolar(&mut self, prev: usize, changes: &mut [u32; L]) {
        let consecutive = self.reading.coincidence == CoincidenceRule::Consecutive;
        for w in 0..self.layout.words {
            let (pn, pp) = (self.sent[w], self.ring[prev + w]);
            let (qn, qp) = (self.post_now[w], self.post_prev[w]);
            let mut toggled = [0u64; L];
            for l in 0..L {
                let coincident = if consecutive {
                    (pn[l] & qp[l] & !qn[l]) | (pp[l] & !pn[l] & qn[l])
                } else {
                    (pn[l] & (qn[l] | qp[l])) | (pp[l] & qn[l])
                };
                let (c0, c1) = (self.c0[w][l], self.c1[w][l]);
                toggled[l] = coincident & c0 & c1;
                self.c0[w][l] = !c0 & (coincident | c1);
                self.c1[w][l] = (coincident & (c1 ^ c0)) | (!coincident & c1 & c0);
                self.lrs[w][l] ^= toggled[l];
            }
            for (l, bits) in toggled.into_iter().enumerate() {
                for e in set_bits(bits, w) {
                    let old = self.weight[e][l];
                    let new = if old == UNIPOLAR_LRS {
                        UNIPOLAR_HRS
                    } else {
                        UNIPOLAR_LRS
                    };
                    self.set_weight(e, l, new);
                    changes[l] += 1;
                }
            }
        }
    }

    /// §3.5 bipolar: +Δw when the postsynaptic neuron spiked now and the presynaptic one
    /// at the previous step only (LS 3 and 2), −Δw the other way round, clamped to [0, 1].
    pub(super) fn bipolar(&mut self, prev: usize, changes: &mut [u32; L]) {
        for w in 0..self.layout.words {
            let (pn, pp) = (self.sent[w], self.ring[prev + w]);
            let (qn, qp) = (self.post_now[w], self.post_prev[w]);
            for l in 0..L {
                let up = pp[l] & !pn[l] & qn[l];
                let down = pn[l] & qp[l] & !qn[l];
                for e in set_bits(up | down, w) {
                    let delta = if up >> (e % 64) & 1 == 1 {
                        DELTA_W
                    } else {
                        -DELTA_W
                    };
                    let old = self.weight[e][l];
                    let new = (old + delta).clamp(0.0, 1.0);
                    changes[l] += u32::from(new != old);
                    self.set_weight(e, l, new);
                }
            }
        }
    }
}

/// The entries of the set bits of word `w`'s `bits`, ascending.
#[inline(always)]
fn set_bits(mut bits: u64, w: usize) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (bits != 0).then(|| {
            let b = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            w * 64 + b
        })
    })
}
