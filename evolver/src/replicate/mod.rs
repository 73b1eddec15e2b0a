//! The paper's study as a plan of GA runs (MODEL.md §9: 30 repeats × 3 synapse types × 2
//! tasks), with the seed of every run derived from one replication seed (§10).
//!
//! This module is pure: it says *which* runs a replication is made of, what each one is
//! called on disk and which seed it gets; the `replicate` command runs them and writes files.
//!
//! - [`ReplicationConfig`]: the settings (the manifest `replication.json` holds exactly this);
//! - [`RunSpec`]: one (task, synapse, repeat) run and its [`GaConfig`];
//! - [`run_seed`]: `splitmix64` mixing of (seed, task, synapse, repeat);
//! - [`Selection`]: which runs of the plan one process makes (`--runs`, `--shard`, a job-array
//!   index), so that many processes fill one study.
//!
//! ```
//! use evolver::replicate::ReplicationConfig;
//! let config = ReplicationConfig::paper(1);
//! let plan = config.plan();
//! assert_eq!(plan.len(), 30 * 3 * 2);
//! assert_eq!(plan[0].name(), "phototaxis-unipolar-00");
//! assert_eq!(plan[0].ga.generations, 1000);
//! ```

mod select;

use serde::{Deserialize, Serialize};
use snn_arena::Task;
use snn_network::genome::SynapseType;

use crate::ga::{default_generations, GaConfig};
use crate::mutation::NodeRule;
use crate::reading::Reading;
use crate::seeds::splitmix64;
use crate::EvolverError;

pub use select::{RunList, Selection, Shard};

/// The manifest format version.
pub const MANIFEST_VERSION: u32 = 1;

/// The settings of a replication: every run it is made of follows from these.
///
/// Thread or process counts are not part of it: they cannot change a result (§10).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ReplicationConfig {
    /// Manifest format version ([`MANIFEST_VERSION`]).
    pub version: u32,
    /// Tasks, in the order given (spelled `phototaxis` / `tmaze`; a manifest with another
    /// name does not read).
    #[serde(deserialize_with = "task_names")]
    pub tasks: Vec<String>,
    /// Synapse types, in the order given.
    pub synapses: Vec<SynapseType>,
    /// Repeats per (task, synapse) (§9: 30).
    pub repeats: u32,
    /// The replication seed every run seed is derived from.
    pub seed: u64,
    /// Population size (§9: 100).
    pub population: usize,
    /// Generations of a phototaxis run (§9: 1000).
    pub phototaxis_generations: u64,
    /// Generations of a T-maze run (§9: 500).
    pub tmaze_generations: u64,
    /// Node event rule (§8a).
    pub node_rule: NodeRule,
    /// Whether this is the `--quick` preset (a label only; the numbers above are what count).
    pub quick: bool,
    /// The reading every run follows. A manifest without it is `spec`: manifests written
    /// before readings existed are MODEL.md runs, and a `spec` manifest is written as
    /// before, so their files stay byte for byte the same.
    #[serde(default, skip_serializing_if = "Reading::is_spec")]
    pub reading: Reading,
}

/// The manifest's task names, each `phototaxis` or `tmaze` (else an error saying so, rather
/// than a plan without that task).
fn task_names<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<String>, D::Error> {
    let names = Vec::<String>::deserialize(d)?;
    for name in &names {
        if name.parse::<Task>().is_err() {
            return Err(serde::de::Error::custom(format!(
                "`{name}` is not a valid task: expected phototaxis or tmaze"
            )));
        }
    }
    Ok(names)
}

impl ReplicationConfig {
    /// MODEL.md §9 as the paper ran it: both tasks, all three synapse types, 30 repeats,
    /// population 100, 1000 / 500 generations, node rule "text".
    pub fn paper(seed: u64) -> ReplicationConfig {
        ReplicationConfig {
            version: MANIFEST_VERSION,
            tasks: vec![Task::Phototaxis.to_string(), Task::TMaze.to_string()],
            synapses: SynapseType::ALL.to_vec(),
            repeats: 30,
            seed,
            population: 100,
            phototaxis_generations: default_generations(Task::Phototaxis),
            tmaze_generations: default_generations(Task::TMaze),
            node_rule: NodeRule::Text,
            quick: false,
            reading: Reading::spec(),
        }
    }

    /// The `--quick` preset: the same design at a size that runs in a few minutes on two
    /// cores (3 repeats, population 20, 20 / 10 generations).
    pub fn quick(seed: u64) -> ReplicationConfig {
        ReplicationConfig {
            repeats: 3,
            population: 20,
            phototaxis_generations: 20,
            tmaze_generations: 10,
            quick: true,
            ..ReplicationConfig::paper(seed)
        }
    }

    /// Whether it has the paper's design and sizes (§9) whatever its seed, reading and node
    /// rule: both tasks, all three synapse types, 30 repeats, population 100, 1000 / 500
    /// generations. A smaller replication is a pilot: its claims are not the paper's.
    pub fn is_paper_size(&self) -> bool {
        let paper = ReplicationConfig::paper(self.seed);
        self.tasks == paper.tasks
            && self.synapses == paper.synapses
            && (self.repeats, self.population) == (paper.repeats, paper.population)
            && self.phototaxis_generations == paper.phototaxis_generations
            && self.tmaze_generations == paper.tmaze_generations
    }

    /// The tasks, parsed (an error names a task that is neither `phototaxis` nor `tmaze`).
    pub fn parsed_tasks(&self) -> Result<Vec<Task>, EvolverError> {
        self.tasks
            .iter()
            .map(|t| {
                t.parse::<Task>().map_err(|_| EvolverError::Parse {
                    what: "task",
                    text: t.clone(),
                    expected: "phototaxis or tmaze",
                })
            })
            .collect()
    }

    /// Generations of a run of `task`.
    pub fn generations(&self, task: Task) -> u64 {
        match task {
            Task::Phototaxis => self.phototaxis_generations,
            Task::TMaze => self.tmaze_generations,
        }
    }

    /// Checks the settings: at least one task, synapse type and repeat, no duplicates, and
    /// a population the GA accepts.
    pub fn validate(&self) -> Result<(), EvolverError> {
        let tasks = self.parsed_tasks()?;
        let invalid = |field: &'static str, value: String, expected: &'static str| {
            Err(EvolverError::Config {
                field,
                value,
                expected,
            })
        };
        if tasks.is_empty() || has_duplicates(&tasks) {
            return invalid("tasks", self.tasks.join(","), "one or more distinct tasks");
        }
        if self.synapses.is_empty() || has_duplicates(&self.synapses) {
            let text = self
                .synapses
                .iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>()
                .join(",");
            return invalid("synapses", text, "one or more distinct synapse types");
        }
        if self.repeats == 0 || self.repeats > 10_000 {
            return invalid("repeats", self.repeats.to_string(), "1 to 10000");
        }
        if self.version != MANIFEST_VERSION {
            return invalid("version", self.version.to_string(), "manifest version 1");
        }
        GaConfig {
            population: self.population,
            ..GaConfig::new(Task::Phototaxis, SynapseType::Unipolar)
        }
        .validate()
    }

    /// Every run, repeat-major (all of repeat 0, then all of repeat 1, …), so that a
    /// replication stopped early holds whole repeats of every (task, synapse) cell.
    /// Unparsable tasks are skipped (call [`ReplicationConfig::validate`] first).
    pub fn plan(&self) -> Vec<RunSpec> {
        let tasks = self.parsed_tasks().unwrap_or_default();
        let mut plan = Vec::new();
        for repeat in 0..self.repeats {
            for &task in &tasks {
                for &synapse in &self.synapses {
                    let ga = GaConfig {
                        task,
                        synapse,
                        population: self.population,
                        generations: self.generations(task),
                        seed: run_seed(self.seed, task, synapse, repeat),
                        node_rule: self.node_rule,
                        reading: self.reading,
                    };
                    plan.push(RunSpec {
                        task,
                        synapse,
                        repeat,
                        ga,
                    });
                }
            }
        }
        plan
    }
}

fn has_duplicates<T: PartialEq>(items: &[T]) -> bool {
    items
        .iter()
        .enumerate()
        .any(|(k, a)| items[..k].contains(a))
}

/// One run of a replication.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// The task.
    pub task: Task,
    /// The synapse type.
    pub synapse: SynapseType,
    /// The repeat index, from 0.
    pub repeat: u32,
    /// The GA settings, seed included.
    pub ga: GaConfig,
}

/// A run's directory name: `<task>-<synapse>-<repeat, two digits at least>`.
///
/// ```
/// use snn_arena::Task;
/// use snn_network::genome::SynapseType;
/// assert_eq!(evolver::replicate::run_name(Task::TMaze, SynapseType::Bipolar, 3), "tmaze-bipolar-03");
/// ```
pub fn run_name(task: Task, synapse: SynapseType, repeat: u32) -> String {
    format!("{task}-{synapse}-{repeat:02}")
}

impl RunSpec {
    /// The run's directory name ([`run_name`]).
    pub fn name(&self) -> String {
        run_name(self.task, self.synapse, self.repeat)
    }

    /// Evaluations the run makes: the population, then two per generation.
    pub fn evaluations(&self) -> u64 {
        self.ga.population as u64 + 2 * self.ga.generations
    }
}

/// Index of a task in the seed mix (0 phototaxis, 1 T-maze).
const fn task_index(task: Task) -> u64 {
    match task {
        Task::Phototaxis => 0,
        Task::TMaze => 1,
    }
}

/// Index of a synapse type in the seed mix (its position in MODEL.md §2: 0, 1, 2).
const fn synapse_index(synapse: SynapseType) -> u64 {
    match synapse {
        SynapseType::Unipolar => 0,
        SynapseType::Bipolar => 1,
        SynapseType::Constant => 2,
    }
}

/// The experiment seed of one run (§10):
/// `splitmix64(splitmix64(splitmix64(splitmix64(S) ^ task) ^ synapse) ^ repeat)` with task
/// 0 = phototaxis, 1 = T-maze and synapse 0 = unipolar, 1 = bipolar, 2 = constant.
///
/// Every stage is a bijection, so two runs that differ in one coordinate never share a seed.
/// A run does not depend on which other runs the replication holds: `--tasks tmaze` gives
/// the same T-maze runs as a replication of both tasks.
pub const fn run_seed(seed: u64, task: Task, synapse: SynapseType, repeat: u32) -> u64 {
    let (t, s) = (task_index(task), synapse_index(synapse));
    splitmix64(splitmix64(splitmix64(splitmix64(seed) ^ t) ^ s) ^ repeat as u64)
}

#[cfg(test)]
#[path = "tests.rs"]
mod tests;
