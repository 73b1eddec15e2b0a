//! §3.5's plasticity rules inside a processing step: the unipolar switch after S_n
//! coincidences and the bipolar ±Δw step, as methods of the step's [`Run`] (the state's
//! arrays borrowed once per robot step). Called by `Run::step` after the neurons'
//! updates; the bit planes and padding they rely on are described in the parent module.

use super::{window_mut, Run};
use crate::network::topology::SignPost;
use crate::network::DELTA_W;
use crate::reading::CoincidenceRule;

impl<const W: usize, const K: u8> Run<'_, W, K> {
    /// §3.5 unipolar: S_c + 1 on coincidence, else max(S_c − 1, 0); at S_n = 4 toggle
    /// 0.9 ↔ 0.1 and S_c ← 0. S_c = c0 + 2·c1 as bit planes. Coincidence LS_i + LS_j >
    /// 4 ⇔ both spiked at t or t − 1 and at least one at t; under `coincidence=consecutive`
    /// LS_i + LS_j = 5 ⇔ that, but not both at t.
    #[inline(always)]
    pub(super) fn unipolar(&mut self, now: usize, prev: usize) -> u32 {
        let topo = self.topo;
        let words = if W == 0 { topo.words } else { W };
        let (pre, pre_prev) = (&self.ring[now..now + words], &self.ring[prev..prev + words]);
        let (post, post_prev) = (&self.post_now[..words], &self.post_prev[..words]);
        let (c0, c1, lrs) = (
            &mut self.c0[..words],
            &mut self.c1[..words],
            &mut self.lrs[..words],
        );
        let sign_posts = &topo.sign_post[..words * 64];
        // Under `coincidence=consecutive` two spikes at the same step (3 + 3) are none.
        let same_step = match topo.reading.coincidence {
            CoincidenceRule::Any => 0,
            CoincidenceRule::Consecutive => u64::MAX,
        };
        let mut changes = 0;
        for w in 0..words {
            let c = (pre[w] | pre_prev[w])
                & (post[w] | post_prev[w])
                & (pre[w] | post[w])
                & !(pre[w] & post[w] & same_step);
            let (b0, b1) = (c0[w], c1[w]);
            let toggle = c & b0 & b1;
            c0[w] = !b0 & (c | b1);
            c1[w] = (c & (b1 ^ b0)) | (!c & b1 & b0);
            lrs[w] ^= toggle;
            // The postsynaptic neurons' copies of their LRS bits follow each toggle,
            // and each is counted here (baseline x86-64 has no POPCNT).
            let base = w * 64;
            let sign_post: &[SignPost; 64] = sign_posts[base..base + 64]
                .try_into()
                .expect("sign_post is padded to whole words");
            let mut bits = toggle;
            while bits != 0 {
                let i = bits.trailing_zeros() as usize % 64;
                let SignPost { post, rank, .. } = sign_post[i];
                if let Some(n) = self.neurons.get_mut(post as usize) {
                    n.toggle_lrs(rank as usize);
                }
                changes += 1;
                bits &= bits - 1;
            }
        }
        changes
    }

    /// §3.5 bipolar: on coincidence, +Δw if LS_j > LS_i (post spiked now, pre the step
    /// before), −Δw if LS_i > LS_j, none if equal; clamp to [0, 1]. A step changes w
    /// unless it is clamped back to where it was, which happens exactly at w = 1 (+Δw)
    /// and w = 0 (−Δw): those synapses are masked out by `at_one` / `at_zero`, so every
    /// step that is taken is a change. Per-synapse arrays are padded to whole words, so
    /// a bit indexes a 64-entry window without a bounds check.
    #[inline(always)]
    pub(super) fn bipolar(&mut self, now: usize, prev: usize) -> u32 {
        let topo = self.topo;
        let words = if W == 0 { topo.words } else { W };
        let (pre, pre_prev) = (&self.ring[now..now + words], &self.ring[prev..prev + words]);
        let (post, post_prev) = (&self.post_now[..words], &self.post_prev[..words]);
        let (at_one, at_zero) = (&mut self.at_one[..words], &mut self.at_zero[..words]);
        let weights = &mut self.weight[..words * 64];
        let signeds = &mut self.signed[..words * 64];
        let sign_posts = &topo.sign_post[..words * 64];
        let mut changes = 0;
        for w in 0..words {
            let c = (pre[w] | pre_prev[w]) & (post[w] | post_prev[w]) & (pre[w] | post[w]);
            let up = c & post[w] & !pre[w] & !at_one[w];
            let down = c & pre[w] & !post[w] & !at_zero[w];
            // A step leaves 0 (up) or 1 (down); reaching 1 or 0 is marked below.
            at_zero[w] &= !up;
            at_one[w] &= !down;
            let base = w * 64;
            let weight = window_mut(weights, base);
            let signed = window_mut(signeds, base);
            let sign_post: &[SignPost; 64] = sign_posts[base..base + 64]
                .try_into()
                .expect("sign_post is padded to whole words");
            for (mut bits, up) in [(up, true), (down, false)] {
                while bits != 0 {
                    let i = bits.trailing_zeros() as usize % 64;
                    // clamp(w ± Δw, 0, 1) with one bound: w + Δw > 0, w − Δw < 1.
                    let new = if up {
                        let x = weight[i] + DELTA_W;
                        if x < 1.0 {
                            x
                        } else {
                            1.0
                        }
                    } else {
                        let x = weight[i] - DELTA_W;
                        if x > 0.0 {
                            x
                        } else {
                            0.0
                        }
                    };
                    if up && new == 1.0 {
                        at_one[w] |= 1 << i;
                    }
                    if !up && new == 0.0 {
                        at_zero[w] |= 1 << i;
                    }
                    weight[i] = new;
                    signed[i] = sign_post[i].sign * new;
                    // Every visited bit is a change: counted here, not by a popcount
                    // (baseline x86-64 has no POPCNT; `count_ones` is ≈ 15 instructions).
                    changes += 1;
                    bits &= bits - 1;
                }
            }
        }
        changes
    }
}
