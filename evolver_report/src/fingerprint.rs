//! Figure 10's plasticity fingerprint, over every final best T-maze controller of a study
//! rather than one network per type.
//!
//! The paper shows the best network of each memristor type for the first 900 robot steps of
//! its activation in the T-maze: a mean weight of 0.629 (unipolar) and 0.528 (bipolar), and
//! 67 968 (unipolar) and 75 478 (bipolar) weight changes in all, about 75.5 and 83.9 per robot
//! step. A unipolar weight is 0.1 or 0.9, so 0.629 is (0.629 − 0.1) / 0.8 ≈ 66 % of the
//! synapses in the low-resistance state. Here each final best is re-run with its own trial
//! seeds (the re-run must give the fitness its run recorded, [`rerun_best`]) and the same
//! figures are taken over its first [`FIGURE_10_STEPS`] robot steps (the runs in order, as the
//! report's Figure 10 takes them): weight changes per robot step, per synapse and robot step,
//! and the mean weight. One network each in the paper means there is no spread to compare
//! with: the section shows each cell's median and quartiles beside the paper's single value,
//! and the unipolar to bipolar ratio of the medians beside the paper's 67 968 / 75 478.

use std::fmt::Write as _;

use rayon::prelude::*;
use snn_arena::Task;
use snn_network::genome::SynapseType;
use snn_network::network::StepReport;

use crate::reruns::{rerun_best, BestGenome, RerunError};
use crate::text::Inputs;
use evolver::observer::{ObservedStep, Observer};
use evolver::EvolverError;

/// Robot steps Figure 10 shows.
pub const FIGURE_10_STEPS: usize = 900;

/// The paper's Figure 10: (type, mean weight, weight changes in the first 900 steps).
pub const PAPER_FIGURE_10: [(SynapseType, f64, u64); 2] = [
    (SynapseType::Unipolar, 0.629, 67_968),
    (SynapseType::Bipolar, 0.528, 75_478),
];

/// One controller's figures over its first [`FIGURE_10_STEPS`] robot steps.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Fingerprint {
    /// Robot steps taken into account (fewer than 900 if the evaluation was shorter).
    pub steps: usize,
    /// Synapses of the network.
    pub synapses: usize,
    /// Weight changes (unipolar toggles, bipolar steps that changed w) over those steps.
    pub changes: u64,
    /// Sum over those steps of the mean weight after the step.
    weight_sum: f64,
}

impl Fingerprint {
    /// Weight changes per robot step.
    pub fn changes_per_step(&self) -> f64 {
        self.changes as f64 / self.steps.max(1) as f64
    }

    /// Weight changes per synapse and robot step.
    pub fn changes_per_synapse_step(&self) -> f64 {
        self.changes_per_step() / self.synapses.max(1) as f64
    }

    /// The mean weight over the steps.
    pub fn mean_weight(&self) -> f64 {
        self.weight_sum / self.steps.max(1) as f64
    }

    /// Adds a robot step's report while fewer than [`FIGURE_10_STEPS`] are in.
    pub fn add(&mut self, report: &StepReport) {
        if self.steps < FIGURE_10_STEPS {
            self.steps += 1;
            self.changes += u64::from(report.weight_changes);
            self.weight_sum += report.mean_weight;
        }
    }
}

/// A recorder that keeps only a [`Fingerprint`].
#[derive(Debug, Clone, Default)]
pub struct FingerprintRecorder {
    /// What it has seen so far.
    pub fingerprint: Fingerprint,
}

impl Observer for FingerprintRecorder {
    fn step(&mut self, record: &ObservedStep) -> Result<(), EvolverError> {
        self.fingerprint.add(&record.report);
        Ok(())
    }
}

/// Per plastic type, the fingerprints of its final bests.
pub type TypeFingerprints = Vec<(SynapseType, Vec<Fingerprint>)>;

/// The fingerprint of every T-maze run's final best controller of a plastic type
/// (unipolar, bipolar), re-run in parallel, per type in `PAPER_FIGURE_10`'s order.
pub fn tmaze_fingerprints(
    best_genome: &BestGenome<'_>,
    inputs: &Inputs,
) -> Result<TypeFingerprints, RerunError> {
    let mut out = Vec::new();
    for (synapse, _, _) in PAPER_FIGURE_10 {
        let runs: Vec<_> = inputs
            .runs
            .iter()
            .filter(|r| r.task == Task::TMaze && r.synapse == synapse)
            .collect();
        let prints = runs
            .par_iter()
            .map(|run| {
                let mut recorder = FingerprintRecorder::default();
                let (_, genome) =
                    rerun_best(best_genome, run, &inputs.config.reading, &mut recorder)?;
                let mut f = recorder.fingerprint;
                f.synapses = genome.connections.len();
                Ok(f)
            })
            .collect::<Result<Vec<_>, RerunError>>()?;
        if !prints.is_empty() {
            out.push((synapse, prints));
        }
    }
    Ok(out)
}

/// The median and the quartiles of `values` (linear interpolation between order
/// statistics); `None` for no values.
pub fn quartiles(values: &[f64]) -> Option<[f64; 3]> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let at = |q: f64| {
        let x = q * (v.len() - 1) as f64;
        let (i, f) = (x.floor() as usize, x - x.floor());
        if i + 1 < v.len() {
            v[i] + f * (v[i + 1] - v[i])
        } else {
            v[i]
        }
    };
    Some([at(0.25), at(0.5), at(0.75)])
}

/// One study's fingerprints, for [`section`].
#[derive(Debug, Clone, Copy)]
pub struct StudyFingerprints<'a> {
    /// The study's name.
    pub name: &'a str,
    /// Its reading, as text.
    pub reading: &'a str,
    /// Per plastic type, every final best's fingerprint ([`tmaze_fingerprints`]).
    pub cells: &'a [(SynapseType, Vec<Fingerprint>)],
}

fn median_iqr(values: &[f64], digits: usize) -> String {
    quartiles(values).map_or("—".into(), |[a, m, b]| {
        format!("{m:.digits$} ({a:.digits$}–{b:.digits$})")
    })
}

/// The markdown section: per study and plastic type, the median (quartiles) over the final
/// bests, beside the paper's one network.
pub fn section(out: &mut String, studies: &[StudyFingerprints<'_>]) {
    let _ = writeln!(
        out,
        "## Figure 10's plasticity fingerprint, over every final best\n\n\
         Each T-maze run's final best controller, re-run with its own trial seeds (each re-run \
         gave its run's fitness), over its first {FIGURE_10_STEPS} robot steps: median \
         (quartiles) over the runs. The paper shows one network of each type: mean weight \
         0.629 unipolar (≈ 66 % of synapses in the LRS), 0.528 bipolar; 67 968 and 75 478 \
         weight changes, {:.1} and {:.1} per robot step, unipolar / bipolar = {:.2}.\n",
        67_968.0 / 900.0,
        75_478.0 / 900.0,
        67_968.0 / 75_478.0
    );
    let _ = writeln!(
        out,
        "| study | reading | type | runs | changes per step | per synapse and step | mean weight | unipolar / bipolar changes (medians) |\n|---|---|---|---|---|---|---|---|"
    );
    let _ = writeln!(
        out,
        "| **paper** | | unipolar | 1 | 75.5 | — | 0.629 | 0.90 |\n| **paper** | | bipolar | 1 | 83.9 | — | 0.528 | |"
    );
    for s in studies {
        let median_changes = |t: SynapseType| {
            s.cells
                .iter()
                .find(|(c, _)| *c == t)
                .and_then(|(_, f)| quartiles(&per_step(f)))
                .map(|q| q[1])
        };
        let ratio = match (
            median_changes(SynapseType::Unipolar),
            median_changes(SynapseType::Bipolar),
        ) {
            (Some(u), Some(b)) if b > 0.0 => format!("{:.2}", u / b),
            _ => "—".into(),
        };
        for (i, (synapse, prints)) in s.cells.iter().enumerate() {
            let per_synapse: Vec<f64> = prints
                .iter()
                .map(Fingerprint::changes_per_synapse_step)
                .collect();
            let weight: Vec<f64> = prints.iter().map(Fingerprint::mean_weight).collect();
            let _ = writeln!(
                out,
                "| `{}` | `{}` | {synapse} | {} | {} | {} | {} | {} |",
                s.name,
                s.reading,
                prints.len(),
                median_iqr(&per_step(prints), 1),
                median_iqr(&per_synapse, 2),
                median_iqr(&weight, 3),
                if i == 0 { ratio.as_str() } else { "" }
            );
        }
    }
    out.push('\n');
}

fn per_step(prints: &[Fingerprint]) -> Vec<f64> {
    prints.iter().map(Fingerprint::changes_per_step).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quartiles_interpolate_between_order_statistics() {
        assert_eq!(quartiles(&[]), None);
        assert_eq!(quartiles(&[3.0]), Some([3.0, 3.0, 3.0]));
        assert_eq!(quartiles(&[4.0, 1.0, 3.0, 2.0, 5.0]), Some([2.0, 3.0, 4.0]));
        assert_eq!(quartiles(&[1.0, 2.0, 3.0, 4.0]), Some([1.75, 2.5, 3.25]));
    }

    /// A made-up network of 4 synapses whose every step changes 2 weights with mean weight
    /// 0.5: 2 changes a step, 0.5 per synapse and step; steps past 900 are not counted.
    #[test]
    fn a_fingerprint_counts_the_first_900_steps() {
        let report = StepReport {
            action: snn_network::action::Action::Forward,
            output_spikes: [0, 0],
            mean_weight: 0.5,
            weight_changes: 2,
            lrs_synapses: 2,
        };
        let mut f = Fingerprint {
            synapses: 4,
            ..Fingerprint::default()
        };
        for _ in 0..1000 {
            f.add(&report);
        }
        assert_eq!((f.steps, f.changes), (900, 1800));
        assert_eq!(f.changes_per_step(), 2.0);
        assert_eq!(f.changes_per_synapse_step(), 0.5);
        assert_eq!(f.mean_weight(), 0.5);
    }
}
