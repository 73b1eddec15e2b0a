//! Wear: how many times each device of a network switched (unipolar) or stepped (bipolar)
//! over an evaluation, and how unevenly that falls on the synapses — the paper's claims
//! that "fewer total switches in the unipolar case indicates that physical unipolar
//! networks will be more long-lasting" and that bipolar networks "place a lot of stress on
//! a few key synapses" (docs/model-notes/devices.md, "Wear").
//!
//! [`evaluate_with_wear`] evaluates in process on the device kernel
//! (`Network::new_device`), which counts each synapse's weight changes and is, with every
//! device model off, MODEL.md's kernels bit for bit: the evaluation is the one
//! [`crate::runner::evaluate_in_process`] gives. The counts run over every run of the
//! evaluation (a reset of the network's state at a retest does not renew its devices).
//!
//! ```
//! use evolver::wear::Wear;
//! let w = Wear::from_counts(vec![0, 0, 0, 0, 0, 0, 0, 0, 0, 10], 1_000);
//! assert_eq!((w.total, w.max), (10, 10));
//! assert_eq!(w.top_decile_share, 1.0);
//! assert!((w.gini - 0.9).abs() < 1e-12);
//! assert_eq!(w.life_evaluations, Some(100.0));
//! ```

use serde::Serialize;
use snn_network::controller::Controller;
use snn_network::genome::Genome;
use snn_network::network::Network;

use crate::evaluation::{evaluate, Evaluation, Plan};
use crate::observer::NullObserver;
use crate::runner::InProcessRuns;
use crate::EvolverError;

/// A network's wear over one evaluation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Wear {
    /// Weight changes of each synapse (storage order: by postsynaptic neuron, then
    /// presynaptic), unipolar switches or bipolar steps that changed the weight.
    pub per_synapse: Vec<u64>,
    /// Their sum.
    pub total: u64,
    /// The busiest synapse's.
    pub max: u64,
    /// Gini coefficient of the counts: 0 when every synapse changed alike, → 1 when one
    /// took them all (0 when none changed).
    pub gini: f64,
    /// The share of all changes taken by the busiest 10 % of synapses (⌈n/10⌉ of them;
    /// 0 when none changed).
    pub top_decile_share: f64,
    /// The device endurance the life is projected for (cycles).
    pub endurance: u64,
    /// Evaluations like this one until the busiest device reaches `endurance` cycles
    /// (`None`: nothing changed, no end in sight).
    pub life_evaluations: Option<f64>,
}

impl Wear {
    /// The figures of per-synapse counts, with the life projected for `endurance`.
    pub fn from_counts(per_synapse: Vec<u64>, endurance: u64) -> Wear {
        let total: u64 = per_synapse.iter().sum();
        let max = per_synapse.iter().copied().max().unwrap_or(0);
        let mut sorted = per_synapse.clone();
        sorted.sort_unstable();
        let n = sorted.len();
        let (gini, top_decile_share) = if total == 0 {
            (0.0, 0.0)
        } else {
            // G = 2 Σ i·x_(i) / (n Σ x) − (n + 1)/n, i = 1..n over the counts ascending.
            let weighted: f64 = (sorted.iter().enumerate())
                .map(|(i, &x)| (i + 1) as f64 * x as f64)
                .sum();
            let (n_f, total_f) = (n as f64, total as f64);
            let gini = 2.0 * weighted / (n_f * total_f) - (n_f + 1.0) / n_f;
            let top: u64 = sorted.iter().rev().take(n.div_ceil(10)).sum();
            (gini, top as f64 / total_f)
        };
        Wear {
            per_synapse,
            total,
            max,
            gini,
            top_decile_share,
            endurance,
            life_evaluations: (max > 0).then(|| endurance as f64 / max as f64),
        }
    }
}

/// Evaluates `genome` as `plan` says, in process on the device kernel, and returns the
/// evaluation with its network's wear (life projected for `endurance` cycles).
pub fn evaluate_with_wear(
    genome: &Genome,
    plan: &Plan,
    endurance: u64,
) -> Result<(Evaluation, Wear), EvolverError> {
    genome
        .validate(plan.reading.network.sites)
        .map_err(|source| EvolverError::Genome {
            individual: plan.individual,
            source,
        })?;
    let reading = plan.reading_with_devices().controller();
    let network = Network::new_device(genome, reading.network);
    let mut recorder = NullObserver;
    let mut runs = InProcessRuns::with_controller(
        Controller::with_network(network, reading.low_low),
        plan.reading.arena,
        &mut recorder,
    );
    let evaluation = evaluate(plan, &mut runs)?;
    let counts = (runs.controller().network().wear())
        .expect("the device kernel counts each synapse's changes")
        .to_vec();
    Ok((evaluation, Wear::from_counts(counts, endurance)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mutation::random_genome;
    use crate::runner::evaluate_in_process;
    use crate::seeds::experiment_rng;
    use snn_arena::Task;
    use snn_network::genome::{SiteRule, SynapseType};

    /// The device kernel's evaluation is the fast kernels' bit for bit, and its wear adds
    /// up to the changes the runs made: unipolar and bipolar, both tasks (the T-maze with
    /// its retests, so across resets).
    #[test]
    fn wear_comes_with_the_same_evaluation() {
        let mut rng = experiment_rng(3);
        for (synapse, task) in [
            (SynapseType::Unipolar, Task::Phototaxis),
            (SynapseType::Bipolar, Task::TMaze),
        ] {
            let genome = random_genome(synapse, SiteRule::NoIo, &mut rng);
            let plan = Plan::new(task, 11, 2);
            let fast = evaluate_in_process(&genome, &plan, &mut NullObserver).unwrap();
            let (eval, wear) = evaluate_with_wear(&genome, &plan, 1_000_000).unwrap();
            assert_eq!(fast, eval, "{synapse:?}");
            assert_eq!(wear.per_synapse.len(), genome.connections.len());
            assert!(wear.total > 0, "{synapse:?}: a busy network");
            assert!(wear.max <= wear.total && wear.gini >= 0.0 && wear.gini < 1.0);
            let life = wear.life_evaluations.unwrap();
            assert_eq!(life, 1e6 / wear.max as f64);
        }
    }

    #[test]
    fn even_wear_has_no_inequality() {
        let w = Wear::from_counts(vec![5; 20], 100);
        assert_eq!((w.total, w.max), (100, 5));
        assert!(w.gini.abs() < 1e-12);
        assert!((w.top_decile_share - 0.1).abs() < 1e-12);
        assert_eq!(w.life_evaluations, Some(20.0));
        let none = Wear::from_counts(vec![0; 3], 100);
        assert_eq!(
            (none.gini, none.top_decile_share, none.life_evaluations),
            (0.0, 0.0, None)
        );
        assert_eq!(Wear::from_counts(Vec::new(), 1).life_evaluations, None);
    }
}
