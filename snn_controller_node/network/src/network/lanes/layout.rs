//! The dense layout of a lane bucket: every connection site of a network with `hidden`
//! hidden neurons (the bucket's capacity) as one *entry*, in the scalar kernel's storage
//! order (postsynaptic-major, presynaptic ascending), so that a lane's sum over the entries
//! of a neuron adds its arrived weights in the order the scalar kernel adds them.
//!
//! Neurons are numbered inputs `0..6`, hidden `6..6 + hidden`, outputs after them; a
//! network with fewer hidden neurons than the bucket leaves the last hidden slots without
//! synapses. Entries: for each hidden neuron b, the inputs then every other hidden
//! neuron; for each output, the inputs (only under `sites=io`) then every hidden neuron.
//! The layout is the same for every lane; which entries a lane's network occupies is the
//! lane's `present` plane.

use crate::genome::{INPUTS, OUTPUTS};

/// Where every site of a bucket sits, and the bit masks that are the same for every lane.
#[derive(Debug, Clone)]
pub(super) struct Layout {
    /// Hidden neurons of the bucket.
    pub hidden: usize,
    /// Neurons: inputs, `hidden`, outputs.
    pub neurons: usize,
    /// Entries (sites) and the 64-bit words a plane over them takes.
    pub entries: usize,
    pub words: usize,
    /// Slots of the ring of sent planes (a power of two above the longest delay).
    pub ring: usize,
    /// For each postsynaptic neuron (hidden, then outputs): its entries `start..end`.
    pub ranges: Vec<(usize, usize)>,
    /// For each entry: its presynaptic neuron.
    pub pre: Vec<u16>,
    /// For each presynaptic neuron (inputs, hidden): the plane of its entries.
    pub pre_masks: Vec<u64>,
    /// For each postsynaptic neuron: the plane of its entries.
    pub post_masks: Vec<u64>,
    /// The distinct delays, and for each the plane of its entries.
    pub delays: Vec<u32>,
    pub delay_masks: Vec<u64>,
}

impl Layout {
    /// The layout of `hidden` hidden neurons, with the input→output sites if `io`.
    pub fn new(hidden: usize, io: bool) -> Layout {
        let neurons = INPUTS + hidden + OUTPUTS;
        let (mut pre, mut delay, mut ranges) = (Vec::new(), Vec::new(), Vec::new());
        for b in 0..hidden {
            let start = pre.len();
            for i in 0..INPUTS {
                pre.push(i as u16);
                delay.push(1);
            }
            for a in (0..hidden).filter(|&a| a != b) {
                pre.push((INPUTS + a) as u16);
                delay.push(a.abs_diff(b) as u32);
            }
            ranges.push((start, pre.len()));
        }
        for _ in 0..OUTPUTS {
            let start = pre.len();
            let inputs = if io { INPUTS } else { 0 };
            for i in (0..inputs).chain(INPUTS..INPUTS + hidden) {
                pre.push(i as u16);
                delay.push(1);
            }
            ranges.push((start, pre.len()));
        }
        let entries = pre.len();
        let words = entries.div_ceil(64).max(1);
        let plane = |keep: &dyn Fn(usize) -> bool| {
            let mut p = vec![0u64; words];
            for e in (0..entries).filter(|&e| keep(e)) {
                p[e / 64] |= 1 << (e % 64);
            }
            p
        };
        let pre_masks = (0..INPUTS + hidden)
            .flat_map(|i| plane(&|e| pre[e] as usize == i))
            .collect();
        let post_masks = ranges
            .iter()
            .flat_map(|&(s, end)| plane(&|e| (s..end).contains(&e)))
            .collect();
        let mut delays: Vec<u32> = delay.clone();
        delays.sort_unstable();
        delays.dedup();
        let delay_masks = delays
            .iter()
            .flat_map(|&d| plane(&|e| delay[e] == d))
            .collect();
        let longest = delays.last().copied().unwrap_or(1) as usize;
        Layout {
            hidden,
            neurons,
            entries,
            words,
            ring: (longest + 1).next_power_of_two().max(2),
            ranges,
            pre,
            pre_masks,
            post_masks,
            delays,
            delay_masks,
        }
    }

    /// The entry of the synapse `pre → post` (kernel neuron numbers), if it is a site.
    pub fn entry(&self, pre: usize, post: usize) -> Option<usize> {
        let (start, end) = *self.ranges.get(post.checked_sub(INPUTS)?)?;
        let found = self.pre[start..end].binary_search(&(pre as u16)).ok()?;
        Some(start + found)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::genome::{site_count, SiteRule};

    /// Every site once, in ascending presynaptic order per postsynaptic neuron, with the
    /// delays of §3.4.
    #[test]
    fn entries_are_the_sites_in_storage_order() {
        for (hidden, io) in [(1, false), (4, true), (9, false), (12, true)] {
            let l = Layout::new(hidden, io);
            let rule = if io { SiteRule::Io } else { SiteRule::NoIo };
            assert_eq!(l.entries, site_count(hidden, rule));
            for &(s, e) in &l.ranges {
                assert!(l.pre[s..e].windows(2).all(|w| w[0] < w[1]));
            }
            assert_eq!(
                l.entry(INPUTS + 2, INPUTS),
                (hidden > 2).then_some(INPUTS + 1)
            );
            assert_eq!(l.entry(INPUTS, INPUTS), None);
            assert!(l.ring > *l.delays.last().unwrap() as usize);
        }
    }
}
