//! What the paper's tables fix about *evolvability*: the least share of runs solved by
//! generation g, per cell, from the mean and SD of "gens. to solve" in Tables 1 and 3
//! (docs/model-notes/readings.md, "The instrument"). Where [`super::paper`] constrains
//! generation 0, this constrains the runs that did not solve there, so a short pilot (or a
//! full study) can be held against the paper's evolvability, not only its first populations.
//!
//! **The bound.** Of n non-negative integers with sum S and sum of squares Q, k can exceed g
//! only if the least Σx² that k values ≥ g + 1 and n − k others can have, with sum S, is at
//! most Q. With A the k large values' sum, Σx² ≥ A²/k + (S − A)²/(n − k), least at
//! A = kS/n; when S/n < g + 1 that point is cut off by A ≥ k(g + 1), so the least is
//! k(g + 1)² + (S − k(g + 1))²/(n − k); and k(g + 1) ≤ S is needed in any case. The largest
//! such k, over every integer S and Q the printed mean and SD allow (rounded or truncated,
//! as [`super::paper::zero_counts`] takes them), is [`max_unsolved_by`]; at least n − k runs
//! were solved by g. Only the sum and the sum of squares are used (no enumeration), so the
//! bound is safe but can be weaker than the exact one (for unipolar phototaxis at g = 0 it
//! gives 22 of 30 where enumeration gives 28).
//!
//! The generation of each cell's check is chosen where its bound says most within a short
//! pilot (phototaxis ≤ 200 generations, T-maze ≤ 100):
//!
//! | cell | g | least solved by g, of 30 |
//! |---|---|---|
//! | phototaxis unipolar (0.26 or 0.76) | 10 | 30 |
//! | phototaxis bipolar, 14.7 (32.5) | 50 | 22 |
//! | phototaxis constant, 77.6 (130) | 200 | 19 |
//! | T-maze unipolar, 12.47 (10.7) | 50 | 28 |
//! | T-maze bipolar, 47.93 (70.8) | 100 | 16 |
//! | T-maze constant, 27.73 (38.9) | 50 | 14 |

use snn_arena::Task;
use snn_network::genome::SynapseType;

use super::paper::{UnipolarValue, PAPER_REPEATS};

/// A printed figure of the paper: its value and the unit of its last printed digit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Printed {
    /// As printed.
    pub value: f64,
    /// The unit of its last digit (0.01 for "0.26", 0.1 for "14.7").
    pub unit: f64,
}

impl Printed {
    /// The interval of true values that print as this, rounded or truncated:
    /// [value − unit/2, value + unit).
    fn range(self) -> (f64, f64) {
        (self.value - self.unit / 2.0, self.value + self.unit)
    }
}

/// The most of `n` non-negative integers with the printed mean and sample SD that can be
/// larger than `g` (module doc).
pub fn max_unsolved_by(n: usize, mean: Printed, sd: Printed, g: u64) -> usize {
    let nf = n as f64;
    let (mean_lo, mean_hi) = mean.range();
    let sd_hi = sd.range().1;
    let step = (g + 1) as f64;
    let lowest = (mean_lo * nf - 1e-9).ceil().max(0.0) as u64;
    let highest = (mean_hi * nf + 1e-9).floor() as u64;
    let mut most = 0;
    for sum in lowest..=highest {
        let s = sum as f64;
        let squares = (nf - 1.0) * sd_hi * sd_hi + s * s / nf;
        let fits = |k: usize| {
            let kf = k as f64;
            if kf * step > s {
                return false;
            }
            let least = if s / nf >= step {
                s * s / nf
            } else if k == n {
                return false;
            } else {
                kf * step * step + (s - kf * step).powi(2) / (nf - kf)
            };
            least <= squares + 1e-9
        };
        if let Some(k) = (0..=n).rev().find(|&k| fits(k)) {
            most = most.max(k);
        }
    }
    most
}

/// A cell's evolvability check: at least `least` of the paper's 30 runs were solved by
/// generation `generation`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolvedBy {
    /// The generation g.
    pub generation: u64,
    /// The least count of the paper's runs solved by g.
    pub least: usize,
    /// Where it comes from, shortly.
    pub source: &'static str,
}

impl SolvedBy {
    /// The least share (of [`PAPER_REPEATS`]).
    pub fn least_share(&self) -> f64 {
        self.least as f64 / f64::from(PAPER_REPEATS)
    }

    /// Whether a measured share's interval reaches the least share (to within rounding: the
    /// Wilson interval of n of n ends at 1 − 1e-16 or so).
    pub fn meets(&self, interval: (f64, f64)) -> bool {
        interval.1 >= self.least_share() - 1e-9
    }
}

/// Table 1's and Table 3's "gens. to solve" of a cell, as printed (phototaxis unipolar
/// under `pu`).
pub fn gens_to_solve(task: Task, synapse: SynapseType, pu: UnipolarValue) -> (Printed, Printed) {
    let p = |value, unit| Printed { value, unit };
    match (task, synapse) {
        (Task::Phototaxis, SynapseType::Unipolar) => match pu {
            UnipolarValue::Table => (p(0.26, 0.01), p(1.28, 0.01)),
            UnipolarValue::Text => (p(0.76, 0.01), p(1.28, 0.01)),
        },
        (Task::Phototaxis, SynapseType::Bipolar) => (p(14.7, 0.1), p(32.5, 0.1)),
        (Task::Phototaxis, SynapseType::Constant) => (p(77.6, 0.1), p(130.0, 0.1)),
        (Task::TMaze, SynapseType::Unipolar) => (p(12.47, 0.01), p(10.7, 0.1)),
        (Task::TMaze, SynapseType::Bipolar) => (p(47.93, 0.01), p(70.8, 0.1)),
        (Task::TMaze, SynapseType::Constant) => (p(27.73, 0.01), p(38.9, 0.1)),
    }
}

/// The generation of a cell's check (module doc's table).
pub fn check_generation(task: Task, synapse: SynapseType) -> u64 {
    match (task, synapse) {
        (Task::Phototaxis, SynapseType::Unipolar) => 10,
        (Task::Phototaxis, SynapseType::Bipolar) => 50,
        (Task::Phototaxis, SynapseType::Constant) => 200,
        (Task::TMaze, SynapseType::Unipolar | SynapseType::Constant) => 50,
        (Task::TMaze, SynapseType::Bipolar) => 100,
    }
}

/// The evolvability check of cell (task, synapse) under the unipolar value `pu`.
pub fn solved_by(task: Task, synapse: SynapseType, pu: UnipolarValue) -> SolvedBy {
    let (mean, sd) = gens_to_solve(task, synapse, pu);
    let generation = check_generation(task, synapse);
    let n = PAPER_REPEATS as usize;
    let source = match task {
        Task::Phototaxis => "Table 1, gens. to solve",
        Task::TMaze => "Table 3, gens. to solve",
    };
    SolvedBy {
        generation,
        least: n - max_unsolved_by(n, mean, sd, generation),
        source,
    }
}

/// The longest check generation of `task`: a pilot must run at least this long.
pub fn pilot_generations(task: Task) -> u64 {
    SynapseType::ALL
        .iter()
        .map(|&s| check_generation(task, s))
        .max()
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The module doc's table, and one bound checked by hand: T-maze unipolar has Σx ≤ 374
    /// and Σx² ≤ 29 · 10.8² + 30 · 12.48² ≈ 8 055; three runs past 50 would need
    /// 3 · 51² + (374 − 153)² / 27 ≈ 9 612, two need 2 · 51² + (374 − 102)² / 28 ≈ 7 844: at
    /// most 2 past 50, at least 28 of 30 solved by 50.
    #[test]
    fn the_tables_fix_the_least_shares_solved_by_g() {
        let least = |t, s, pu| solved_by(t, s, pu).least;
        for pu in UnipolarValue::BOTH {
            assert_eq!(least(Task::Phototaxis, SynapseType::Unipolar, pu), 30);
        }
        let pu = UnipolarValue::Table;
        assert_eq!(least(Task::Phototaxis, SynapseType::Bipolar, pu), 22);
        assert_eq!(least(Task::Phototaxis, SynapseType::Constant, pu), 19);
        assert_eq!(least(Task::TMaze, SynapseType::Unipolar, pu), 28);
        assert_eq!(least(Task::TMaze, SynapseType::Bipolar, pu), 16);
        assert_eq!(least(Task::TMaze, SynapseType::Constant, pu), 14);
        let (m, s) = gens_to_solve(Task::TMaze, SynapseType::Unipolar, pu);
        assert_eq!(max_unsolved_by(30, m, s, 50), 2);
        assert_eq!(max_unsolved_by(30, m, s, 20), 17);
        assert_eq!(pilot_generations(Task::Phototaxis), 200);
        assert_eq!(pilot_generations(Task::TMaze), 100);
    }

    /// The bound never contradicts a sample it could have come from: for made-up samples,
    /// the count past g is at most the bound computed from their own printed mean and SD.
    #[test]
    fn the_bound_holds_for_samples_it_could_come_from() {
        let samples: [&[u64]; 4] = [
            &[0, 0, 0, 3, 7, 12, 40, 41, 200, 0],
            &[5; 10],
            &[0, 0, 0, 0, 0, 0, 0, 0, 0, 90],
            &[51, 52, 53, 0, 0, 1, 2, 3, 4, 5],
        ];
        for sample in samples {
            let n = sample.len();
            let x: Vec<f64> = sample.iter().map(|&v| v as f64).collect();
            let mean = x.iter().sum::<f64>() / n as f64;
            let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
            let printed = |v: f64| Printed {
                value: (v * 100.0).round() / 100.0,
                unit: 0.01,
            };
            for g in [0, 1, 10, 50, 100] {
                let past = sample.iter().filter(|&&v| v > g).count();
                let bound = max_unsolved_by(n, printed(mean), printed(sd), g);
                assert!(
                    past <= bound,
                    "{sample:?} g={g}: {past} past, bound {bound}"
                );
            }
        }
        // A sample of ten 5s: nothing can lie past 5 (S = 50 leaves room for nine at 6 only
        // if Σx² allows, and the SD of 0 does not).
        let fives = Printed {
            value: 5.0,
            unit: 0.01,
        };
        let zero = Printed {
            value: 0.0,
            unit: 0.01,
        };
        assert_eq!(max_unsolved_by(10, fives, zero, 5), 0);
        assert_eq!(max_unsolved_by(10, fives, zero, 4), 10);
    }
}
