//! What the report re-runs in process: the best T-maze controllers (Figures 9 and 10), every
//! T-maze repeat's final best (the phase-2 routes), the first phototaxis repeats'
//! generation 0, and every final best on fresh trial seeds (the re-evaluated best,
//! [`crate::reevaluation`]). Each re-run with the GA's own seeds is checked against what its
//! run recorded, so the figures and analyses show the controllers the study made.
//!
//! The final best genomes come from the caller (a [`BestGenome`]: the `report` command reads
//! them from the run folders); this module reads no file.

use evolver::evaluation::{Evaluation, Plan};
use evolver::ga::initial_genomes;
use evolver::observer::{NullObserver, Observer, VecObserver};
use evolver::reading::Reading;
use evolver::runner::evaluate_in_process;
use evolver::EvolverError;
use rayon::prelude::*;
use snn_arena::Task;
use snn_network::genome::{Genome, SynapseType};

use crate::gen0::{Gen0Sample, LowLowReading, OutputMix, OutputMixRecorder};
use crate::reevaluation::{fresh_individual, Reevaluation, REEVALUATIONS};
use crate::routes::{Phase2Route, RouteCounts, RouteRecorder};
use crate::text::{Inputs, Replayed};
use crate::RunData;

/// Gives the final best genome of a run (`best_genome.json` of its folder).
pub type BestGenome<'a> =
    dyn Fn(&RunData) -> Result<Genome, Box<dyn std::error::Error + Send + Sync>> + Sync + 'a;

/// A re-run the report makes did not repeat its run, or could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RerunError {
    /// The final best genome of a run could not be had.
    #[error("the final best genome of {run}")]
    Genome {
        /// The run (`tmaze-bipolar-03`).
        run: String,
        /// Why.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The final best controller's re-run gave another fitness than its run recorded.
    #[error(
        "{run}: re-running the best controller gave fitness {got} but the run recorded {recorded}"
    )]
    Fitness {
        /// The run.
        run: String,
        /// The re-run's fitness.
        got: f64,
        /// The run's.
        recorded: f64,
    },
    /// A re-created generation 0 does not hold a solver exactly when its run says so.
    #[error("{run}: its re-created generation 0 {holds} a solver, but the run recorded first solved {first_solved:?}")]
    Gen0 {
        /// The run.
        run: String,
        /// `"holds"` or `"holds no"`.
        holds: &'static str,
        /// The run's first solved generation.
        first_solved: Option<u64>,
    },
    /// The evaluation failed.
    #[error(transparent)]
    Evolver(#[from] EvolverError),
}

/// Re-runs the final best controller of `run` with its own trial seeds into `recorder`,
/// and checks that the re-run gives the fitness the GA recorded.
pub fn rerun_best(
    best_genome: &BestGenome<'_>,
    run: &RunData,
    reading: &Reading,
    recorder: &mut dyn Observer,
) -> Result<(Evaluation, Genome), RerunError> {
    let genome = best_genome(run).map_err(|source| RerunError::Genome {
        run: run.name(),
        source,
    })?;
    let evaluation = evaluate_in_process(
        &genome,
        &Plan::new(run.task, run.seed, run.best_id).under(reading),
        recorder,
    )?;
    if evaluation.fitness != run.final_stats.best {
        return Err(RerunError::Fitness {
            run: run.name(),
            got: evaluation.fitness,
            recorded: run.final_stats.best,
        });
    }
    Ok((evaluation, genome))
}

/// Re-runs the final best controller of the best T-maze repeat of each synapse type.
pub fn replay_best(
    best_genome: &BestGenome<'_>,
    inputs: &Inputs,
    synapses: &[SynapseType],
) -> Result<Vec<Replayed>, RerunError> {
    let mut out = Vec::new();
    for &s in synapses {
        let best = inputs
            .runs
            .iter()
            .filter(|r| r.task == Task::TMaze && r.synapse == s)
            .min_by(|a, b| a.final_stats.best.total_cmp(&b.final_stats.best));
        let Some(run) = best else { continue };
        let mut recorder = VecObserver::default();
        let (evaluation, genome) =
            rerun_best(best_genome, run, &inputs.config.reading, &mut recorder)?;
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
pub fn tmaze_routes(
    best_genome: &BestGenome<'_>,
    inputs: &Inputs,
    synapses: &[SynapseType],
) -> Result<Vec<(SynapseType, RouteCounts)>, RerunError> {
    let cells: Vec<&RunData> = inputs
        .runs
        .iter()
        .filter(|r| r.task == Task::TMaze)
        .collect();
    let routes: Vec<(SynapseType, Vec<Phase2Route>)> = cells
        .par_iter()
        .map(|run| {
            let mut recorder = RouteRecorder::under(inputs.config.reading.arena);
            rerun_best(best_genome, run, &inputs.config.reading, &mut recorder)?;
            Ok((run.synapse, recorder.routes))
        })
        .collect::<Result<_, RerunError>>()?;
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

/// Every run's final best controller evaluated again [`REEVALUATIONS`] times on fresh trial
/// seeds (`trial_seed(run seed, 2⁶³ + k, r)`, [`crate::reevaluation`]) under the study's
/// reading, in parallel; one [`Reevaluation`] per run of `inputs`, in their order.
pub fn reevaluate_best(
    best_genome: &BestGenome<'_>,
    inputs: &Inputs,
) -> Result<Vec<Reevaluation>, RerunError> {
    let genomes: Vec<Genome> = inputs
        .runs
        .par_iter()
        .map(|run| {
            best_genome(run).map_err(|source| RerunError::Genome {
                run: run.name(),
                source,
            })
        })
        .collect::<Result<_, _>>()?;
    let jobs: Vec<(usize, u64)> = (0..inputs.runs.len())
        .flat_map(|i| (0..REEVALUATIONS).map(move |k| (i, k)))
        .collect();
    let evaluations: Vec<Evaluation> = jobs
        .par_iter()
        .map(|&(i, k)| {
            let run = &inputs.runs[i];
            evaluate_in_process(
                &genomes[i],
                &Plan::new(run.task, run.seed, fresh_individual(k)).under(&inputs.config.reading),
                &mut NullObserver,
            )
        })
        .collect::<Result<_, EvolverError>>()?;
    Ok(evaluations
        .chunks(REEVALUATIONS as usize)
        .map(Reevaluation::of)
        .collect())
}

/// Phototaxis repeats per synapse type whose generation 0 the report re-creates.
pub const GEN0_REPEATS: usize = 3;

/// Generation 0 of the first [`GEN0_REPEATS`] phototaxis repeats of each type, re-created
/// (same genomes, same trial seeds) and re-run in parallel, with the output pairs of every
/// step, and re-run again under each other reading of (low, low). Checks that a repeat's
/// generation 0 holds a solver exactly when its run says it was solved at generation 0.
pub fn phototaxis_gen0(
    inputs: &Inputs,
    synapses: &[SynapseType],
) -> Result<Vec<(SynapseType, Gen0Sample)>, RerunError> {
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
            let sites = inputs.config.reading.network.sites;
            let (genomes, _) = initial_genomes(s, sites, population, run.seed);
            type Result0 = (Evaluation, OutputMix, [bool; 2]);
            let results: Vec<Result0> = genomes
                .par_iter()
                .enumerate()
                .map(|(k, genome)| {
                    let k = k as u64;
                    let mut recorder = OutputMixRecorder::default();
                    let e = evaluate_in_process(
                        genome,
                        &Plan::new(Task::Phototaxis, run.seed, k).under(&inputs.config.reading),
                        &mut recorder,
                    )?;
                    let mut under = [false; 2];
                    for (s, reading) in under.iter_mut().zip(LowLowReading::ALL) {
                        *s = reading.evaluate(genome, run.seed, k)?.solved;
                    }
                    Ok((e, recorder.mix, under))
                })
                .collect::<Result<_, EvolverError>>()?;
            let solved = results.iter().any(|(e, _, _)| e.solved);
            if solved != (run.first_solved == Some(0)) {
                return Err(RerunError::Gen0 {
                    run: run.name(),
                    holds: if solved { "holds" } else { "holds no" },
                    first_solved: run.first_solved,
                });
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::run;
    use evolver::replicate::ReplicationConfig;
    use evolver::seeds::trial_seed;

    /// Re-evaluation k of a run's final best is the GA's evaluation of it with individual id
    /// 2⁶³ + k: run 0 of it has the trial seed `trial_seed(run seed, 2⁶³ + k, 0)`, ten distinct
    /// seeds per run, none the one the GA's evaluation of the best had. One [`Reevaluation`]
    /// per run, in the runs' order, and the same again on a second call (parallel order does
    /// not matter).
    #[test]
    fn final_bests_are_re_evaluated_on_fresh_seeds() {
        let (genomes, _) = initial_genomes(
            SynapseType::Constant,
            snn_network::genome::SiteRule::NoIo,
            2,
            7,
        );
        let mut runs = vec![
            run(Task::Phototaxis, SynapseType::Constant, 0, Some(0), 1.0),
            run(Task::Phototaxis, SynapseType::Constant, 1, None, 1.0),
        ];
        (runs[0].seed, runs[1].seed) = (11, 12);
        let inputs = Inputs {
            config: ReplicationConfig::quick(1),
            runs,
            planned: 2,
            wall_seconds: 0.0,
            robot_steps: 0,
            run_seconds: 0.0,
        };
        let best: &BestGenome<'_> = &|r| Ok(genomes[r.repeat as usize].clone());
        let out = reevaluate_best(best, &inputs).unwrap();
        assert_eq!(out.len(), 2);
        for (r, re) in inputs.runs.iter().zip(&out) {
            assert_eq!(re.evaluations(), REEVALUATIONS as usize);
            let fresh: Vec<Evaluation> = (0..REEVALUATIONS)
                .map(|k| {
                    let genome = &genomes[r.repeat as usize];
                    let id = fresh_individual(k);
                    evaluate_in_process(genome, &Plan::new(r.task, r.seed, id), &mut NullObserver)
                        .unwrap()
                })
                .collect();
            assert_eq!(*re, Reevaluation::of(&fresh));
            let mut seeds: Vec<u64> = fresh.iter().map(|e| e.runs[0].seed).collect();
            assert_eq!(seeds[3], trial_seed(r.seed, (1 << 63) + 3, 0));
            assert!(!seeds.contains(&trial_seed(r.seed, r.best_id, 0)));
            seeds.sort_unstable();
            seeds.dedup();
            assert_eq!(seeds.len(), REEVALUATIONS as usize);
        }
        assert_eq!(reevaluate_best(best, &inputs).unwrap(), out);
    }
}
