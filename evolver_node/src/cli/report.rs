//! `evolver_node report DIR [--out OUT]`: reads a replication (complete runs only), writes
//! `REPORT.md` (Tables 1–4 beside the paper's, claim verdicts, the headline), `runs.csv`,
//! `curves.csv`, `summary.json` and `figures/` (Figures 5–10 as PNG and SVG). Figures 9 and
//! 10 re-run the best T-maze controllers in process with a `VecRecorder`; the phase-2 route
//! table re-runs every T-maze repeat's final best controller with a `RouteRecorder`, and the
//! generation-0 table re-creates the first phototaxis repeats' random networks.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use arena_sim_node::geometry::Arena;
use arena_sim_node::Task;
use clap::Args;
use evolver::ga::initial_genomes;
use evolver::reading::Reading;
use evolver::recorder::{Recorder, VecRecorder};
use evolver::replicate::ReplicationConfig;
use evolver::runner::{evaluate_in, Evaluation};
use evolver_report::figures::{self, DrawResult, Trace};
use evolver_report::gen0::{Gen0Sample, LowLowReading, OutputMix, OutputMixRecorder};
use evolver_report::routes::{Phase2Route, RouteCounts, RouteRecorder};
use evolver_report::{parse_generations_csv, RunData};
use plotters::prelude::*;
use rayon::prelude::*;
use snn_controller_node::genome::{Genome, SynapseType};

use super::files::{load_genome, write_atomic};
use evolver::run_folder::{
    RunSummary, RunTiming, StudyFolder, CURVES_CSV, FIGURES, MANIFEST, REPORT, RUNS_CSV, SESSIONS,
    SUMMARY,
};

#[path = "report_text.rs"]
mod text;

/// Arguments of `report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The replication directory (`replicate --out`).
    pub dir: PathBuf,
    /// Where to write the report (default: DIR).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The reading the replication must have been run under (its manifest says which; a
    /// different one is refused). Default: the manifest's.
    #[arg(long)]
    pub reading: Option<Reading>,
}

/// A best T-maze controller re-run for Figures 9 and 10.
pub struct Replayed {
    /// Its run.
    pub run: RunData,
    /// The evaluation the re-run gave (equal to the GA's).
    pub evaluation: Evaluation,
    /// Everything recorded.
    pub recorder: VecRecorder,
    /// Genome file.
    pub genome_json: String,
}

/// What a report is made from.
pub struct Inputs {
    /// The manifest.
    pub config: ReplicationConfig,
    /// Complete runs, plan order.
    pub runs: Vec<RunData>,
    /// Runs planned.
    pub planned: usize,
    /// Wall seconds over all `replicate` sessions, and robot steps of the complete runs.
    pub wall_seconds: f64,
    /// Robot steps of all complete runs.
    pub robot_steps: u64,
    /// Sum of per-run wall seconds (CPU-side time of the complete runs).
    pub run_seconds: f64,
}

fn read_json(path: &Path) -> anyhow::Result<serde_json::Value> {
    let text =
        fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{} is not JSON", path.display()))
}

/// Reads the manifest and every complete run of `dir`.
pub fn load(dir: &Path) -> anyhow::Result<Inputs> {
    let study = StudyFolder::new(dir);
    let manifest = study.manifest();
    let config: ReplicationConfig = serde_json::from_value(read_json(&manifest)?)
        .with_context(|| format!("{} is not a replication manifest", manifest.display()))?;
    let plan = config.plan();
    let mut runs = Vec::new();
    for spec in &plan {
        let run_dir = study.run(&spec.name());
        if !run_dir.is_complete() {
            continue;
        }
        let path = run_dir.summary();
        let text =
            fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
        let summary = RunSummary::from_json(&text)
            .with_context(|| format!("{} is not a run summary", path.display()))?;
        let csv = fs::read_to_string(run_dir.generations())?;
        let curve =
            parse_generations_csv(&csv).with_context(|| format!("{}", run_dir.path().display()))?;
        let timing = fs::read_to_string(run_dir.timing())
            .ok()
            .and_then(|t| RunTiming::from_json(&t).ok());
        runs.push(RunData {
            task: spec.task,
            synapse: spec.synapse,
            repeat: spec.repeat,
            seed: spec.ga.seed,
            // §9 "gens to solve" as the reading counts it (MODEL.md: the first solved
            // generation; `gens-to-solve=from-first-r1` runs record theirs).
            first_solved: summary.gens_to_solve(config.reading.evaluation.gens_to_solve),
            final_stats: summary.final_stats,
            curve,
            best_id: summary.best.id,
            robot_steps: timing.as_ref().map(|t| t.robot_steps),
            wall_seconds: timing.as_ref().map(|t| t.wall_seconds),
        });
    }
    if runs.is_empty() {
        bail!("{} holds no complete run yet", dir.display());
    }
    let sessions = fs::read_to_string(study.sessions()).unwrap_or_default();
    let wall_seconds = session_wall_seconds(&sessions);
    let robot_steps = runs.iter().filter_map(|r| r.robot_steps).sum();
    let run_seconds = runs.iter().filter_map(|r| r.wall_seconds).sum();
    Ok(Inputs {
        config,
        planned: plan.len(),
        runs,
        wall_seconds,
        robot_steps,
        run_seconds,
    })
}

/// The wall time of every `replicate` session in `sessions.jsonl`: each session's last line
/// (sessions log after every finished run, so a killed one counts up to its last run; a
/// line without a `session` id, from before ids were logged, is a session of its own).
/// Sessions that logged their start (`started_unix`) may have run at the same time (several
/// processes filling one study): they count as the union of their intervals; the others
/// (older logs, one process after the other) as the sum of their wall times.
fn session_wall_seconds(sessions: &str) -> f64 {
    let mut last: BTreeMap<String, (Option<f64>, f64)> = BTreeMap::new();
    for (k, v) in sessions
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .enumerate()
    {
        let id = v["session"]
            .as_str()
            .map_or_else(|| format!("line {k}"), str::to_owned);
        if let Some(w) = v["wall_seconds"].as_f64() {
            last.insert(id, (v["started_unix"].as_f64(), w));
        }
    }
    let mut intervals: Vec<(f64, f64)> = last
        .values()
        .filter_map(|&(start, w)| Some((start?, start? + w)))
        .collect();
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut union = 0.0;
    let mut open: Option<(f64, f64)> = None;
    for (a, b) in intervals {
        open = match open {
            Some((s, e)) if a <= e => Some((s, e.max(b))),
            Some((s, e)) => {
                union += e - s;
                Some((a, b))
            }
            None => Some((a, b)),
        };
    }
    union += open.map_or(0.0, |(s, e)| e - s);
    let unstarted: f64 = last
        .values()
        .filter(|(start, _)| start.is_none())
        .map(|&(_, w)| w)
        .sum();
    unstarted + union
}

/// Re-runs the final best controller of `run` with its own trial seeds into `recorder`,
/// and checks that the re-run gives the fitness the GA recorded.
fn rerun_best(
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
fn replay_best(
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
fn tmaze_routes(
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
const GEN0_REPEATS: usize = 3;

/// Generation 0 of the first [`GEN0_REPEATS`] phototaxis repeats of each type, re-created
/// (same genomes, same trial seeds) and re-run in parallel, with the output pairs of every
/// step, and re-run again under each other reading of (low, low). Checks that a repeat's generation 0 holds a solver exactly when its run says it
/// was solved at generation 0.
fn phototaxis_gen0(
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

/// A figure to draw, on whichever backend.
enum Figure<'a> {
    Generations {
        title: String,
        task: Task,
        rates: bool,
    },
    /// The paths, in the T-maze of the replication's reading.
    Paths(&'a [Trace<'a>], &'a Arena),
    Weights(&'a [Trace<'a>]),
}

impl Figure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
        runs: &[RunData],
        synapses: &[SynapseType],
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        match self {
            Figure::Generations { title, task, rates } => {
                let panels = if *rates {
                    figures::rate_panels()
                } else {
                    figures::controller_panels()
                };
                figures::draw_generations(root, title, runs, *task, synapses, &panels)
            }
            Figure::Paths(t, arena) => figures::draw_paths(
                root,
                "Figure 9: best T-maze controller of each type, run 0",
                t,
                arena,
            ),
            Figure::Weights(t) => figures::draw_weights(
                root,
                "Figure 10: best T-maze memristive controllers, first 900 robot steps of run 0",
                t,
            ),
        }
    }
}

/// Draws one figure as `<stem>.png` and `<stem>.svg`.
fn draw_both(
    dir: &Path,
    stem: &str,
    figure: &Figure<'_>,
    runs: &[RunData],
    synapses: &[SynapseType],
) -> anyhow::Result<()> {
    let size = match figure {
        Figure::Generations { .. } => (1100, 900),
        _ => (1200, 620),
    };
    let png = dir.join(format!("{stem}.png"));
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        figure
            .draw(&root, runs, synapses)
            .map_err(|e| anyhow::anyhow!("drawing {}: {e}", png.display()))?;
    }
    let svg = dir.join(format!("{stem}.svg"));
    let root = SVGBackend::new(&svg, size).into_drawing_area();
    figure
        .draw(&root, runs, synapses)
        .map_err(|e| anyhow::anyhow!("drawing {}: {e}", svg.display()))?;
    Ok(())
}

/// Writes the report.
pub fn run(args: ReportArgs) -> anyhow::Result<()> {
    let dir = &args.dir;
    let out = args.out.clone().unwrap_or_else(|| dir.clone());
    let inputs = load(dir)?;
    if let Some(asked) = &args.reading {
        asked.check_same(
            &inputs.config.reading,
            &format!("the replication in {}", dir.display()),
        )?;
    }
    let synapses = inputs.config.synapses.clone();
    let tasks = inputs.config.parsed_tasks()?;
    let figures_dir = out.join(FIGURES);
    fs::create_dir_all(&figures_dir)
        .with_context(|| format!("cannot create {}", figures_dir.display()))?;
    let runs = &inputs.runs;
    for &task in &tasks {
        let (a, b) = if task == Task::Phototaxis {
            (5, 6)
        } else {
            (7, 8)
        };
        let title = format!("Figure {a}: {task}, mean over repeats (bars: standard error)");
        draw_both(
            &figures_dir,
            &format!("fig{a}_{task}"),
            &Figure::Generations {
                title,
                task,
                rates: false,
            },
            runs,
            &synapses,
        )?;
        let title =
            format!("Figure {b}: {task}, mutation rates, mean over repeats (bars: standard error)");
        draw_both(
            &figures_dir,
            &format!("fig{b}_{task}"),
            &Figure::Generations {
                title,
                task,
                rates: true,
            },
            runs,
            &synapses,
        )?;
    }
    let replayed = if tasks.contains(&Task::TMaze) {
        replay_best(dir, &inputs, &synapses)?
    } else {
        Vec::new()
    };
    let run0: Vec<Vec<_>> = replayed
        .iter()
        .map(|r| {
            r.recorder
                .steps
                .iter()
                .filter(|s| s.run == 0)
                .cloned()
                .collect()
        })
        .collect();
    if !replayed.is_empty() {
        let traces: Vec<Trace<'_>> = replayed
            .iter()
            .zip(&run0)
            .map(|(r, s)| Trace {
                synapse: r.run.synapse,
                steps: s,
            })
            .collect();
        draw_both(
            &figures_dir,
            "fig9_tmaze_paths",
            &Figure::Paths(
                &traces,
                &Arena::for_reading(Task::TMaze, &inputs.config.reading.arena),
            ),
            runs,
            &synapses,
        )?;
        let memristive: Vec<Trace<'_>> = traces
            .iter()
            .filter(|t| t.synapse != SynapseType::Constant)
            .map(|t| Trace {
                synapse: t.synapse,
                steps: t.steps,
            })
            .collect();
        draw_both(
            &figures_dir,
            "fig10_tmaze_weights",
            &Figure::Weights(&memristive),
            runs,
            &synapses,
        )?;
        for r in &replayed {
            write_atomic(
                &figures_dir.join(format!("best_tmaze_{}.json", r.run.synapse)),
                (r.genome_json.clone() + "\n").as_bytes(),
            )?;
        }
    }
    let routes = if tasks.contains(&Task::TMaze) {
        tmaze_routes(dir, &inputs, &synapses)?
    } else {
        Vec::new()
    };
    let gen0 = if tasks.contains(&Task::Phototaxis) {
        phototaxis_gen0(&inputs, &synapses)?
    } else {
        Vec::new()
    };
    let analyses = text::Analyses {
        replayed: &replayed,
        run0: &run0,
        routes: &routes,
        gen0: &gen0,
    };
    let report = text::report_markdown(&inputs, &tasks, &synapses, &analyses);
    write_atomic(&out.join(REPORT), report.as_bytes())?;
    write_atomic(
        &out.join(RUNS_CSV),
        evolver_report::runs_csv(runs).as_bytes(),
    )?;
    write_atomic(
        &out.join(CURVES_CSV),
        evolver_report::curves_csv(runs, &tasks, &synapses).as_bytes(),
    )?;
    let summary = text::summary_json(&inputs, &synapses, &analyses);
    write_atomic(
        &out.join(SUMMARY),
        (serde_json::to_string_pretty(&summary)? + "\n").as_bytes(),
    )?;
    if out != *dir {
        for f in [MANIFEST, SESSIONS] {
            if dir.join(f).exists() {
                fs::copy(dir.join(f), out.join(f))?;
            }
        }
    }
    eprintln!(
        "report: {} of {} runs; wrote {}",
        runs.len(),
        inputs.planned,
        out.join(REPORT).display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::session_wall_seconds;

    /// Old sessions (no start logged) add up; sessions that logged their start count as the
    /// union of their intervals, so processes running side by side are not counted twice.
    #[test]
    fn session_wall_time_is_the_union_of_concurrent_sessions() {
        let old = "{\"session\":\"a\",\"wall_seconds\":10.0}\n\
                   {\"session\":\"a\",\"wall_seconds\":20.0}\n\
                   {\"wall_seconds\":5.0}\n";
        assert_eq!(session_wall_seconds(old), 25.0);
        // [100, 130] and [110, 150] overlap: 50 s; [200, 210]: 10 s more.
        let new = "{\"session\":\"x\",\"started_unix\":100.0,\"wall_seconds\":30.0}\n\
                   {\"session\":\"y\",\"started_unix\":110.0,\"wall_seconds\":40.0}\n\
                   {\"session\":\"z\",\"started_unix\":200.0,\"wall_seconds\":10.0}\n";
        assert_eq!(session_wall_seconds(new), 60.0);
        assert_eq!(session_wall_seconds(&format!("{old}{new}")), 85.0);
    }
}
