//! What the report re-runs in process: the best T-maze controllers (Figures 9 and 10), every
//! T-maze repeat's final best (the phase-2 routes) and the first phototaxis repeats'
//! generation 0.

use std::path::Path;

use anyhow::bail;
use arena_sim_node::Task;
use evolver::ga::initial_genomes;
use evolver::reading::Reading;
use evolver::recorder::{Recorder, VecRecorder};
use evolver::runner::{evaluate_in, Evaluation};
use evolver_report::gen0::{Gen0Sample, LowLowReading, OutputMix, OutputMixRecorder};
use evolver_report::routes::{Phase2Route, RouteCounts, RouteRecorder};
use evolver_report::RunData;
use rayon::prelude::*;
use snn_controller_node::genome::{Genome, SynapseType};

use super::super::files::load_genome;
use evolver::run_folder::StudyFolder;

use evolver_report::text::{Inputs, Replayed};

/// Re-runs the final best controller of `run` with its own trial seeds into `recorder`,
/// and checks that the re-run gives the fitness the GA recorded.
pub(super) fn rerun_best(
    dir: &Path,
    run: &RunData,
    reading: &Reading,
    recorder: &mut dyn Recorder,
) -> anyhow::Result<(Evaluation, Genome)> {
    let name = format!("{}-{}-{:02}", run.task, run.synapse, run.repeat);
    let path = StudyFolder::new(dir).run(&name).best_genome();
    let genome = load_genome(&path)?;
    let evaluation = evaluate_in(&genome, run.task, run.seed, run.best_id, reading, recorder)?;
    if evaluation.fitness != run.final_stats.best {
        bail!(
            "{name}: re-running the best controller gave fitness {} but the run recorded {}",
            evaluation.fitness,
            run.final_stats.best
        );
    }
    Ok((evaluation, genome))
}

/// Re-runs the final best controller of the best T-maze repeat of each synapse type.
pub(super) fn replay_best(
    dir: &Path,
    inputs: &Inputs,
    synapses: &[SynapseType],
) -> anyhow::Result<Vec<Replayed>> {
    let mut out = Vec::new();
    for &s in synapses {
        let best = inputs
            .runs
            .iter()
            .filter(|r| r.task == Task::TMaze && r.synapse == s)
            .min_by(|a, b| a.final_stats.best.total_cmp(&b.final_stats.best));
        let Some(run) = best else { continue };
        let mut recorder = VecRecorder::default();
        let (evaluation, genome) = rerun_best(dir, run, &inputs.config.reading, &mut recorder)?;
        out.push(Replayed {
            run: run.clone(),
            evaluation,
            recorder,
            genome_json: genome.to_json(),
        });
    }
    Ok(out)
}

/// The phase-2 routes of the final best controller of every T-maze repeat, per synapse
/// type (re-run in parallel, each with its own trial seeds).
pub(super) fn tmaze_routes(
    dir: &Path,
    inputs: &Inputs,
    synapses: &[SynapseType],
) -> anyhow::Result<Vec<(SynapseType, RouteCounts)>> {
    let cells: Vec<&RunData> = inputs
        .runs
        .iter()
        .filter(|r| r.task == Task::TMaze)
        .collect();
    let routes: Vec<(SynapseType, Vec<Phase2Route>)> = cells
        .par_iter()
        .map(|run| {
            let mut recorder = RouteRecorder::default();
            rerun_best(dir, run, &inputs.config.reading, &mut recorder)?;
            Ok((run.synapse, recorder.routes))
        })
        .collect::<anyhow::Result<_>>()?;
    Ok(synapses
        .iter()
        .map(|&s| {
            let mut counts = RouteCounts::default();
            for (_, r) in routes.iter().filter(|(t, _)| *t == s) {
                counts.add(r);
            }
            (s, counts)
        })
        .collect())
}

/// Phototaxis repeats per synapse type whose generation 0 the report re-creates.
pub(super) const GEN0_REPEATS: usize = 3;

/// Generation 0 of the first [`GEN0_REPEATS`] phototaxis repeats of each type, re-created
/// (same genomes, same trial seeds) and re-run in parallel, with the output pairs of every
/// step, and re-run again under each other reading of (low, low). Checks that a repeat's generation 0 holds a solver exactly when its run says it
/// was solved at generation 0.
pub(super) fn phototaxis_gen0(
    inputs: &Inputs,
    synapses: &[SynapseType],
) -> anyhow::Result<Vec<(SynapseType, Gen0Sample)>> {
    let population = inputs.config.population;
    let mut out = Vec::new();
    for &s in synapses {
        let mut sample = Gen0Sample::default();
        let repeats = inputs
            .runs
            .iter()
            .filter(|r| r.task == Task::Phototaxis && r.synapse == s)
            .take(GEN0_REPEATS);
        for run in repeats {
            let (genomes, _) = initial_genomes(s, population, run.seed);
            type Result0 = (Evaluation, OutputMix, [bool; 2]);
            let results: Vec<Result0> = genomes
                .par_iter()
                .enumerate()
                .map(|(k, genome)| {
                    let k = k as u64;
                    let mut recorder = OutputMixRecorder::default();
                    let e = evaluate_in(
                        genome,
                        Task::Phototaxis,
                        run.seed,
                        k,
                        &inputs.config.reading,
                        &mut recorder,
                    )?;
                    let mut under = [false; 2];
                    for (s, reading) in under.iter_mut().zip(LowLowReading::ALL) {
                        *s = reading.evaluate(genome, run.seed, k)?.solved;
                    }
                    Ok((e, recorder.mix, under))
                })
                .collect::<anyhow::Result<_>>()?;
            let solved = results.iter().any(|(e, _, _)| e.solved);
            if solved != (run.first_solved == Some(0)) {
                bail!(
                    "phototaxis-{s}-{:02}: its re-created generation 0 {} a solver, but the run recorded first solved {:?}",
                    run.repeat,
                    if solved { "holds" } else { "holds no" },
                    run.first_solved
                );
            }
            sample.repeats += 1;
            for (e, mix, under) in &results {
                sample.add(e, mix, *under);
            }
        }
        if sample.repeats > 0 {
            out.push((s, sample));
        }
    }
    Ok(out)
}
