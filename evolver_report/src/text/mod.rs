//! The text of REPORT.md and summary.json (the prose around the tables and analyses).

mod gen0;
mod inputs;
mod percent;
mod routes;
mod solving;

use crate::reevaluation::REEVALUATIONS;
use crate::tables::{num, test, MIN_SOLVED};
use crate::{claim_verdicts, counts, render_table, tables_json, values, Metric, Sample};
use snn_arena::Task;
use snn_network::genome::SynapseType;

pub use inputs::{Analyses, Inputs, Replayed, Routes};

use gen0::{gen0_json, gen0_section, phototaxis_difference};
use routes::{routes_json, routes_section, tmaze_difference};
pub use solving::figure_stem as survival_figure_stem;
use solving::{headline_every_run, solving_json, solving_section, t_test_text};

/// The command that makes (or resumes) this replication.
pub fn command(inputs: &Inputs) -> String {
    let c = &inputs.config;
    let synapses: Vec<&str> = c.synapses.iter().map(|s| s.as_str()).collect();
    let reading = if c.reading.is_spec() {
        String::new()
    } else {
        format!(" --reading {}", c.reading)
    };
    format!(
        "evolver_node replicate --tasks {} --synapses {} --repeats {} --population {} --phototaxis-generations {} --tmaze-generations {} --node-rule {} --seed {}{reading} --out DIR",
        c.tasks.join(","),
        synapses.join(","),
        c.repeats,
        c.population,
        c.phototaxis_generations,
        c.tmaze_generations,
        c.node_rule.as_str(),
        c.seed
    )
}

fn headline(inputs: &Inputs, tasks: &[Task], synapses: &[SynapseType]) -> String {
    let runs = &inputs.runs;
    let mut out = String::new();
    let paper = |t: Task| {
        if t == Task::Phototaxis {
            "0.26 vs 14.7 vs 77.6"
        } else {
            "12.47 vs 47.93 vs 27.73"
        }
    };
    for &task in tasks {
        let mut parts = Vec::new();
        for &s in synapses {
            let (n, never) = counts(runs, task, s);
            let sample = Sample::of(&values(runs, task, s, Metric::GensToSolve));
            let mean = if sample.n == 0 {
                "—".into()
            } else {
                num(sample.mean)
            };
            parts.push(format!("{s} {mean} (solved in {}/{n})", n - never));
        }
        out.push_str(&format!(
            "- **{task}**: generations to solve {} — paper {}.",
            parts.join(", "),
            paper(task)
        ));
        let mut tests = Vec::new();
        let mut faster_than_all = true;
        for other in [SynapseType::Bipolar, SynapseType::Constant] {
            if !synapses.contains(&other) || !synapses.contains(&SynapseType::Unipolar) {
                continue;
            }
            let t = test(
                runs,
                task,
                Metric::GensToSolve,
                SynapseType::Unipolar,
                other,
            );
            faster_than_all &= t.is_some_and(|t| t.t < 0.0 && t.significant(0.05));
            tests.push(format!(
                "unipolar vs {other}: {}",
                t_test_text(runs, task, SynapseType::Unipolar, other)
            ));
        }
        let answer = if faster_than_all { "**Yes**" } else { "**No**" };
        out.push_str(&format!(
            " Does unipolar solve in significantly fewer generations than both others? {answer} ({}).{}\n",
            tests.join("; "),
            headline_every_run(runs, task, synapses)
        ));
    }
    out
}

/// The caption under Tables 1 and 3.
fn controller_caption() -> String {
    format!(
        "\nMean (sd) over repeats of the final population's figures. Markers: the value is significantly (two-tailed Student t-test, p < 0.05) better than ° unipolar, † bipolar, \\* constant (fitness by the task's direction, generations fewer; for nodes and connectivity, which the paper leaves unmarked, \"higher\"). Gens. to solve: over the repeats that solved; [never] counts those that did not; no t-test, so no marker, where fewer than {MIN_SOLVED} repeats solved on a side (\"Generations to solve with every run counted\" below counts them all). Best fit, re-evaluated: each repeat's final best controller evaluated again, as the GA evaluates, on {REEVALUATIONS} sets of fresh trial seeds the GA never used (`trial_seed(run seed, 2⁶³ + k, r)`), its mean over them, then mean (sd) over repeats; [solved] counts the fresh evaluations that solved. The recorded best is the top of many noisy evaluations, each made once, so it is biased upwards; the paper reports only that one.\n\n"
    )
}

/// REPORT.md.
pub fn report_markdown(
    inputs: &Inputs,
    tasks: &[Task],
    synapses: &[SynapseType],
    analyses: &Analyses<'_>,
) -> String {
    let &Analyses {
        replayed,
        run0,
        routes,
        gen0,
    } = analyses;
    let runs = &inputs.runs;
    let c = &inputs.config;
    let mut md = String::from(
        "# Replication report: \"Evolving Unipolar Memristor Spiking Neural Networks\"\n\n",
    );
    md.push_str(
        "Written by `evolver_node report DIR` from the runs of `evolver_node replicate`.\n\n",
    );
    md.push_str(&format!("- Command: `{}`\n", command(inputs)));
    if !c.reading.is_spec() {
        md.push_str(&format!(
            "- Reading: `{}` (docs/model-notes/readings.md; every re-run below is under it too).\n",
            c.reading
        ));
    }
    let paper_size = c.repeats == 30
        && c.population == 100
        && c.phototaxis_generations == 1000
        && c.tmaze_generations == 500;
    md.push_str(&format!(
        "- Size: {} of {} planned runs complete{}; repeats {}, population {}, generations {} (phototaxis) / {} (T-maze), node rule {}, seed {}.{}\n",
        runs.len(),
        inputs.planned,
        if runs.len() < inputs.planned { " (**partial**: tables and figures use the complete runs only; n per row below)" } else { "" },
        c.repeats,
        c.population,
        c.phototaxis_generations,
        c.tmaze_generations,
        c.node_rule.as_str(),
        c.seed,
        if paper_size { " This is the paper's size (§9)." } else { " **Smaller than the paper's study** (30 repeats, population 100, 1000 / 500 generations)." }
    ));
    let rate = |steps: u64, secs: f64| {
        if secs > 0.0 {
            format!("{:.0}", steps as f64 / secs)
        } else {
            "—".into()
        }
    };
    if inputs.wall_seconds <= 0.0 {
        md.push_str(&format!(
            "- Wall time: not logged (no `replicate` session has logged a finished run). Robot steps of the complete runs: {}; {} steps/s per run-thread.\n\n",
            inputs.robot_steps,
            rate(inputs.robot_steps, inputs.run_seconds)
        ));
    } else {
        md.push_str(&format!(
        "- Wall time (all finished `replicate` sessions): {:.0} s ({:.1} min). Robot steps of the complete runs: {}; {} steps/s over the replication's wall time, {} steps/s per run-thread.\n\n",
        inputs.wall_seconds,
        inputs.wall_seconds / 60.0,
        inputs.robot_steps,
        rate(inputs.robot_steps, inputs.wall_seconds),
        rate(inputs.robot_steps, inputs.run_seconds)
    ));
    }
    md.push_str("## Headline\n\n");
    md.push_str(&headline(inputs, tasks, synapses));
    md.push('\n');
    md.push_str("Where this replication differs from the paper, the MODEL.md decision most likely responsible:\n\n");
    let solved_share = |task: Task| {
        let (n, never) = synapses
            .iter()
            .map(|&s| counts(runs, task, s))
            .fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        let gens: Vec<f64> = synapses
            .iter()
            .flat_map(|&s| values(runs, task, s, Metric::GensToSolve))
            .collect();
        let at_zero = gens.iter().filter(|&&g| g == 0.0).count();
        (n, n - never, Sample::of(&gens).mean, at_zero)
    };
    let (n, solved, mean, at_zero) = solved_share(Task::Phototaxis);
    if tasks.contains(&Task::Phototaxis) && n > 0 && 2 * at_zero >= n {
        md.push_str(&phototaxis_difference(at_zero, n, c.population, gen0));
    } else if tasks.contains(&Task::Phototaxis) {
        md.push_str(&format!(
            "- Phototaxis: {solved}/{n} repeats solved, mean {} generations over those.\n",
            num(mean)
        ));
    }
    let (n, solved, _, _) = solved_share(Task::TMaze);
    if tasks.contains(&Task::TMaze) && solved < n {
        md.push_str(&tmaze_difference(solved, n, routes));
    }
    md.push('\n');
    let verdicts = claim_verdicts(runs, synapses);
    let titles = [
        "Table 1: phototaxis controllers",
        "Table 2: phototaxis mutation rates",
        "Table 3: T-maze controllers",
        "Table 4: T-maze mutation rates",
    ];
    for table in 1..=4u8 {
        let task = if table <= 2 {
            Task::Phototaxis
        } else {
            Task::TMaze
        };
        if !tasks.contains(&task) {
            continue;
        }
        md.push_str(&format!("## {}\n\n", titles[table as usize - 1]));
        md.push_str(&render_table(table, runs, synapses));
        md.push_str(&if table % 2 == 1 {
            controller_caption()
        } else {
            "\nMean (sd) over repeats of the final population's mean rates; markers: significantly higher (p < 0.05) than ° unipolar, † bipolar, \\* constant. μ only acts in constant networks (NA for memristive ones, as in the paper).\n\n".to_owned()
        });
        let mine: Vec<_> = verdicts.iter().filter(|v| v.claim.table == table).collect();
        let held = mine.iter().filter(|v| v.holds == Some(true)).count();
        md.push_str(&format!(
            "**The paper's claims on this table: {held} of {} hold here.**\n\n",
            mine.len()
        ));
        for v in mine {
            md.push_str(&format!("- {}\n", v.text));
        }
        md.push('\n');
    }
    md.push_str(&solving_section(runs, tasks, synapses));
    if !gen0.is_empty() {
        md.push_str(&gen0_section(gen0));
    }
    if !routes.is_empty() {
        md.push_str(&routes_section(routes));
    }
    md.push_str("## Figures\n\n");
    for &task in tasks {
        let (a, b) = if task == Task::Phototaxis {
            (5, 6)
        } else {
            (7, 8)
        };
        md.push_str(&format!("![Figure {a}](figures/fig{a}_{task}.png)\n\n![Figure {b}](figures/fig{b}_{task}.png)\n\n"));
    }
    if !replayed.is_empty() {
        md.push_str("### Figures 9 and 10: the best T-maze controllers, re-run in process\n\n");
        md.push_str("The final best controller of the best repeat of each type, re-run with its own trial seeds (the re-run reproduced the GA's fitness exactly). Figure 9 shows run 0: phase 1 (to R1) and, after the switch, phase 2 (to R2). Figure 10 shows the first 900 robot steps of the same run (the vertical line marks the switch to phase 2).\n\n");
        md.push_str("| type | repeat | fitness | runs reaching R1 | runs reaching R2 | run 0 steps (phase 1 + 2) | mean weight, first 900 steps | weight changes, first 900 steps |\n|---|---|---|---|---|---|---|---|\n");
        for (r, steps) in replayed.iter().zip(run0) {
            let shown = &steps[..steps.len().min(900)];
            let w =
                shown.iter().map(|s| s.report.mean_weight).sum::<f64>() / shown.len().max(1) as f64;
            let changes: u64 = shown
                .iter()
                .map(|s| u64::from(s.report.weight_changes))
                .sum();
            let e = &r.evaluation;
            let r0 = &e.runs[0];
            md.push_str(&format!(
                "| {} | {} | {} | {}/{} | {}/{} | {} + {} | {:.3} | {} |\n",
                r.run.synapse,
                r.run.repeat,
                num(e.fitness),
                e.runs.iter().filter(|x| x.reached_r1).count(),
                e.runs.len(),
                e.runs.iter().filter(|x| x.reached_goal).count(),
                e.runs.len(),
                r0.steps_phase1,
                r0.steps_phase2,
                w,
                changes
            ));
        }
        md.push_str("\nThe paper (Figure 10): mean weight 0.629 unipolar, 0.528 bipolar; 67968 / 75478 total weight changes in 900 steps.\n\n");
        md.push_str("![Figure 9](figures/fig9_tmaze_paths.png)\n\n![Figure 10](figures/fig10_tmaze_weights.png)\n");
    }
    md
}

/// summary.json: sizes, timing, tables with the paper's values, claim verdicts.
pub fn summary_json(
    inputs: &Inputs,
    tasks: &[Task],
    synapses: &[SynapseType],
    analyses: &Analyses<'_>,
) -> serde_json::Value {
    let replayed = analyses.replayed;
    let verdicts: Vec<serde_json::Value> = claim_verdicts(&inputs.runs, synapses)
        .into_iter()
        .map(|v| {
            serde_json::json!({
                "table": v.claim.table, "metric": v.claim.metric.label(), "a": v.claim.a, "b": v.claim.b,
                "relation": format!("{:?}", v.claim.relation), "holds": v.holds,
                "t": v.test.map(|t| t.t), "df": v.test.map(|t| t.df), "p": v.test.map(|t| t.p_value),
                "n": [v.n.0, v.n.1], "too_few": v.too_few(),
                "log_rank_p": v.every_run.and_then(|c| c.log_rank).map(|t| t.p_value),
                "fisher_p": v.every_run.map(|c| c.fisher_p),
                "text": v.text,
            })
        })
        .collect();
    serde_json::json!({
        "config": inputs.config,
        "command": command(inputs),
        "runs_complete": inputs.runs.len(),
        "runs_planned": inputs.planned,
        "wall_seconds": inputs.wall_seconds,
        "robot_steps": inputs.robot_steps,
        "run_seconds": inputs.run_seconds,
        "tables": tables_json(&inputs.runs, synapses),
        "gens_to_solve_every_run": solving_json(&inputs.runs, tasks, synapses),
        "claims": verdicts,
        "tmaze_routes": routes_json(analyses.routes),
        "phototaxis_gen0": gen0_json(analyses.gen0),
        "best_tmaze": replayed.iter().map(|r| serde_json::json!({
            "synapse": r.run.synapse, "repeat": r.run.repeat, "seed": r.run.seed, "id": r.run.best_id,
            "fitness": r.evaluation.fitness, "runs": r.evaluation.runs,
        })).collect::<Vec<_>>(),
    })
}
