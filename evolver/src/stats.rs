//! Generation statistics (MODEL.md §9): what `generations.csv` holds, one row per generation;
//! and what they are computed from, a population's [`Individual`]s and which fitness is
//! [`better`], and their order from the worst ([`worst_first`]) (the GA, `crate::ga`, and
//! its wheel, `crate::roulette`, build on these).

use serde::{Deserialize, Serialize};
use snn_arena::Task;
use snn_network::genome::{Genome, SiteRule};

use crate::evaluation::Evaluation;

/// One member of the population.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Individual {
    /// Unique id in creation order (also feeds its trial seeds).
    pub id: u64,
    /// Generation it was created in.
    pub born: u64,
    /// The genome.
    pub genome: Genome,
    /// Its evaluation.
    pub evaluation: Evaluation,
}

/// Whether fitness `a` is strictly better than `b` on `task` (phototaxis higher, T-maze lower).
pub fn better(task: Task, a: f64, b: f64) -> bool {
    match task {
        Task::Phototaxis => a > b,
        Task::TMaze => a < b,
    }
}

/// The indices of `population` from the worst to the best on `task` (§9's deletion
/// order): the worse fitness first, ties broken by the lowest id (the oldest) first.
pub fn worst_first(task: Task, population: &[Individual]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..population.len()).collect();
    order.sort_by(|&a, &b| {
        let (fa, fb) = (
            population[a].evaluation.fitness,
            population[b].evaluation.fitness,
        );
        let worse_first = match task {
            Task::Phototaxis => fa.total_cmp(&fb),
            Task::TMaze => fb.total_cmp(&fa),
        };
        worse_first.then(population[a].id.cmp(&population[b].id))
    });
    order
}

/// The population's figures after one generation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerationStats {
    /// Generation (0 = the evaluated random population).
    pub generation: u64,
    /// Best fitness in the population (phototaxis: highest; T-maze: lowest).
    pub best: f64,
    /// Mean fitness.
    pub mean: f64,
    /// Mean node count, 6 + H + 2 (§1).
    pub nodes_mean: f64,
    /// Mean connectivity, percent of the sites of the reading's `sites` (§1).
    pub connectivity_mean: f64,
    /// Mean μ.
    pub mu_mean: f64,
    /// Mean τ.
    pub tau_mean: f64,
    /// Mean ω.
    pub omega_mean: f64,
    /// Mean ψ.
    pub psi_mean: f64,
    /// Solved controllers in the population now.
    pub solved: usize,
    /// The first generation whose population held a solved controller, if any yet (§9).
    pub first_solved: Option<u64>,
}

impl GenerationStats {
    /// Computes the figures of `population` (non-empty; an empty one gives zeros), its
    /// connectivity over the sites of `sites`. Means are summed in population order, so
    /// they are reproducible bit for bit.
    pub fn of(
        task: Task,
        sites: SiteRule,
        generation: u64,
        population: &[Individual],
        first_solved: Option<u64>,
    ) -> Self {
        let n = population.len().max(1) as f64;
        let mean = |f: &dyn Fn(&Individual) -> f64| population.iter().map(f).sum::<f64>() / n;
        let best = population
            .iter()
            .map(|i| i.evaluation.fitness)
            .reduce(|a, b| if better(task, b, a) { b } else { a })
            .unwrap_or(0.0);
        GenerationStats {
            generation,
            best,
            mean: mean(&|i| i.evaluation.fitness),
            nodes_mean: mean(&|i| i.genome.node_count() as f64),
            connectivity_mean: mean(&|i| i.genome.connectivity_percent(sites)),
            mu_mean: mean(&|i| i.genome.rates.mu),
            tau_mean: mean(&|i| i.genome.rates.tau),
            omega_mean: mean(&|i| i.genome.rates.omega),
            psi_mean: mean(&|i| i.genome.rates.psi),
            solved: population.iter().filter(|i| i.evaluation.solved).count(),
            first_solved,
        }
    }
}
