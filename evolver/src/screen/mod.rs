//! The readings screen: generation 0 of the paper's study, re-created exactly as the GA
//! makes it, under several readings, against the paper's six first-generation figures.
//!
//! For a reading and a (task, synapse type) cell, repeat `r` is the run
//! `<task>-<synapse>-<rr>` of `replicate` (seed [`crate::replicate::run_seed`] from the
//! replication seed): its 100 random genomes ([`crate::ga::initial_genomes`]) evaluated
//! with the GA's trial seeds (individual ids 0..100, [`crate::seeds::trial_seed`]). Under
//! `spec` the best of each population is, bit for bit, generation 0's `best` in that run's
//! `generations.csv`.
//!
//! A reading is screened only on the tasks it can change ([`Reading::gen0_tasks`]); on the
//! others its figures are `spec`'s (the trials are the same). A reading of only study-level
//! options (how "solved" or "gens to solve" is counted) changes no generation-0 fitness and
//! is listed as such, not run.
//!
//! What ranks the readings is the *share* of first populations that hold a phototaxis
//! solver (phototaxis) or a controller whose first run reached R1 (T-maze), with its Wilson
//! 95 % interval, against the constraints the paper's Tables 1 and 3 put on it ([`paper`];
//! both of the paper's unipolar phototaxis values): [`ReadingSummary::score`]. The old
//! distance to the paper's first-generation best figures ([`paper_distance`], the root mean
//! square over the six figures of (here − paper) / paper of the mean best) stays as a column;
//! it no longer ranks. [`table`] writes and reads `screen.csv` and writes `screen.md`.
//!
//! ```
//! use evolver::screen::{paper_distance, PAPER_GEN0_BEST};
//! let exact: Vec<f64> = PAPER_GEN0_BEST.iter().map(|p| p.2).collect();
//! assert_eq!(paper_distance(&exact), 0.0);
//! ```

pub mod evolvability;
pub mod paper;
pub mod search;
pub mod table;

use snn_arena::Task;
use snn_network::genome::{Genome, SiteRule, SynapseType};

use paper::{share_constraint, wilson, UnipolarValue};

use crate::evaluation::{Evaluation, Plan};
use crate::ga::{better, initial_genomes};
use crate::observer::NullObserver;
use crate::reading::Reading;
use crate::replicate::run_seed;
use crate::runner::evaluate_in_process;
use crate::EvolverError;

/// The paper's first-generation best fitness (task, synapse, value): Results I, "unipolar
/// ≈10000, constant ≈4000, bipolar ≈8500" (Figure 5(a)); T-maze, "none of the network
/// types contain even partial solutions in their initial populations", i.e. 8000.
pub const PAPER_GEN0_BEST: [(Task, SynapseType, f64); 6] = [
    (Task::Phototaxis, SynapseType::Unipolar, 10000.0),
    (Task::Phototaxis, SynapseType::Bipolar, 8500.0),
    (Task::Phototaxis, SynapseType::Constant, 4000.0),
    (Task::TMaze, SynapseType::Unipolar, 8000.0),
    (Task::TMaze, SynapseType::Bipolar, 8000.0),
    (Task::TMaze, SynapseType::Constant, 8000.0),
];

/// RMS over the six figures of (here − paper) / paper; `here` in [`PAPER_GEN0_BEST`]'s
/// order.
pub fn paper_distance(here: &[f64]) -> f64 {
    let sum: f64 = PAPER_GEN0_BEST
        .iter()
        .zip(here)
        .map(|(&(_, _, paper), &h)| ((h - paper) / paper).powi(2))
        .sum();
    (sum / PAPER_GEN0_BEST.len() as f64).sqrt()
}

/// One re-created first population: (task, synapse, repeat) and its genomes.
#[derive(Debug, Clone)]
pub struct Population {
    /// The task.
    pub task: Task,
    /// The synapse type.
    pub synapse: SynapseType,
    /// The repeat (as in the run name `<task>-<synapse>-<rr>`).
    pub repeat: u32,
    /// The run's experiment seed.
    pub seed: u64,
    /// The random genomes of generation 0, individual ids 0.. in order.
    pub genomes: Vec<Genome>,
}

impl Population {
    /// Generation 0 of `replicate`'s run (task, synapse, repeat) under replication seed
    /// `replication_seed` with `size` individuals, made with the connection sites of
    /// `sites` (the reading's: a population is shared by the readings of one `sites`).
    pub fn recreate(
        task: Task,
        synapse: SynapseType,
        sites: SiteRule,
        repeat: u32,
        replication_seed: u64,
        size: usize,
    ) -> Population {
        let seed = run_seed(replication_seed, task, synapse, repeat);
        let (genomes, _) = initial_genomes(synapse, sites, size, seed);
        Population {
            task,
            synapse,
            repeat,
            seed,
            genomes,
        }
    }

    /// Evaluates individual `k` under `reading`, as the GA does.
    pub fn evaluate(&self, k: usize, reading: &Reading) -> Result<Evaluation, EvolverError> {
        evaluate_in_process(
            &self.genomes[k],
            &Plan::new(self.task, self.seed, k as u64).under(reading),
            &mut NullObserver,
        )
    }
}

/// What the screen keeps of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// Controller fitness.
    pub fitness: f64,
    /// Solved (phototaxis: reached the goal).
    pub solved: bool,
    /// The first run reached R1 (T-maze).
    pub reached_r1: bool,
}

impl From<&Evaluation> for Outcome {
    fn from(e: &Evaluation) -> Outcome {
        Outcome {
            fitness: e.fitness,
            solved: e.solved,
            reached_r1: e.runs.first().is_some_and(|r| r.reached_r1),
        }
    }
}

/// One first population's figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PopulationFigures {
    /// Best fitness (the GA's `best` of generation 0).
    pub best: f64,
    /// Mean fitness, summed in id order (the GA's `mean`).
    pub mean: f64,
    /// A phototaxis solver is among them.
    pub holds_solver: bool,
    /// A controller whose first run reached R1 is among them.
    pub holds_r1: bool,
}

impl PopulationFigures {
    /// The figures of `task`'s population with these outcomes, in id order (non-empty).
    pub fn of(task: Task, outcomes: &[Outcome]) -> PopulationFigures {
        let best = outcomes
            .iter()
            .map(|o| o.fitness)
            .reduce(|a, b| if better(task, b, a) { b } else { a })
            .unwrap_or(0.0);
        let n = outcomes.len().max(1) as f64;
        PopulationFigures {
            best,
            mean: outcomes.iter().map(|o| o.fitness).sum::<f64>() / n,
            holds_solver: outcomes.iter().any(|o| o.solved),
            holds_r1: outcomes.iter().any(|o| o.reached_r1),
        }
    }
}

/// Mean and standard error of the mean (sample sd / √n; 0 for n < 2).
pub fn mean_se(values: &[f64]) -> (f64, f64) {
    let n = values.len();
    if n == 0 {
        return (0.0, 0.0);
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return (mean, 0.0);
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    (mean, (var / n as f64).sqrt())
}

/// A (reading, task, synapse) cell over its repeats.
#[derive(Debug, Clone, PartialEq)]
pub struct CellSummary {
    /// The task.
    pub task: Task,
    /// The synapse type.
    pub synapse: SynapseType,
    /// Whether this cell was run under the reading (false: `spec`'s figures, unchanged).
    pub screened: bool,
    /// Repeats.
    pub repeats: usize,
    /// Mean and SE over repeats of generation 0's best.
    pub best: (f64, f64),
    /// Mean and SE over repeats of generation 0's mean.
    pub mean: (f64, f64),
    /// Share of populations holding a phototaxis solver (phototaxis) or a controller that
    /// reached R1 (T-maze).
    pub share: f64,
    /// How many populations held one (share × repeats).
    pub holding: usize,
}

impl CellSummary {
    /// The summary of a cell's populations.
    pub fn of(
        task: Task,
        synapse: SynapseType,
        screened: bool,
        pops: &[PopulationFigures],
    ) -> CellSummary {
        let best: Vec<f64> = pops.iter().map(|p| p.best).collect();
        let mean: Vec<f64> = pops.iter().map(|p| p.mean).collect();
        let hits = pops
            .iter()
            .filter(|p| match task {
                Task::Phototaxis => p.holds_solver,
                Task::TMaze => p.holds_r1,
            })
            .count();
        CellSummary {
            task,
            synapse,
            screened,
            repeats: pops.len(),
            best: mean_se(&best),
            mean: mean_se(&mean),
            share: hits as f64 / pops.len().max(1) as f64,
            holding: hits,
        }
    }

    /// The Wilson 95 % interval of [`CellSummary::share`].
    pub fn share_interval(&self) -> (f64, f64) {
        wilson(self.holding, self.repeats)
    }
}

/// A reading's score against the share constraints ([`paper`]) over some cells: how many
/// cells' Wilson intervals meet their constraint, and the root mean square of the shares'
/// misses (0 for a share inside its constraint). More cells met is better, then a smaller
/// miss.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// Cells whose interval meets the constraint.
    pub met: usize,
    /// Cells scored.
    pub cells: usize,
    /// RMS over the cells of the share's distance to its constraint.
    pub miss: f64,
}

impl Score {
    /// Whether this score ranks before `other`.
    pub fn better_than(&self, other: &Score) -> bool {
        (self.met, -self.miss) > (other.met, -other.miss)
    }

    /// The order of two scores, best first.
    pub fn order(&self, other: &Score) -> std::cmp::Ordering {
        other
            .met
            .cmp(&self.met)
            .then(self.miss.total_cmp(&other.miss))
    }
}

/// One reading's row of the screen: its six cells in [`PAPER_GEN0_BEST`]'s order.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadingSummary {
    /// The reading.
    pub reading: Reading,
    /// The six cells.
    pub cells: Vec<CellSummary>,
}

impl ReadingSummary {
    /// [`paper_distance`] of the cells' mean best.
    pub fn distance(&self) -> f64 {
        let best: Vec<f64> = self.cells.iter().map(|c| c.best.0).collect();
        paper_distance(&best)
    }

    /// The score of the cells of `tasks` under the unipolar value `pu`.
    pub fn score(&self, pu: UnipolarValue, tasks: &[Task]) -> Score {
        let cells: Vec<&CellSummary> = self
            .cells
            .iter()
            .filter(|c| tasks.contains(&c.task))
            .collect();
        let mut score = Score {
            met: 0,
            cells: cells.len(),
            miss: 0.0,
        };
        for c in &cells {
            let constraint = share_constraint(c.task, c.synapse, pu);
            score.met += usize::from(constraint.meets(c.share_interval()));
            score.miss += constraint.miss(c.share).powi(2);
        }
        score.miss = (score.miss / cells.len().max(1) as f64).sqrt();
        score
    }

    /// The better of the scores under the paper's two unipolar values, and which it is:
    /// the ranking's key (one of the two values is a typo; a reading may meet either).
    pub fn best_score(&self, tasks: &[Task]) -> (Score, UnipolarValue) {
        let [table, text] = UnipolarValue::BOTH.map(|pu| (self.score(pu, tasks), pu));
        if text.0.better_than(&table.0) {
            text
        } else {
            table
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_distance_is_the_rms_of_relative_errors() {
        let here = [11000.0, 8500.0, 4000.0, 8000.0, 8000.0, 6000.0];
        let want = ((0.1f64.powi(2) + 0.25f64.powi(2)) / 6.0).sqrt();
        assert!((paper_distance(&here) - want).abs() < 1e-15);
    }

    /// Under `spec` a re-created first population is the GA's generation 0 of the same
    /// `replicate` run, bit for bit (best and mean).
    #[test]
    fn spec_populations_are_the_gas_generation_0() {
        use crate::evaluator::InProcess;
        use crate::ga::Ga;
        use crate::replicate::ReplicationConfig;
        let config = ReplicationConfig {
            repeats: 2,
            population: 5,
            ..ReplicationConfig::paper(1)
        };
        let picked = |r: &crate::replicate::RunSpec| {
            r.repeat == 1
                && matches!(
                    (r.task, r.synapse),
                    (Task::Phototaxis, SynapseType::Bipolar) | (Task::TMaze, SynapseType::Constant)
                )
        };
        for run in config.plan().into_iter().filter(picked) {
            let pop = Population::recreate(run.task, run.synapse, SiteRule::NoIo, run.repeat, 1, 5);
            assert_eq!(pop.seed, run.ga.seed);
            let outcomes: Vec<Outcome> = (0..5)
                .map(|k| Outcome::from(&pop.evaluate(k, &Reading::spec()).unwrap()))
                .collect();
            let here = PopulationFigures::of(run.task, &outcomes);
            let ga = Ga::new(run.ga.clone(), InProcess::new(Reading::spec())).unwrap();
            let stats = ga.stats();
            assert_eq!(here.best.to_bits(), stats.best.to_bits(), "{}", run.name());
            assert_eq!(here.mean.to_bits(), stats.mean.to_bits(), "{}", run.name());
        }
    }

    #[test]
    fn population_figures_follow_the_task_direction() {
        let o = |fitness, solved, reached_r1| Outcome {
            fitness,
            solved,
            reached_r1,
        };
        let outcomes = [o(8000.0, false, false), o(5000.0, false, true)];
        let t = PopulationFigures::of(Task::TMaze, &outcomes);
        assert_eq!((t.best, t.mean, t.holds_r1), (5000.0, 6500.0, true));
        let p = PopulationFigures::of(Task::Phototaxis, &outcomes);
        assert_eq!((p.best, p.holds_solver), (8000.0, false));
        assert_eq!(mean_se(&[1.0, 3.0]), (2.0, 1.0));
    }
}
