//! The network's fixed structure, compiled from a genome for fast stepping.
//!
//! Neurons get one index each: inputs 0–5, hidden 6..6+H by position, outputs after.
//! Synapses are stored sorted by (postsynaptic index, presynaptic index), so walking
//! the set bits of a bitset over synapses in ascending order visits, for each
//! postsynaptic neuron, its presynaptic neurons in ascending order: the summation order
//! of MODEL.md §3.1. Per neuron there is a sparse list of the bitset words its outgoing
//! synapses occupy, and the storage range of its incoming synapses; per delay, the words of the synapses with that delay.

use crate::genome::{is_legal_site, Genome, NodeRef, SynapseType, INPUTS, OUTPUTS};

/// One word of a bitset over synapses: `mask` at word index `word`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct WordMask {
    pub word: u32,
    pub mask: u64,
}

/// The synapses of delay `delay` that live in word `word`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct DelayMask {
    pub delay: u32,
    pub word: u32,
    pub mask: u64,
}

/// Where neuron k's synapses are: incoming `in_lo..in_hi` in storage order (storage is
/// sorted by postsynaptic neuron), outgoing words `out[out_lo..out_hi]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct NodeSpan {
    pub in_lo: u32,
    pub in_hi: u32,
    pub out_lo: u32,
    pub out_hi: u32,
    /// Words of k's incoming synapses: `inc[inc_lo..inc_hi]`.
    pub inc_lo: u32,
    pub inc_hi: u32,
}

/// Immutable structure of a network.
#[derive(Debug, Clone)]
pub(super) struct Topology {
    pub synapse: SynapseType,
    pub hidden: usize,
    pub neurons: usize,
    /// Words of a bitset over synapses.
    pub words: usize,
    /// Per synapse, in storage order.
    pub pre: Vec<u32>,
    pub post: Vec<u32>,
    pub sign: Vec<f64>,
    pub genome_weight: Vec<f64>,
    /// Per neuron, where its synapses are.
    pub nodes: Vec<NodeSpan>,
    /// Words of each neuron's outgoing synapses (see [`NodeSpan`]).
    pub out: Vec<WordMask>,
    /// Words of each neuron's incoming synapses (see [`NodeSpan`]).
    pub inc: Vec<WordMask>,
    /// All (delay, word) groups with at least one synapse, delay ascending.
    pub delays: Vec<DelayMask>,
    /// Ring length (a power of two greater than the largest delay).
    pub ring: usize,
}

/// Index of a neuron in the network (see the module doc).
pub(super) fn neuron_index(r: NodeRef, hidden: usize) -> usize {
    match r {
        NodeRef::Input(k) => k as usize,
        NodeRef::Hidden(p) => INPUTS + p as usize,
        NodeRef::Output(o) => INPUTS + hidden + o as usize,
    }
}

/// MODEL.md §3.4: d = 1 for input→hidden and hidden→output, |pos_i − pos_j| hidden→hidden.
pub(super) fn delay(from: NodeRef, to: NodeRef) -> u32 {
    match (from, to) {
        (NodeRef::Hidden(a), NodeRef::Hidden(b)) => u32::from(a.abs_diff(b)),
        _ => 1,
    }
}

fn sparse_lists(groups: &[Vec<usize>]) -> (Vec<u32>, Vec<WordMask>) {
    let mut start = vec![0u32];
    let mut list: Vec<WordMask> = Vec::new();
    for synapses in groups {
        let begin = list.len();
        // `synapses` is ascending, so words come out ascending.
        for &s in synapses {
            let (word, bit) = ((s / 64) as u32, 1u64 << (s % 64));
            let same_word = list.len() > begin && list.last().is_some_and(|l| l.word == word);
            match list.last_mut() {
                Some(last) if same_word => last.mask |= bit,
                _ => list.push(WordMask { word, mask: bit }),
            }
        }
        start.push(list.len() as u32);
    }
    (start, list)
}

impl Topology {
    /// Compiles a genome. Connections at sites that are not legal for the genome, and
    /// repeated sites after the first, are ignored ([`Genome::validate`] refuses both).
    pub fn new(genome: &Genome) -> Topology {
        let h = genome.hidden.len();
        let neurons = INPUTS + h + OUTPUTS;
        let mut seen = std::collections::HashSet::new();
        let mut syn: Vec<(usize, usize, u32, f64)> = genome
            .connections
            .iter()
            .filter(|c| is_legal_site(c.from, c.to, h) && seen.insert((c.from, c.to)))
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
        let count = syn.len();
        let words = count.div_ceil(64).max(1);
        let mut outgoing = vec![Vec::new(); neurons];
        let mut incoming = vec![Vec::new(); neurons];
        let max_delay = syn.iter().map(|s| s.2).max().unwrap_or(1);
        let mut by_delay = vec![vec![0u64; words]; max_delay as usize + 1];
        for (s, &(post, pre, d, _)) in syn.iter().enumerate() {
            outgoing[pre].push(s);
            incoming[post].push(s);
            by_delay[d as usize][s / 64] |= 1 << (s % 64);
        }
        let (out_start, out) = sparse_lists(&outgoing);
        let (inc_start, inc) = sparse_lists(&incoming);
        let mut in_lo = 0u32;
        let nodes = (0..neurons)
            .map(|k| {
                let in_hi = in_lo + incoming[k].len() as u32;
                let span = NodeSpan {
                    in_lo,
                    in_hi,
                    out_lo: out_start[k],
                    out_hi: out_start[k + 1],
                    inc_lo: inc_start[k],
                    inc_hi: inc_start[k + 1],
                };
                in_lo = in_hi;
                span
            })
            .collect();
        let delays = by_delay
            .iter()
            .enumerate()
            .flat_map(|(d, ws)| {
                ws.iter()
                    .enumerate()
                    .filter(|(_, m)| **m != 0)
                    .map(move |(w, &mask)| DelayMask {
                        delay: d as u32,
                        word: w as u32,
                        mask,
                    })
            })
            .collect();
        Topology {
            synapse: genome.synapse,
            hidden: h,
            neurons,
            words,
            pre: syn.iter().map(|s| s.1 as u32).collect(),
            post: syn.iter().map(|s| s.0 as u32).collect(),
            sign: syn
                .iter()
                .map(|s| if excitatory(s.1) { 1.0 } else { -1.0 })
                .collect(),
            genome_weight: syn.iter().map(|s| s.3).collect(),
            nodes,
            out,
            inc,
            delays,
            ring: (max_delay as usize + 1).next_power_of_two(),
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
