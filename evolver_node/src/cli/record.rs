//! `--record`: recording evaluations as rosbag2 bags (trial and evolve share this).

use std::path::Path;

use anyhow::Context;
use arena_sim_node::Task;
use evolver_node::bag_recorder::{BagRecorder, TrialInfo};
use evolver_node::runner::{evaluate, Evaluation};
use snn_controller_node::genome::Genome;

/// Evaluates `genome` as [`evaluate`] does and records every message into the bag folder
/// `dir` (written as `<dir>.partial/` and renamed when complete). Returns the evaluation
/// and the finished bag's message count.
pub fn evaluate_recorded(
    genome: &Genome,
    task: Task,
    experiment_seed: u64,
    individual: u64,
    dir: &Path,
    source: &str,
) -> anyhow::Result<(Evaluation, u64)> {
    let info = TrialInfo { task, genome: genome.clone(), experiment_seed, individual, source: source.to_string() };
    let mut recorder = BagRecorder::create(dir, info).with_context(|| format!("cannot start bag {}", dir.display()))?;
    let eval = evaluate(genome, task, experiment_seed, individual, &mut recorder)
        .with_context(|| format!("while recording bag {}", dir.display()))?;
    let summary = recorder.finish().with_context(|| format!("cannot finish bag {}", dir.display()))?;
    Ok((eval, summary.message_count))
}
