//! What the paper's tables fix about generation 0, as constraints on the *share of first
//! populations* that hold a phototaxis solver or a T-maze controller reaching R1, and the
//! score of a reading against them (docs/model-notes/readings.md, "The instrument").
//!
//! **Phototaxis (Table 1, "gens. to solve").** Generations to solve are integers, 0 when the
//! first population held a solver, so a mean and SD over 30 repeats admit few splits:
//! - unipolar, Table 1's **0.26 (1.28)**: only 28 of 30 at 0 (the other two 1 and 7);
//!   the Results text's **0.76 (1.28)** instead admits 13 to 21 of 30 at 0
//!   ([`zero_counts`] enumerates every multiset; one of the two values is a typo and the paper
//!   does not say which, so both are carried);
//! - bipolar **14.7 (32.5)**: Σx = 441, Σx² = 29·32.5² + 30·14.7² ≈ 37 114, and k non-zero
//!   values need Σx² ≥ (Σx)²/k (Cauchy–Schwarz), so k ≥ 441²/37 114 = 5.2: at least 6 non-zero,
//!   **at most 24 of 30** at 0 ([`max_zeros`]);
//! - constant **77.6 (130)**: Σx = 2328, Σx² ≈ 670 753, k ≥ 8.1: **at most 21 of 30** at 0.
//!
//! **T-maze (Table 3).** Its text says no first population holds "even partial solutions"
//! (every fitness 8000), but then roulette weights are all equal, children are mutated copies
//! of random networks, and a run waits for its first R1-reacher, which comes with probability
//! ≈ 2p per generation (p: the chance that one evaluated random network reaches R1). A share s
//! of first populations holding one means (1 − p)^100 = 1 − s, and every run's generations to
//! solve are at least its wait for an R1-reacher, so the mean over runs is at least
//! (1 − s) / (1 − (1 − p)²). With Table 3's means (taken at two standard errors above, to
//! allow for 30 runs' sampling) that needs **s ≥ 0.65 (unipolar, 12.47 (10.7)), 0.35
//! (bipolar, 47.93 (70.8)), 0.47 (constant, 27.73 (38.9))** ([`min_r1_share`]); the text's
//! 8000 would be s = 0, and the two statements cannot both hold.

use snn_arena::Task;
use snn_network::genome::SynapseType;

/// Repeats per cell in the paper's study.
pub const PAPER_REPEATS: u32 = 30;

/// A constraint on the share of first populations holding a solver (phototaxis) or an
/// R1-reacher (T-maze): the share must lie in `[lo, hi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShareConstraint {
    /// Least share.
    pub lo: f64,
    /// Greatest share.
    pub hi: f64,
    /// Where it comes from, shortly.
    pub source: &'static str,
}

impl ShareConstraint {
    /// How far `share` lies outside `[lo, hi]` (0 inside).
    pub fn miss(&self, share: f64) -> f64 {
        (self.lo - share).max(share - self.hi).max(0.0)
    }

    /// Whether the interval `[lo, hi]` of a measured share meets the constraint.
    pub fn meets(&self, interval: (f64, f64)) -> bool {
        interval.0 <= self.hi && interval.1 >= self.lo
    }
}

/// Which of the paper's two unipolar phototaxis values the constraints take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnipolarValue {
    /// Table 1: 0.26 (1.28).
    Table,
    /// The Results text: 0.76 (1.28).
    Text,
}

impl UnipolarValue {
    /// Both, Table 1's first.
    pub const BOTH: [UnipolarValue; 2] = [UnipolarValue::Table, UnipolarValue::Text];

    /// Its short name in tables: `0.26` or `0.76`.
    pub fn label(self) -> &'static str {
        match self {
            UnipolarValue::Table => "0.26",
            UnipolarValue::Text => "0.76",
        }
    }
}

/// The constraint on cell (task, synapse) under the unipolar value `pu`.
pub fn share_constraint(task: Task, synapse: SynapseType, pu: UnipolarValue) -> ShareConstraint {
    let n = f64::from(PAPER_REPEATS);
    let c = |lo: f64, hi: f64, source| ShareConstraint { lo, hi, source };
    match (task, synapse, pu) {
        (Task::Phototaxis, SynapseType::Unipolar, UnipolarValue::Table) => {
            c(28.0 / n, 28.0 / n, "Table 1: 0.26 (1.28)")
        }
        (Task::Phototaxis, SynapseType::Unipolar, UnipolarValue::Text) => {
            c(13.0 / n, 21.0 / n, "Results text: 0.76 (1.28)")
        }
        (Task::Phototaxis, SynapseType::Bipolar, _) => c(0.0, 24.0 / n, "Table 1: 14.7 (32.5)"),
        (Task::Phototaxis, SynapseType::Constant, _) => c(0.0, 21.0 / n, "Table 1: 77.6 (130)"),
        (Task::TMaze, SynapseType::Unipolar, _) => c(0.65, 1.0, "Table 3: 12.47 (10.7)"),
        (Task::TMaze, SynapseType::Bipolar, _) => c(0.35, 1.0, "Table 3: 47.93 (70.8)"),
        (Task::TMaze, SynapseType::Constant, _) => c(0.47, 1.0, "Table 3: 27.73 (38.9)"),
    }
}

/// The Wilson score interval (95 %) of `hits` successes in `n` trials; (0, 1) for n = 0.
pub fn wilson(hits: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054;
    let (k, n) = (hits as f64, n as f64);
    let p = k / n;
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The zero counts of every multiset of `n` non-negative integers whose mean printed to
/// two decimals (rounded or truncated) is `mean` and whose sample SD printed the same way
/// is `sd`: partitions of each candidate sum into at most `n` parts.
pub fn zero_counts(n: usize, mean: f64, sd: f64) -> Vec<usize> {
    let prints = |x: f64, shown: f64| {
        let rounded = (x * 100.0).round() / 100.0;
        let truncated = (x * 100.0 + 1e-9).floor() / 100.0;
        (rounded - shown).abs() < 1e-9 || (truncated - shown).abs() < 1e-9
    };
    let sums = (0..=((mean + 0.01) * n as f64).ceil() as u64)
        .filter(|&s| prints(s as f64 / n as f64, mean));
    let mut zeros: Vec<usize> = Vec::new();
    for sum in sums {
        let mut parts = Vec::new();
        partitions(sum, sum, n, &mut parts, &mut |p: &[u64]| {
            let m = sum as f64 / n as f64;
            let ss: f64 = p.iter().map(|&x| (x as f64 - m).powi(2)).sum::<f64>()
                + (n - p.len()) as f64 * m * m;
            if prints((ss / (n - 1) as f64).sqrt(), sd) && !zeros.contains(&(n - p.len())) {
                zeros.push(n - p.len());
            }
        });
    }
    zeros.sort_unstable();
    zeros
}

/// Every partition of `left` into at most `slots` parts of at most `largest`, each passed
/// to `visit` as its parts (descending) after `prefix`.
fn partitions(
    left: u64,
    largest: u64,
    slots: usize,
    prefix: &mut Vec<u64>,
    visit: &mut impl FnMut(&[u64]),
) {
    if left == 0 {
        visit(prefix);
        return;
    }
    if slots == 0 {
        return;
    }
    for part in (1..=largest.min(left)).rev() {
        prefix.push(part);
        partitions(left - part, part, slots - 1, prefix, visit);
        prefix.pop();
    }
}

/// The most of `n` non-negative integers with mean `mean` and sample SD `sd` that can be 0:
/// k non-zero values with sum S need Σx² ≥ S²/k (Cauchy–Schwarz).
pub fn max_zeros(n: usize, mean: f64, sd: f64) -> usize {
    let nf = n as f64;
    let sum = mean * nf;
    let squares = (nf - 1.0) * sd * sd + nf * mean * mean;
    let nonzero = (sum * sum / squares).ceil() as usize;
    n - nonzero.min(n)
}

/// The least share s of first T-maze populations holding an R1-reacher that a mean of
/// generations to solve no larger than `mean_bound` allows, with 100 random networks a
/// population and two children a generation: the mean is at least (1 − s) / (1 − (1 − p)²)
/// with (1 − p)^100 = 1 − s (module doc). Found by bisection on p.
pub fn min_r1_share(mean_bound: f64) -> f64 {
    let wait = |p: f64| (1.0 - p).powi(100) / (1.0 - (1.0 - p).powi(2));
    let (mut lo, mut hi) = (1e-9, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if wait(mid) > mean_bound {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    1.0 - (1.0 - hi).powi(100)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The phototaxis bounds follow from Table 1 (and the text's 0.76) as the module doc
    /// says, by enumeration for unipolar and by Cauchy–Schwarz for the other two.
    #[test]
    fn table_1_fixes_the_phototaxis_shares() {
        assert_eq!(zero_counts(30, 0.26, 1.28), vec![28]);
        let text = zero_counts(30, 0.76, 1.28);
        assert_eq!((text[0], *text.last().unwrap()), (13, 21), "{text:?}");
        assert_eq!(max_zeros(30, 14.7, 32.5), 24);
        assert_eq!(max_zeros(30, 77.6, 130.0), 21);
        let pu = share_constraint(
            Task::Phototaxis,
            SynapseType::Unipolar,
            UnipolarValue::Table,
        );
        assert_eq!((pu.lo, pu.hi), (28.0 / 30.0, 28.0 / 30.0));
        let pu = share_constraint(Task::Phototaxis, SynapseType::Unipolar, UnipolarValue::Text);
        assert_eq!((pu.lo * 30.0, pu.hi * 30.0), (13.0, 21.0));
    }

    /// The T-maze bounds are Table 3's means two standard errors up, through
    /// [`min_r1_share`], rounded down to two decimals.
    #[test]
    fn table_3_fixes_least_r1_shares() {
        for (synapse, mean, sd) in [
            (SynapseType::Unipolar, 12.47, 10.7),
            (SynapseType::Bipolar, 47.93, 70.8),
            (SynapseType::Constant, 27.73, 38.9),
        ] {
            let bound = mean + 2.0 * sd / 30f64.sqrt();
            let s = (min_r1_share(bound) * 100.0).floor() / 100.0;
            let c = share_constraint(Task::TMaze, synapse, UnipolarValue::Table);
            assert_eq!(c.lo, s, "{synapse}: mean ≤ {bound:.2}");
        }
        // No R1-reacher in 9000 networks (the text's "8000 for all") would mean a wait of
        // about 1 / (2 · 3e-4) ≈ 1700 generations, past the 500 the study runs.
        assert!(min_r1_share(12.47) > 0.5);
    }

    #[test]
    fn wilson_intervals_and_misses() {
        let (lo, hi) = wilson(29, 30);
        assert!(
            (lo - 0.8333).abs() < 1e-3 && (hi - 0.9941).abs() < 1e-3,
            "{lo} {hi}"
        );
        let (lo, hi) = wilson(0, 30);
        assert!(lo == 0.0 && (hi - 0.1135).abs() < 1e-3, "{hi}");
        let c = ShareConstraint {
            lo: 0.2,
            hi: 0.4,
            source: "",
        };
        assert_eq!(c.miss(0.3), 0.0);
        assert!((c.miss(0.5) - 0.1).abs() < 1e-12 && (c.miss(0.1) - 0.1).abs() < 1e-12);
        assert!(c.meets((0.35, 0.6)) && !c.meets((0.41, 0.6)));
    }
}
