//! The genomes the study bench runs, taken from the committed paper-size study
//! (`results/runs/<task>-<synapse>-<rr>/`): per cell (task × synapse type) the final best
//! genomes of the first repeats, each evaluated as the GA evaluated it (its run's experiment
//! seed and its individual id, under the run's reading), and individuals of the first
//! repeat's generation 0. Generation 0 is not committed: it is made again from the run's
//! experiment seed with the GA's own creation code (`evolver::ga::initial_genomes`, the
//! genomes `Ga::new` evaluates), so it is the run's generation 0 exactly.

use std::path::{Path, PathBuf};

use evolver::evaluation::Plan;
use evolver::ga::initial_genomes;
use evolver::run_folder::{RunFolder, RunSummary};
use snn_arena::Task;
use snn_network::genome::SiteRule;
use snn_network::genome::{Genome, SynapseType};

/// One genome to evaluate, with what its evaluation needs.
#[derive(Debug, Clone)]
pub struct Subject {
    /// `<run>/best` or `<run>/gen0-<k>`.
    pub label: String,
    /// The genome.
    pub genome: Genome,
    /// Its evaluation as the GA made it: task, run seed, individual id, the run's reading.
    pub plan: Plan,
    /// A final best's fitness as its run's summary.json records it (the bench checks that it
    /// evaluates to exactly that); `None` for generation 0.
    pub recorded_fitness: Option<f64>,
}

/// One cell of the study and its subjects.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The task.
    pub task: Task,
    /// The synapse type.
    pub synapse: SynapseType,
    /// The genomes run, bests first.
    pub subjects: Vec<Subject>,
}

impl Cell {
    /// `<task>/<synapse>`.
    pub fn name(&self) -> String {
        format!("{}/{}", self.task, self.synapse)
    }
}

/// How many genomes of each cell.
#[derive(Debug, Clone, Copy)]
pub struct Choice {
    /// Final bests of repeats 00, 01, …
    pub bests: u32,
    /// Generation-0 individuals 0, 1, … of repeat 00.
    pub gen0: u64,
}

/// The committed study's run folders.
pub fn study_runs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../results/runs")
}

fn summary(run: &RunFolder) -> RunSummary {
    let path = run.summary();
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    RunSummary::from_json(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn best_genome(run: &RunFolder) -> Genome {
    let path = run.best_genome();
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Genome::from_json(&text, SiteRule::NoIo).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The six cells (phototaxis then T-maze; unipolar, bipolar, constant) with `choice`'s
/// genomes each.
pub fn cells(choice: Choice) -> Vec<Cell> {
    let runs = study_runs();
    let mut cells = Vec::new();
    for task in [Task::Phototaxis, Task::TMaze] {
        for synapse in SynapseType::ALL {
            let mut subjects = Vec::new();
            for repeat in 0..choice.bests.max(u32::from(choice.gen0 > 0)) {
                let name = format!("{task}-{synapse}-{repeat:02}");
                let run = RunFolder::new(runs.join(&name));
                let s = summary(&run);
                assert_eq!((s.config.task, s.config.synapse), (task, synapse), "{name}");
                let plan = |individual| {
                    Plan::new(task, s.config.seed, individual).under(&s.config.reading)
                };
                if repeat < choice.bests {
                    subjects.push(Subject {
                        label: format!("{name}/best"),
                        genome: best_genome(&run),
                        plan: plan(s.best.id),
                        recorded_fitness: Some(s.best.fitness),
                    });
                }
                if repeat == 0 && choice.gen0 > 0 {
                    let (genomes, _) = initial_genomes(
                        synapse,
                        s.config.reading.network.sites,
                        s.config.population,
                        s.config.seed,
                    );
                    for (k, genome) in genomes.into_iter().enumerate().take(choice.gen0 as usize) {
                        subjects.push(Subject {
                            label: format!("{name}/gen0-{k}"),
                            genome,
                            plan: plan(k as u64),
                            recorded_fitness: None,
                        });
                    }
                }
            }
            cells.push(Cell {
                task,
                synapse,
                subjects,
            });
        }
    }
    cells
}
