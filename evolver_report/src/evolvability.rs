//! Evolvability against the paper's tables: per cell, the share of a study's runs solved by
//! the cell's check generation g, with its Wilson 95 % interval, against the least share
//! that Tables 1 and 3's "gens. to solve" allow ([`evolver::screen::evolvability`]).
//!
//! Generations to solve are censored (a run that never solved is only known to take longer
//! than it ran). A run that ran at least g generations is counted whether it solved or not;
//! a run that stopped before g without solving tells nothing about g and is left out (a
//! pilot shorter than g, say), and the count of those is shown.

use std::fmt::Write as _;

use snn_arena::Task;
use snn_network::genome::SynapseType;

use crate::study::Study;
use crate::RunData;
use evolver::screen::evolvability::{solved_by, SolvedBy};
use evolver::screen::paper::{wilson, UnipolarValue};
use evolver::screen::PAPER_GEN0_BEST;

/// One cell of one study, at the cell's check generation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolvedShare {
    /// Runs solved by g.
    pub solved: usize,
    /// Runs that tell (solved by g, or ran to g or past it).
    pub runs: usize,
    /// Runs left out: stopped before g without solving.
    pub left_out: usize,
    /// The paper's check (phototaxis unipolar under Table 1's value; both values give the
    /// same check, see the module doc of [`evolver::screen::evolvability`]).
    pub check: SolvedBy,
}

impl SolvedShare {
    /// The share's Wilson 95 % interval.
    pub fn interval(&self) -> (f64, f64) {
        wilson(self.solved, self.runs)
    }

    /// Whether the interval reaches the paper's least share.
    pub fn meets(&self) -> bool {
        self.runs > 0 && self.check.meets(self.interval())
    }
}

/// The share of the runs of (task, synapse) solved by the cell's check generation;
/// `None` when the study has no run of the cell.
pub fn solved_share(runs: &[RunData], task: Task, synapse: SynapseType) -> Option<SolvedShare> {
    let check = solved_by(task, synapse, UnipolarValue::Table);
    debug_assert_eq!(check, solved_by(task, synapse, UnipolarValue::Text));
    let g = check.generation;
    let cell: Vec<&RunData> = runs
        .iter()
        .filter(|r| r.task == task && r.synapse == synapse)
        .collect();
    if cell.is_empty() {
        return None;
    }
    let solved = cell
        .iter()
        .filter(|r| r.first_solved.is_some_and(|s| s <= g))
        .count();
    let left_out = cell
        .iter()
        .filter(|r| r.first_solved.is_none_or(|s| s > g) && r.final_stats.generation < g)
        .count();
    Some(SolvedShare {
        solved,
        runs: cell.len() - left_out,
        left_out,
        check,
    })
}

/// Of the six cells a study has runs of, how many meet their check: (met, present).
pub fn cells_met(runs: &[RunData]) -> (usize, usize) {
    let shares: Vec<SolvedShare> = PAPER_GEN0_BEST
        .iter()
        .filter_map(|&(t, syn, _)| solved_share(runs, t, syn))
        .collect();
    (shares.iter().filter(|c| c.meets()).count(), shares.len())
}

/// The cell's column name, e.g. `PB ≤ 50`.
fn column(task: Task, synapse: SynapseType) -> String {
    let check = solved_by(task, synapse, UnipolarValue::Table);
    format!(
        "{} ≤ {}",
        evolver::screen::table::cell_letters(task, synapse),
        check.generation
    )
}

/// READINGS.md's section: one row per study, one column per cell.
pub fn section(out: &mut String, studies: &[Study<'_>]) {
    let _ = writeln!(
        out,
        "## Evolvability: runs solved by generation g\n\n\
         Tables 1 and 3 give the mean and SD of generations to solve over 30 runs; since \
         those are integers, they fix the least number of the paper's runs solved by a \
         generation g (docs/model-notes/readings.md, \"The instrument\"). Each cell: runs \
         solved by g / runs that ran to g (a run stopped before g without solving is left \
         out and counted as such), the Wilson 95 % interval, and ✓ where the interval \
         reaches the paper's least share. A pilot (`replicate --repeats 10 \
         --phototaxis-generations 200 --tmaze-generations 100`) is long enough for every \
         cell.\n"
    );
    let mut header = "| study | reading | cells met |".to_owned();
    let mut rule = "|---|---|---|".to_owned();
    let mut paper = "| **paper** (least) | | 6 / 6 |".to_owned();
    for &(task, synapse, _) in PAPER_GEN0_BEST.iter() {
        let _ = write!(header, " {} |", column(task, synapse));
        rule.push_str("---|");
        let c = solved_by(task, synapse, UnipolarValue::Table);
        let _ = write!(paper, " ≥ {}/30 |", c.least);
    }
    let _ = writeln!(out, "{header}\n{rule}\n{paper}");
    for s in studies {
        let shares: Vec<Option<SolvedShare>> = PAPER_GEN0_BEST
            .iter()
            .map(|&(t, syn, _)| solved_share(s.runs, t, syn))
            .collect();
        let (met, present) = cells_met(s.runs);
        let cells: Vec<String> = shares.iter().map(|c| c.map_or("—".into(), cell)).collect();
        let _ = writeln!(
            out,
            "| `{}` | `{}` | {met} / {present} | {} |",
            s.name,
            s.reading,
            cells.join(" | ")
        );
    }
    out.push('\n');
}

fn cell(c: SolvedShare) -> String {
    let (lo, hi) = c.interval();
    let mark = if c.meets() { "✓" } else { "✗" };
    let left = if c.left_out > 0 {
        format!(", {} left out", c.left_out)
    } else {
        String::new()
    };
    format!("{}/{} ({lo:.2}–{hi:.2}){left} {mark}", c.solved, c.runs)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(task: Task, synapse: SynapseType, first_solved: Option<u64>, ran: u64) -> RunData {
        let mut r = crate::tests::run(task, synapse, 0, first_solved, 4000.0);
        r.final_stats.generation = ran;
        r
    }

    /// Censoring: a run that never solved counts against g only if it ran to g.
    #[test]
    fn runs_stopped_before_g_are_left_out_and_the_rest_counted() {
        let (t, s) = (Task::TMaze, SynapseType::Unipolar);
        let runs = vec![
            run(t, s, Some(12), 500),
            run(t, s, Some(50), 500),
            run(t, s, Some(51), 500),
            run(t, s, None, 500),
            run(t, s, None, 30),
            run(t, s, Some(3), 30),
        ];
        let c = solved_share(&runs, t, s).unwrap();
        assert_eq!((c.solved, c.runs, c.left_out), (3, 5, 1));
        assert_eq!(c.check.generation, 50);
        assert_eq!(c.check.least, 28);
        // 3 of 5: the Wilson interval (0.23, 0.88) falls short of 28/30.
        let (lo, hi) = c.interval();
        assert!(
            (lo - 0.231).abs() < 1e-3 && (hi - 0.882).abs() < 1e-3,
            "{lo} {hi}"
        );
        assert!(!c.meets());
        let all: Vec<RunData> = (0..10).map(|_| run(t, s, Some(10), 500)).collect();
        assert!(solved_share(&all, t, s).unwrap().meets());
        assert!(solved_share(&all, Task::Phototaxis, s).is_none());
        // n of n meets a least share of 1 (phototaxis unipolar's 30 of 30 by generation 10).
        let p = Task::Phototaxis;
        let all: Vec<RunData> = (0..30).map(|_| run(p, s, Some(0), 1000)).collect();
        assert!(solved_share(&all, p, s).unwrap().meets());
    }
}
