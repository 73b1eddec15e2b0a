//! The GA's roulette wheel (MODEL.md §9): each member's weight, and the pick.
//!
//! §9 selects parents "via fitness-proportionate selection". Phototaxis fitness is higher
//! the better, so its weight is the fitness itself. The T-maze's is lower the better, and
//! how it becomes a weight is the reading `roulette` ([`Roulette`]): MODEL.md's 8001 − f,
//! 1 / f, or linear rank weights.
//!
//! ```
//! use evolver::roulette::{roulette_pick, roulette_weight};
//! use snn_arena::Task;
//! assert_eq!(roulette_weight(Task::TMaze, 8000.0), 1.0);
//! assert_eq!(roulette_weight(Task::Phototaxis, 4000.0), 4000.0);
//! assert_eq!(roulette_pick(&[1.0, 3.0], 0.5), Some(1));
//! ```

use snn_arena::Task;

use crate::reading::Roulette;
use crate::stats::{worst_first, Individual};

/// Roulette weight given to a phototaxis controller whose fitness is not positive (§9 says
/// the weight is the fitness, "> 0"; a run that never moves toward the light could in
/// principle end at or below 0, and a zero or negative weight would break the wheel).
pub const MIN_ROULETTE_WEIGHT: f64 = 1e-9;

/// T-maze roulette weights are `TMAZE_WEIGHT_BASE − fitness` (§9): 1 for the worst (8000).
pub const TMAZE_WEIGHT_BASE: f64 = 8001.0;

/// The roulette weight of a controller with this fitness under MODEL.md's rule (§9):
/// phototaxis the fitness itself, T-maze 8001 − fitness; never below
/// [`MIN_ROULETTE_WEIGHT`].
pub fn roulette_weight(task: Task, fitness: f64) -> f64 {
    guarded(match task {
        Task::Phototaxis => fitness,
        Task::TMaze => TMAZE_WEIGHT_BASE - fitness,
    })
}

/// `w`, or [`MIN_ROULETTE_WEIGHT`] if `w` is not finite or not above it.
fn guarded(w: f64) -> f64 {
    if w.is_finite() && w > MIN_ROULETTE_WEIGHT {
        w
    } else {
        MIN_ROULETTE_WEIGHT
    }
}

/// The roulette weights of `population`, in its order, under `rule`. Phototaxis, and the
/// T-maze under `8001-f` (MODEL.md): [`roulette_weight`] of each fitness. T-maze under
/// `inverse`: 1 / fitness (guarded as [`roulette_weight`] is). T-maze under `rank`: the
/// k-th of N in the deletion order [`worst_first`] (the worst fitness first, ties the
/// oldest first) weighs k, so the worst weighs 1 and the best N.
pub fn roulette_weights(task: Task, rule: Roulette, population: &[Individual]) -> Vec<f64> {
    let fitness = population.iter().map(|i| i.evaluation.fitness);
    match (task, rule) {
        (Task::Phototaxis, _) | (Task::TMaze, Roulette::Base8001) => {
            fitness.map(|f| roulette_weight(task, f)).collect()
        }
        (Task::TMaze, Roulette::Inverse) => fitness.map(|f| guarded(1.0 / f)).collect(),
        (Task::TMaze, Roulette::Rank) => {
            let mut weights = vec![0.0; population.len()];
            for (k, index) in worst_first(task, population).into_iter().enumerate() {
                weights[index] = (k + 1) as f64;
            }
            weights
        }
    }
}

/// The roulette wheel: for `u` in [0, 1), the first index whose cumulative weight exceeds
/// `u · Σ weights` (summed in order). `None` for an empty slice.
pub fn roulette_pick(weights: &[f64], u: f64) -> Option<usize> {
    let total: f64 = weights.iter().sum();
    let target = u * total;
    let mut cumulative = 0.0;
    for (k, w) in weights.iter().enumerate() {
        cumulative += w;
        if cumulative > target {
            return Some(k);
        }
    }
    weights.len().checked_sub(1)
}
