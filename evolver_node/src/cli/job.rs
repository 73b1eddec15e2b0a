//! The evaluation `evaluate` and `record` make and the JSON they print for it.

use std::path::PathBuf;

use clap::Args;
use evolver::evaluation::Evaluation;
use evolver::reading::Reading;
use snn_arena::Task;
use snn_network::genome::Genome;

/// The evaluation `evaluate` and `record` make: a genome on a task, with the seeds of one
/// individual of one experiment (§10).
#[derive(Debug, Args)]
pub struct JobArgs {
    /// The task: phototaxis or tmaze.
    #[arg(long)]
    pub task: Task,
    /// Genome JSON file.
    #[arg(long)]
    pub genome: PathBuf,
    /// Experiment seed (with the individual id it sets every trial seed, §10).
    #[arg(long)]
    pub seed: u64,
    /// Individual id (as in the GA; feeds the trial seeds).
    #[arg(long, default_value_t = 0)]
    pub individual: u64,
}

/// The JSON `evaluate` and `record` print for an evaluation of `genome`.
pub fn evaluation_json(
    task: Task,
    genome: &Genome,
    seed: u64,
    individual: u64,
    reading: &Reading,
    eval: &Evaluation,
) -> serde_json::Value {
    let mut json = serde_json::json!({
        "task": task.as_str(),
        "synapse": genome.synapse.as_str(),
        "seed": seed,
        "individual": individual,
        "fitness": eval.fitness,
        "solved": eval.solved,
        "steps": eval.steps(),
        "runs": eval.runs,
    });
    if !reading.is_spec() {
        // Under MODEL.md's reading the JSON stays as it was before readings existed.
        json["reading"] = serde_json::json!(reading);
    }
    json
}
