//! `evolver_node report DIR [--out OUT]`: reads a replication (complete runs only), writes
//! `REPORT.md` (Tables 1–4 beside the paper's, claim verdicts, the headline), `runs.csv`,
//! `curves.csv`, `summary.json` and `figures/` (Figures 5–10 as PNG and SVG). Figures 9 and
//! 10 re-run the best T-maze controllers in process with an `VecObserver`; the phase-2 route
//! table re-runs every T-maze repeat's final best controller with a `RouteRecorder`, the
//! generation-0 table re-creates the first phototaxis repeats' random networks, and every
//! final best is re-evaluated on fresh trial seeds (`reruns::reevaluate_best`). The
//! Kaplan–Meier figures (`figures/km_<task>`) are drawn from the runs.

mod load;

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use evolver::reading::Reading;
use evolver_report::figures::{self, DrawResult, Trace};
use evolver_report::RunData;
use plotters::prelude::*;
use snn_arena::reading::ArenaReading;
use snn_arena::Task;
use snn_network::genome::SynapseType;

use super::files::{load_genome, write_atomic};
use evolver::run_folder::{
    StudyFolder, CURVES_CSV, FIGURES, MANIFEST, REPORT, RUNS_CSV, SESSIONS, SUMMARY,
};

use evolver_report::text::{self};

use evolver_report::censored::cell_solving;
use evolver_report::reruns::{
    phototaxis_gen0, reevaluate_best, replay_best, tmaze_routes, BestGenome,
};
use evolver_report::survival::KaplanMeier;
pub use load::load;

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

/// A figure to draw, on whichever backend.
enum Figure<'a> {
    Generations {
        title: String,
        task: Task,
        rates: bool,
    },
    /// The paths, in the T-maze of the replication's (arena) reading.
    Paths(&'a [Trace<'a>], &'a ArenaReading),
    Weights(&'a [Trace<'a>]),
    /// Kaplan–Meier curves of generations to solve on one task.
    Survival(Task, &'a [(SynapseType, KaplanMeier)]),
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
            Figure::Paths(t, reading) => figures::draw_paths(
                root,
                "Figure 9: best T-maze controller of each type, run 0",
                t,
                reading,
            ),
            Figure::Weights(t) => figures::draw_weights(
                root,
                "Figure 10: best T-maze memristive controllers, first 900 robot steps of run 0",
                t,
            ),
            Figure::Survival(task, curves) => figures::draw_survival(
                root,
                &format!(
                    "Generations to solve, {task}: Kaplan–Meier curves (every run; + censored)"
                ),
                curves,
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
        Figure::Survival(..) => (1000, 620),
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
    let mut inputs = load(dir)?;
    if let Some(asked) = &args.reading {
        asked.check_same(
            &inputs.config.reading,
            &format!("the replication in {}", dir.display()),
        )?;
    }
    let synapses = inputs.config.synapses.clone();
    let study = StudyFolder::new(dir);
    let sites = inputs.config.reading.network.sites;
    let best_genome: &BestGenome<'_> =
        &|run| Ok(load_genome(&study.run(&run.name()).best_genome(), sites)?);
    let tasks = inputs.config.parsed_tasks()?;
    let figures_dir = out.join(FIGURES);
    fs::create_dir_all(&figures_dir)
        .with_context(|| format!("cannot create {}", figures_dir.display()))?;
    let reevaluations = reevaluate_best(best_genome, &inputs)?;
    for (run, r) in inputs.runs.iter_mut().zip(reevaluations) {
        run.reevaluated = Some(r);
    }
    let runs = &inputs.runs;
    for &task in &tasks {
        let curves: Vec<(SynapseType, KaplanMeier)> = synapses
            .iter()
            .map(|&s| (s, cell_solving(runs, task, s).curve))
            .collect();
        draw_both(
            &figures_dir,
            &text::survival_figure_stem(task),
            &Figure::Survival(task, &curves),
            runs,
            &synapses,
        )?;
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
        replay_best(&best_genome, &inputs, &synapses)?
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
            &Figure::Paths(&traces, &inputs.config.reading.arena),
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
        tmaze_routes(&best_genome, &inputs, &synapses)?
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
        evolver_report::runs_csv::of_runs(runs).as_bytes(),
    )?;
    write_atomic(
        &out.join(CURVES_CSV),
        evolver_report::curves_csv(runs, &tasks, &synapses).as_bytes(),
    )?;
    let summary = text::summary_json(&inputs, &tasks, &synapses, &analyses);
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
