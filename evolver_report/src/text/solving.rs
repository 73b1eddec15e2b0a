//! REPORT.md's section on generations to solve with every run counted (Kaplan–Meier, the
//! log-rank test, Fisher's exact test), the headline's sentence on them, and their JSON.

use snn_arena::Task;
use snn_network::genome::SynapseType;

use crate::censored::{cell_solving, compare_solving, SolveComparison};
use crate::survival::Median;
use crate::tables::{cannot_be_tested, pval, test, too_few, ALPHA, MIN_SOLVED};
use crate::{values, Metric, RunData};

/// The figure file of `task`'s Kaplan–Meier curves (under `figures/`, without extension).
pub fn figure_stem(task: Task) -> String {
    format!("km_{task}")
}

fn generation(g: Option<u64>) -> String {
    g.map_or("not reached".into(), |g| g.to_string())
}

fn median_text(m: &Median) -> String {
    format!(
        "{} ({} – {})",
        generation(m.estimate),
        generation(m.lower),
        generation(m.upper)
    )
}

/// Every pair of `synapses`, in order.
fn pairs(synapses: &[SynapseType]) -> Vec<(SynapseType, SynapseType)> {
    let mut out = Vec::new();
    for (i, &a) in synapses.iter().enumerate() {
        for &b in &synapses[i + 1..] {
            out.push((a, b));
        }
    }
    out
}

/// The paper's t-test of generations to solve between `a` and `b`, in words.
pub fn t_test_text(runs: &[RunData], task: Task, a: SynapseType, b: SynapseType) -> String {
    let n = |s| values(runs, task, s, Metric::GensToSolve).len();
    let (na, nb) = (n(a), n(b));
    if too_few(Metric::GensToSolve, na, nb) {
        return cannot_be_tested(na, nb);
    }
    match test(runs, task, Metric::GensToSolve, a, b) {
        Some(t) => format!("t({:.0}) = {:.2}, p = {}", t.df, t.t, pval(t.p_value)),
        None => format!("no test possible (n = {na} and {nb}: no variance)"),
    }
}

fn log_rank_text(c: &SolveComparison, a: SynapseType, b: SynapseType) -> String {
    match c.log_rank {
        Some(t) => {
            let sooner = if t.first_sooner() { a } else { b };
            format!(
                "χ² = {:.2}, p = {}, {sooner} sooner",
                t.chi_square,
                pval(t.p_value)
            )
        }
        None => "no solve to test".into(),
    }
}

/// The headline's sentence: does unipolar solve significantly sooner than both others by the
/// log-rank test, with every run counted?
pub fn headline_every_run(runs: &[RunData], task: Task, synapses: &[SynapseType]) -> String {
    let unipolar = SynapseType::Unipolar;
    if !synapses.contains(&unipolar) {
        return String::new();
    }
    let mut sooner_than_all = true;
    let mut parts = Vec::new();
    for other in synapses.iter().copied().filter(|&s| s != unipolar) {
        let c = compare_solving(runs, task, unipolar, other);
        sooner_than_all &= c.first_sooner(ALPHA);
        parts.push(format!(
            "vs {other}: log-rank {}; solved {}/{} vs {}/{}, Fisher's exact p = {}",
            log_rank_text(&c, unipolar, other),
            c.a.0,
            c.a.1,
            c.b.0,
            c.b.1,
            pval(c.fisher_p)
        ));
    }
    let answer = if sooner_than_all { "**Yes**" } else { "**No**" };
    format!(
        " With every run counted (a run never solved censored at its last generation), does it solve significantly sooner than both? {answer} ({}).",
        parts.join("; ")
    )
}

/// The section.
pub fn solving_section(runs: &[RunData], tasks: &[Task], synapses: &[SynapseType]) -> String {
    let mut md = String::from("## Generations to solve with every run counted\n\n");
    md.push_str(&format!(
        "Tables 1 and 3 average generations to solve over the runs that solved, as the paper does, and t-test them (here only where at least {MIN_SOLVED} runs solved on each side). That leaves out the runs that never solved, and so flatters a type that rarely solves. Here every run counts: a run not solved by its last generation is *censored* there (all that is known is that it had not solved by then). The Kaplan–Meier curve estimates the share of runs not yet solved at each generation; the median is the first generation where it is at most 0.5, with a 95 % interval (Greenwood's variance on the log scale; \"not reached\": the curve or the interval's edge never gets to 0.5). The log-rank test compares two types' curves (χ² on 1 degree of freedom), Fisher's exact test (two-sided) their counts of solved runs.\n\n"
    ));
    for &task in tasks {
        md.push_str(&format!(
            "### {task}\n\n![Kaplan–Meier curves, {task}](figures/{}.png)\n\n",
            figure_stem(task)
        ));
        md.push_str("| type | runs | solved | solved at generation 0 | median generation to solve (95 % interval) | not solved by the last generation |\n|---|---|---|---|---|---|\n");
        for &s in synapses {
            let cell = cell_solving(runs, task, s);
            let at_zero = cell
                .curve
                .steps
                .first()
                .filter(|x| x.time == 0)
                .map_or(0, |x| x.solved);
            md.push_str(&format!(
                "| {s} | {} | {} | {at_zero} | {} | {} |\n",
                cell.runs,
                cell.solved,
                median_text(&cell.median),
                cell.runs - cell.solved
            ));
        }
        md.push_str("\n| pair | t-test on the solved runs (Table's) | log-rank, every run | solved runs, Fisher's exact |\n|---|---|---|---|\n");
        for (a, b) in pairs(synapses) {
            let c = compare_solving(runs, task, a, b);
            md.push_str(&format!(
                "| {a} vs {b} | {} | {} | {}/{} vs {}/{}, p = {} |\n",
                t_test_text(runs, task, a, b),
                log_rank_text(&c, a, b),
                c.a.0,
                c.a.1,
                c.b.0,
                c.b.1,
                pval(c.fisher_p)
            ));
        }
        md.push('\n');
    }
    md
}

/// The section's numbers for summary.json.
pub fn solving_json(
    runs: &[RunData],
    tasks: &[Task],
    synapses: &[SynapseType],
) -> serde_json::Value {
    let mut out = serde_json::Map::new();
    for &task in tasks {
        let cells: Vec<serde_json::Value> = synapses
            .iter()
            .map(|&s| {
                let c = cell_solving(runs, task, s);
                serde_json::json!({
                    "synapse": s, "runs": c.runs, "solved": c.solved,
                    "median": c.median.estimate, "median_lower": c.median.lower,
                    "median_upper": c.median.upper,
                })
            })
            .collect();
        let tests: Vec<serde_json::Value> = pairs(synapses)
            .into_iter()
            .map(|(a, b)| {
                let c = compare_solving(runs, task, a, b);
                serde_json::json!({
                    "a": a, "b": b, "solved_a": c.a.0, "runs_a": c.a.1,
                    "solved_b": c.b.0, "runs_b": c.b.1,
                    "log_rank_chi_square": c.log_rank.map(|t| t.chi_square),
                    "log_rank_p": c.log_rank.map(|t| t.p_value),
                    "log_rank_observed_a": c.log_rank.map(|t| t.observed),
                    "log_rank_expected_a": c.log_rank.map(|t| t.expected),
                    "fisher_p": c.fisher_p,
                })
            })
            .collect();
        out.insert(
            task.to_string(),
            serde_json::json!({ "cells": cells, "pairs": tests }),
        );
    }
    serde_json::Value::Object(out)
}
