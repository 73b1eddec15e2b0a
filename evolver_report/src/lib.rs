//! The replication report (MODEL.md §9): the paper's Tables 1–4 from a replication's runs,
//! mean (sd) over repeats with two-tailed t-test markers at p < 0.05, the paper's published
//! values beside them, a verdict on each claim of the text, and the per-generation curves of
//! Figures 5–8.
//!
//! `evolver_report`. Pure: it takes parsed runs ([`RunData`]) and returns text and numbers;
//! the `report` command reads the files and writes REPORT.md, the CSVs and the figures
//! ([`figures`]). Also here: the t-tests ([`ttest`]), generations to solve as censored data
//! (Kaplan–Meier and the log-rank test, [`survival`]), Fisher's exact test on solved counts
//! ([`fisher`]), the re-evaluated best ([`reevaluation`]), the generation-0 and phase-2
//! route analyses ([`gen0`], [`routes`]) and READINGS.md ([`readings`]).
//!
//! What this crate does NOT know: bags, DDS, folders and files, the command line. It depends
//! on `evolver` (the runner it re-runs controllers with, the GA's statistics) and `plotters`.
//!
//! ```
//! use evolver_report::{Metric, Sample};
//! let s = Sample::of(&[1.0, 2.0, 3.0]);
//! assert_eq!((s.n, s.mean, s.sd), (3, 2.0, 1.0));
//! assert_eq!(Metric::GensToSolve.label(), "Gens. to solve");
//! ```

pub mod censored;
pub mod evolvability;
pub mod figures;
pub mod fingerprint;
pub mod fisher;
pub mod gen0;
pub mod ordering;
pub mod paper;
pub mod readings;
pub mod reevaluation;
pub mod reruns;
pub mod routes;
pub mod runs_csv;
pub mod sessions;
pub mod study;
pub mod survival;
pub mod tables;
pub mod text;
pub mod ttest;

use snn_arena::Task;
use snn_network::genome::SynapseType;

use evolver::ga::better;
use evolver::stats::GenerationStats;
use reevaluation::Reevaluation;
use survival::Observation;

pub use tables::{claim_verdicts, render_table, tables_json, Verdict};

/// A column of Tables 1–4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Metric {
    /// Final population's best fitness.
    Best,
    /// The final best controller's mean fitness on fresh trial seeds ([`reevaluation`]).
    BestReevaluated,
    /// Final population's mean fitness.
    Mean,
    /// First generation with a solved controller (over the repeats that solved).
    GensToSolve,
    /// Final mean node count (6 + H + 2).
    Nodes,
    /// Final mean connectivity, percent.
    Connectivity,
    /// Final mean μ.
    Mu,
    /// Final mean ψ.
    Psi,
    /// Final mean ω.
    Omega,
    /// Final mean τ.
    Tau,
}

impl Metric {
    /// The columns of Tables 1 and 3.
    pub const CONTROLLER: [Metric; 6] = [
        Metric::Best,
        Metric::BestReevaluated,
        Metric::Mean,
        Metric::GensToSolve,
        Metric::Nodes,
        Metric::Connectivity,
    ];
    /// The columns of Tables 2 and 4.
    pub const RATES: [Metric; 4] = [Metric::Mu, Metric::Psi, Metric::Omega, Metric::Tau];

    /// The paper's column heading.
    pub fn label(self) -> &'static str {
        match self {
            Metric::Best => "Best fit",
            Metric::BestReevaluated => "Best fit, re-evaluated",
            Metric::Mean => "Avg fit",
            Metric::GensToSolve => "Gens. to solve",
            Metric::Nodes => "Nodes",
            Metric::Connectivity => "Connectivity",
            Metric::Mu => "μ",
            Metric::Psi => "ψ",
            Metric::Omega => "ω",
            Metric::Tau => "τ",
        }
    }

    /// Whether `a` is the better value of the pair for this metric on `task`: fitness by the
    /// task's direction, generations to solve lower, every other column higher (the paper's
    /// Tables 2 and 4 mark "higher than"; Tables 1 and 3 mark nothing on nodes/connectivity).
    pub fn a_is_better(self, task: Task, a: f64, b: f64) -> bool {
        match self {
            Metric::Best | Metric::BestReevaluated | Metric::Mean => better(task, a, b),
            Metric::GensToSolve => a < b,
            _ => a > b,
        }
    }

    /// The value of this metric in one run (`None`: gens to solve of a run that never solved,
    /// the re-evaluated best of a run the report did not re-evaluate).
    pub fn of(self, run: &RunData) -> Option<f64> {
        let f = &run.final_stats;
        Some(match self {
            Metric::Best => f.best,
            Metric::BestReevaluated => return run.reevaluated.as_ref().map(Reevaluation::mean),
            Metric::Mean => f.mean,
            Metric::GensToSolve => return run.first_solved.map(|g| g as f64),
            Metric::Nodes => f.nodes_mean,
            Metric::Connectivity => f.connectivity_mean,
            Metric::Mu => f.mu_mean,
            Metric::Psi => f.psi_mean,
            Metric::Omega => f.omega_mean,
            Metric::Tau => f.tau_mean,
        })
    }
}

/// One complete run of a replication, as the report needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct RunData {
    /// Task.
    pub task: Task,
    /// Synapse type.
    pub synapse: SynapseType,
    /// Repeat index.
    pub repeat: u32,
    /// The run's experiment seed.
    pub seed: u64,
    /// First generation with a solved controller.
    pub first_solved: Option<u64>,
    /// Final generation's statistics.
    pub final_stats: GenerationStats,
    /// Every generation's statistics, 0..=N.
    pub curve: Vec<GenerationStats>,
    /// Id of the final best individual (its trials replay with the run's seed).
    pub best_id: u64,
    /// Robot steps the run took, if recorded.
    pub robot_steps: Option<u64>,
    /// Wall seconds the run took, if recorded.
    pub wall_seconds: Option<f64>,
    /// Its final best controller evaluated again on fresh trial seeds, once the report has
    /// ([`reruns::reevaluate_best`]).
    pub reevaluated: Option<Reevaluation>,
}

impl RunData {
    /// The run's folder name (`evolver::replicate::run_name`).
    pub fn name(&self) -> String {
        evolver::replicate::run_name(self.task, self.synapse, self.repeat)
    }

    /// Its generations to solve as a censored observation: the first solved generation, or,
    /// for a run that never solved, censored at its last generation.
    pub fn gens_to_solve(&self) -> Observation {
        match self.first_solved {
            Some(time) => Observation { time, solved: true },
            None => Observation {
                time: self.final_stats.generation,
                solved: false,
            },
        }
    }
}

/// Mean, sample standard deviation and count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Values.
    pub n: usize,
    /// Mean (0 for no values).
    pub mean: f64,
    /// Sample standard deviation, n − 1 (0 for fewer than two values).
    pub sd: f64,
}

impl Sample {
    /// The sample of `values`.
    pub fn of(values: &[f64]) -> Sample {
        let n = values.len();
        if n == 0 {
            return Sample {
                n,
                mean: 0.0,
                sd: 0.0,
            };
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let sd = if n < 2 {
            0.0
        } else {
            (values.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt()
        };
        Sample { n, mean, sd }
    }
    /// Standard error of the mean, sd / √n.
    pub fn se(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.sd / (self.n as f64).sqrt()
        }
    }
}

/// The values of `metric` over the runs of (task, synapse), in run order.
pub fn values(runs: &[RunData], task: Task, synapse: SynapseType, metric: Metric) -> Vec<f64> {
    runs.iter()
        .filter(|r| r.task == task && r.synapse == synapse)
        .filter_map(|r| metric.of(r))
        .collect()
}

/// The generations to solve of every run of (task, synapse), censored where a run never
/// solved ([`RunData::gens_to_solve`]), in run order.
pub fn observations(runs: &[RunData], task: Task, synapse: SynapseType) -> Vec<Observation> {
    runs.iter()
        .filter(|r| r.task == task && r.synapse == synapse)
        .map(RunData::gens_to_solve)
        .collect()
}

/// Repeats of (task, synapse) present, and how many never solved.
pub fn counts(runs: &[RunData], task: Task, synapse: SynapseType) -> (usize, usize) {
    let cell: Vec<&RunData> = runs
        .iter()
        .filter(|r| r.task == task && r.synapse == synapse)
        .collect();
    (
        cell.len(),
        cell.iter().filter(|r| r.first_solved.is_none()).count(),
    )
}

/// The per-generation statistic a figure panel plots.
pub type Field = fn(&GenerationStats) -> f64;

/// Per generation: the mean and standard error over the repeats of (task, synapse) of
/// `field`. Generations beyond the shortest run's curve are left out.
pub fn curve(
    runs: &[RunData],
    task: Task,
    synapse: SynapseType,
    field: Field,
) -> Vec<(u64, Sample)> {
    let cell: Vec<&RunData> = runs
        .iter()
        .filter(|r| r.task == task && r.synapse == synapse)
        .collect();
    let len = cell.iter().map(|r| r.curve.len()).min().unwrap_or(0);
    (0..len)
        .map(|g| {
            let vals: Vec<f64> = cell.iter().map(|r| field(&r.curve[g])).collect();
            (cell[0].curve[g].generation, Sample::of(&vals))
        })
        .collect()
}

/// `curves.csv`: per (task, synapse, generation) the repeat count and the mean and standard
/// error of every generation statistic.
pub fn curves_csv(runs: &[RunData], tasks: &[Task], synapses: &[SynapseType]) -> String {
    let fields: [(&str, Field); 8] = [
        ("best", |s| s.best),
        ("mean", |s| s.mean),
        ("nodes", |s| s.nodes_mean),
        ("connectivity", |s| s.connectivity_mean),
        ("mu", |s| s.mu_mean),
        ("tau", |s| s.tau_mean),
        ("omega", |s| s.omega_mean),
        ("psi", |s| s.psi_mean),
    ];
    let mut out = String::from("task,synapse,generation,n");
    for (name, _) in &fields {
        out.push_str(&format!(",{name}_mean,{name}_se"));
    }
    out.push('\n');
    for &task in tasks {
        for &synapse in synapses {
            let columns: Vec<Vec<(u64, Sample)>> = fields
                .iter()
                .map(|(_, f)| curve(runs, task, synapse, *f))
                .collect();
            for g in 0..columns[0].len() {
                out.push_str(&format!(
                    "{task},{synapse},{},{}",
                    columns[0][g].0, columns[0][g].1.n
                ));
                for c in &columns {
                    out.push_str(&format!(",{},{}", c[g].1.mean, c[g].1.se()));
                }
                out.push('\n');
            }
        }
    }
    out
}

#[cfg(test)]
#[path = "tests.rs"]
pub(crate) mod tests;
