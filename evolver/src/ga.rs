//! The steady-state genetic algorithm (MODEL.md §9).
//!
//! Generation 0: `population` random genomes (ids 0..population), evaluated as one batch.
//! Each later generation: two roulette picks over the population ([`crate::roulette`]; the
//! T-maze's weights follow the reading `roulette`) (a parent may be picked
//! twice), each copied to a child and mutated (§8), both children evaluated (one batch, ids
//! continuing the sequence), added, and then the two worst of the enlarged population
//! deleted, ties broken oldest first (the lowest id: ids grow with birth). A child's
//! evaluation stops as soon as it cannot reach the population's worst fitness, since it
//! would be deleted anyway ([`crate::cutoff`]; the run is the same, with fewer robot steps).
//!
//! All GA draws (random genomes, roulette picks, mutations) come from one ChaCha8 stream
//! seeded with the experiment seed, in that fixed order; evaluations use derived trial
//! seeds only (§10). So the run depends on the seed alone, not on evaluation order or
//! thread count.
//!
//! ```no_run
//! use evolver::{evaluator::InProcess, ga::{Ga, GaConfig}, reading::Reading};
//! use snn_arena::Task;
//! use snn_network::genome::SynapseType;
//! let config = GaConfig { generations: 10, ..GaConfig::new(Task::Phototaxis, SynapseType::Unipolar) };
//! let mut ga = Ga::new(config, InProcess::new(Reading::spec())).unwrap();
//! while ga.generation() < 10 {
//!     let stats = ga.step().unwrap();
//!     println!("{} best {}", stats.generation, stats.best);
//! }
//! ```

use rand::Rng;
use serde::{Deserialize, Serialize};
use snn_arena::Task;
use snn_network::genome::{Genome, SiteRule, SynapseType};

use crate::cutoff::Cutoff;
use crate::evaluation::Evaluation;
use crate::evaluator::{Evaluator, Job};
use crate::mutation::{mutate, random_genome, NodeRule};
use crate::reading::{GensToSolve, Reading};
use crate::seeds::{experiment_rng, ExperimentRng};
use crate::stats::GenerationStats;
pub use crate::stats::{better, worst_first, Individual};
use crate::EvolverError;

pub use crate::roulette::{
    roulette_pick, roulette_weight, roulette_weights, MIN_ROULETTE_WEIGHT, TMAZE_WEIGHT_BASE,
};

/// Settings of one GA run (one repeat).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaConfig {
    /// The task.
    #[serde(
        serialize_with = "crate::ga::serialize_display",
        deserialize_with = "crate::ga::deserialize_from_str"
    )]
    pub task: Task,
    /// The synapse type of every genome.
    pub synapse: SynapseType,
    /// Population size (§9: 100); at least 2.
    pub population: usize,
    /// Generations after generation 0 (§9: 1000 phototaxis, 500 T-maze).
    pub generations: u64,
    /// The experiment seed (§10).
    pub seed: u64,
    /// Node event rule (§8a).
    pub node_rule: NodeRule,
    /// The reading of the paper's open choices (the evaluator must follow the same one;
    /// here it sets how "gens to solve" is counted). Not written when `spec`, so MODEL.md
    /// runs' files stay as they were before readings existed.
    #[serde(default = "Reading::spec", skip_serializing_if = "Reading::is_spec")]
    pub reading: Reading,
}

pub(crate) fn serialize_display<S: serde::Serializer>(t: &Task, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(t)
}

pub(crate) fn deserialize_from_str<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Task, D::Error> {
    let text = String::deserialize(d)?;
    text.parse().map_err(serde::de::Error::custom)
}

/// §9's default generation count for `task`.
pub fn default_generations(task: Task) -> u64 {
    match task {
        Task::Phototaxis => 1000,
        Task::TMaze => 500,
    }
}

impl GaConfig {
    /// §9 defaults: population 100, the task's generations, seed 0, node rule "text".
    pub fn new(task: Task, synapse: SynapseType) -> GaConfig {
        GaConfig {
            task,
            synapse,
            population: 100,
            generations: default_generations(task),
            seed: 0,
            node_rule: NodeRule::Text,
            reading: Reading::spec(),
        }
    }

    /// Checks the ranges.
    pub fn validate(&self) -> Result<(), EvolverError> {
        if self.population < 2 {
            return Err(EvolverError::Config {
                field: "population",
                value: self.population.to_string(),
                expected: "at least 2 (two are replaced every generation)",
            });
        }
        Ok(())
    }
}

/// Indices (ascending) of the `count` individuals to delete (§9): the first `count` of
/// [`worst_first`] (the worst fitness first, ties broken by the lowest id, the oldest).
pub fn worst(task: Task, population: &[Individual], count: usize) -> Vec<usize> {
    let mut chosen: Vec<usize> = worst_first(task, population)
        .into_iter()
        .take(count)
        .collect();
    chosen.sort_unstable();
    chosen
}

/// Whether an individual's first run reached R1 (the T-maze's first goal).
fn holds_r1(individual: &Individual) -> bool {
    individual
        .evaluation
        .runs
        .first()
        .is_some_and(|r| r.reached_r1)
}

/// §9 "gens to solve" from the first generations that held a solved controller and a
/// controller that reached R1: the first (MODEL.md, and always in phototaxis), or in the
/// T-maze under [`GensToSolve::FromFirstR1`] the generations between them (a solved
/// controller has reached R1, so the difference is never negative).
pub fn gens_to_solve(
    task: Task,
    rule: GensToSolve,
    first_solved: Option<u64>,
    first_reached_r1: Option<u64>,
) -> Option<u64> {
    match (task, rule) {
        (Task::Phototaxis, _) | (Task::TMaze, GensToSolve::FromGen0) => first_solved,
        (Task::TMaze, GensToSolve::FromFirstR1) => {
            first_solved.map(|s| s.saturating_sub(first_reached_r1.unwrap_or(s)))
        }
    }
}

/// The `population` random genomes of generation 0 of the run with experiment seed `seed`
/// (§9, ids 0..population in order) with the connection sites of `sites` (the reading's),
/// and the run's generator after drawing them.
pub fn initial_genomes(
    synapse: SynapseType,
    sites: SiteRule,
    population: usize,
    seed: u64,
) -> (Vec<Genome>, ExperimentRng) {
    let mut rng = experiment_rng(seed);
    let genomes = (0..population)
        .map(|_| random_genome(synapse, sites, &mut rng))
        .collect();
    (genomes, rng)
}

/// A running GA.
#[derive(Debug)]
pub struct Ga<E> {
    config: GaConfig,
    evaluator: E,
    rng: ExperimentRng,
    population: Vec<Individual>,
    generation: u64,
    next_id: u64,
    first_solved: Option<u64>,
    first_reached_r1: Option<u64>,
    evaluations: u64,
    cut_short: u64,
    robot_steps: u64,
    cutoff_on: bool,
}

impl<E: Evaluator> Ga<E> {
    /// Creates and evaluates generation 0.
    pub fn new(config: GaConfig, mut evaluator: E) -> Result<Self, EvolverError> {
        config.validate()?;
        let (genomes, rng) = initial_genomes(
            config.synapse,
            config.reading.network.sites,
            config.population,
            config.seed,
        );
        let jobs: Vec<Job<'_>> = genomes
            .iter()
            .enumerate()
            .map(|(k, genome)| Job::new(genome, k as u64))
            .collect();
        let evaluations = checked_batch(&mut evaluator, &jobs, config.task, config.seed)?;
        let population: Vec<Individual> = genomes
            .into_iter()
            .zip(evaluations)
            .enumerate()
            .map(|(k, (genome, evaluation))| Individual {
                id: k as u64,
                born: 0,
                genome,
                evaluation,
            })
            .collect();
        let robot_steps = population.iter().map(|i| i.evaluation.steps()).sum();
        let first_solved = population.iter().any(|i| i.evaluation.solved).then_some(0);
        let first_reached_r1 = population.iter().any(holds_r1).then_some(0);
        let next_id = population.len() as u64;
        Ok(Ga {
            evaluations: next_id,
            config,
            evaluator,
            rng,
            population,
            generation: 0,
            next_id,
            first_solved,
            first_reached_r1,
            cut_short: 0,
            robot_steps,
            cutoff_on: true,
        })
    }

    /// Runs one generation and returns its statistics.
    pub fn step(&mut self) -> Result<GenerationStats, EvolverError> {
        let task = self.config.task;
        let rule = self.config.reading.evaluation.roulette;
        let weights = roulette_weights(task, rule, &self.population);
        let parent =
            |rng: &mut ExperimentRng| roulette_pick(&weights, rng.random::<f64>()).unwrap_or(0);
        let (a, b) = (parent(&mut self.rng), parent(&mut self.rng));
        let mut children = [
            self.population[a].genome.clone(),
            self.population[b].genome.clone(),
        ];
        for child in &mut children {
            mutate(
                child,
                self.config.node_rule,
                self.config.reading.network.sites,
                &mut self.rng,
            );
        }
        let ids = [self.next_id, self.next_id + 1];
        let cutoff = self.cutoff();
        let jobs = [
            Job {
                genome: &children[0],
                individual: ids[0],
                cutoff,
            },
            Job {
                genome: &children[1],
                individual: ids[1],
                cutoff,
            },
        ];
        let evaluations = checked_batch(&mut self.evaluator, &jobs, task, self.config.seed)?;
        self.generation += 1;
        self.next_id += 2;
        self.evaluations += 2;
        self.cut_short += evaluations.iter().filter(|e| e.cut_short).count() as u64;
        self.robot_steps += evaluations.iter().map(Evaluation::steps).sum::<u64>();
        for ((genome, evaluation), id) in children.into_iter().zip(evaluations).zip(ids) {
            self.population.push(Individual {
                id,
                born: self.generation,
                genome,
                evaluation,
            });
        }
        // A child cut short carries a bound strictly worse than every member's fitness
        // (crate::cutoff): it is picked here as surely as its exact fitness would be.
        for k in worst(task, &self.population, 2).into_iter().rev() {
            self.population.remove(k);
        }
        if self.first_solved.is_none() && self.population.iter().any(|i| i.evaluation.solved) {
            self.first_solved = Some(self.generation);
        }
        if self.first_reached_r1.is_none() && self.population.iter().any(holds_r1) {
            self.first_reached_r1 = Some(self.generation);
        }
        Ok(self.stats())
    }

    /// Whether the children's evaluations may stop at the population's [`Cutoff`] (the
    /// default) or run in full. The run is the same either way; in full, every child's
    /// evaluation takes all its robot steps.
    pub fn set_cutoff(&mut self, on: bool) {
        self.cutoff_on = on;
    }

    /// The cutoff the next children are evaluated against: the population's worst fitness,
    /// if [`Ga::set_cutoff`] is on.
    fn cutoff(&self) -> Option<Cutoff> {
        if !self.cutoff_on {
            return None;
        }
        let task = self.config.task;
        let worst = *worst(task, &self.population, 1).first()?;
        Some(Cutoff::new(task, self.population[worst].evaluation.fitness))
    }

    /// Statistics of the current population.
    pub fn stats(&self) -> GenerationStats {
        GenerationStats::of(
            self.config.task,
            self.config.reading.network.sites,
            self.generation,
            &self.population,
            self.first_solved,
        )
    }

    /// The settings.
    pub fn config(&self) -> &GaConfig {
        &self.config
    }
    /// Generations run after generation 0.
    pub fn generation(&self) -> u64 {
        self.generation
    }
    /// The current population, oldest first.
    pub fn population(&self) -> &[Individual] {
        &self.population
    }
    /// The first generation with a solved controller, if any.
    pub fn first_solved(&self) -> Option<u64> {
        self.first_solved
    }

    /// The first generation whose population held a controller whose first run reached
    /// R1 (T-maze; phototaxis: never).
    pub fn first_reached_r1(&self) -> Option<u64> {
        self.first_reached_r1
    }

    /// §9 "gens to solve" under the reading's rule: [`Ga::first_solved`] (MODEL.md), or
    /// in the T-maze under `gens-to-solve=from-first-r1` the generations from
    /// [`Ga::first_reached_r1`] to it. `None` while unsolved.
    pub fn gens_to_solve(&self) -> Option<u64> {
        gens_to_solve(
            self.config.task,
            self.config.reading.evaluation.gens_to_solve,
            self.first_solved,
            self.first_reached_r1,
        )
    }
    /// Evaluations made so far.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }
    /// Evaluations stopped at the population's worst fitness so far ([`Ga::set_cutoff`]).
    pub fn cut_short(&self) -> u64 {
        self.cut_short
    }
    /// Robot steps simulated by all evaluations so far (all runs, both phases).
    pub fn robot_steps(&self) -> u64 {
        self.robot_steps
    }
    /// The evaluator's name.
    pub fn backend(&self) -> &'static str {
        self.evaluator.name()
    }
    /// The best individual (ties: the oldest).
    pub fn best(&self) -> &Individual {
        let task = self.config.task;
        let mut best = &self.population[0];
        for i in &self.population[1..] {
            if better(task, i.evaluation.fitness, best.evaluation.fitness) {
                best = i;
            }
        }
        best
    }
}

fn checked_batch<E: Evaluator>(
    evaluator: &mut E,
    jobs: &[Job<'_>],
    task: Task,
    seed: u64,
) -> Result<Vec<Evaluation>, EvolverError> {
    let evaluations = evaluator.evaluate_batch(jobs, task, seed)?;
    if evaluations.len() != jobs.len() {
        return Err(EvolverError::BatchSize {
            expected: jobs.len(),
            got: evaluations.len(),
        });
    }
    Ok(evaluations)
}

#[cfg(test)]
#[path = "ga_tests.rs"]
mod tests;
