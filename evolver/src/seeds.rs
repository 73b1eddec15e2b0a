//! Seeds and random generators (MODEL.md §10).
//!
//! Every random draw of an experiment comes from a generator passed explicitly as
//! `&mut impl Rng`; there is no global generator and no wall clock. Two kinds of stream exist:
//!
//! - the *experiment* stream ([`experiment_rng`]): a ChaCha8 generator seeded from the
//!   experiment seed; the GA draws random genomes, roulette picks and mutations from it, in
//!   a fixed sequential order;
//! - the *trial* seeds ([`trial_seed`]): one `u64` per (experiment seed, individual, run index),
//!   mixed with SplitMix64, handed to `snn_arena::trial::Trial::new`. A trial can so be
//!   replayed alone, in process or over the ROS graph, and evaluations can run in parallel in
//!   any order without changing a result;
//! - the *device* seed of an evaluation ([`device_seed`]): under a device model
//!   (docs/model-notes/devices.md) the seed the network's devices are drawn from, one per
//!   (experiment seed, individual, the reading's `device-seed`), so each evaluated network
//!   is a freshly fabricated one and every run of the evaluation (the T-maze retests) the
//!   same one.
//!
//! ```
//! use evolver::seeds::trial_seed;
//! // The same triple always gives the same seed; any change gives another one.
//! assert_eq!(trial_seed(7, 3, 0), trial_seed(7, 3, 0));
//! assert_ne!(trial_seed(7, 3, 0), trial_seed(7, 3, 1));
//! assert_ne!(trial_seed(7, 3, 0), trial_seed(7, 4, 0));
//! ```

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The generator of one experiment (one GA repeat): ChaCha8, portable and reproducible.
pub type ExperimentRng = ChaCha8Rng;

/// SplitMix64's output function applied to `state + golden gamma` (Steele, Lea & Flood 2014).
///
/// This is exactly the first output of a SplitMix64 generator whose state is `state`; it is a
/// bijection on `u64`, so distinct inputs never collide.
pub const fn splitmix64(state: u64) -> u64 {
    let mut z = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of one trial run (§10): `splitmix64(splitmix64(splitmix64(e) ^ i) ^ r)` with
/// `e` the experiment seed, `i` the individual's id and `r` the run index (0 = the first run,
/// 1..=5 = the T-maze retests of §7).
///
/// Each stage is a bijection, so for a fixed experiment seed and individual every run index
/// gives a different seed, and for a fixed experiment seed and run index every individual does.
pub const fn trial_seed(experiment_seed: u64, individual: u64, run_index: u32) -> u64 {
    splitmix64(splitmix64(splitmix64(experiment_seed) ^ individual) ^ run_index as u64)
}

/// The third-stage input of [`device_seed`]: bit 63, which no run index (a `u32`) has, so
/// a device seed is never a trial seed of the same experiment and individual.
pub const DEVICE_STAGE: u64 = 1 << 63;

/// The device seed of one evaluation: `splitmix64(splitmix64(splitmix64(splitmix64(e) ^ i)
/// ^ 2⁶³) ^ d)` with `e` the experiment seed, `i` the individual's id and `d` the reading's
/// `device-seed` (the study's device seed, 0 by default). The evaluation's network draws its
/// devices from it (`NetworkReading::device.seed`): a new device population per evaluated
/// network, the same over all of that evaluation's runs.
///
/// ```
/// use evolver::seeds::{device_seed, trial_seed};
/// assert_ne!(device_seed(7, 3, 0), device_seed(7, 4, 0));
/// assert_ne!(device_seed(7, 3, 0), device_seed(7, 3, 1));
/// assert!((0..6).all(|r| device_seed(7, 3, 0) != trial_seed(7, 3, r)));
/// ```
pub const fn device_seed(experiment_seed: u64, individual: u64, study_device_seed: u64) -> u64 {
    splitmix64(
        splitmix64(splitmix64(splitmix64(experiment_seed) ^ individual) ^ DEVICE_STAGE)
            ^ study_device_seed,
    )
}

/// The experiment generator for `experiment_seed` (`ChaCha8Rng::seed_from_u64`, which
/// expands the seed with PCG32 as documented by `rand_core`: portable across platforms).
pub fn experiment_rng(experiment_seed: u64) -> ExperimentRng {
    ChaCha8Rng::seed_from_u64(experiment_seed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    /// §10: the mixer is SplitMix64; its published first outputs for state 0 and for
    /// state 1234567 (the reference C code's test values) pin it.
    #[test]
    fn splitmix64_matches_reference_outputs() {
        assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
        // Second output of the state-0 generator = output function of state gamma.
        assert_eq!(splitmix64(0x9E37_79B9_7F4A_7C15), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(splitmix64(1_234_567), 6_457_827_717_110_365_317);
    }

    /// §10: the trial seed is the three-stage composition, worked out by hand from the
    /// reference outputs: splitmix64(0) = 0xE220A8397B1DCDAF, so with individual 0 and run 0
    /// the seed is splitmix64(splitmix64(0xE220A8397B1DCDAF)).
    #[test]
    fn trial_seed_is_the_composition_of_three_mixes() {
        let first = splitmix64(0);
        assert_eq!(first, 0xE220_A839_7B1D_CDAF);
        assert_eq!(trial_seed(0, 0, 0), splitmix64(splitmix64(first)));
        assert_eq!(
            trial_seed(5, 9, 2),
            splitmix64(splitmix64(splitmix64(5) ^ 9) ^ 2)
        );
    }

    /// §10 / §7: the six runs of one T-maze controller all get distinct seeds, and so do
    /// neighbouring individuals.
    #[test]
    fn runs_and_individuals_get_distinct_seeds() {
        let mut seen = std::collections::BTreeSet::new();
        for individual in 0..200 {
            for run in 0..6 {
                assert!(seen.insert(trial_seed(42, individual, run)));
            }
        }
    }

    /// §10: the experiment generator is a pure function of the seed.
    #[test]
    fn experiment_rng_is_reproducible() {
        let a: Vec<u64> = (0..4)
            .map({
                let mut r = experiment_rng(11);
                move |_| r.random()
            })
            .collect();
        let b: Vec<u64> = (0..4)
            .map({
                let mut r = experiment_rng(11);
                move |_| r.random()
            })
            .collect();
        assert_eq!(a, b);
        let c: u64 = experiment_rng(12).random();
        assert_ne!(a[0], c);
    }
}
