//! One study as READINGS.md and its sections see it: a replication under one reading, its
//! complete runs and its plan, and what its generation 0 shows against the paper's tables
//! (the screen's shares and distance, [`evolver::screen::paper`]). A module of its own so
//! that the sections (`readings`, `evolvability`) share it without using each other.

use snn_arena::Task;
use snn_network::genome::SynapseType;

use crate::{RunData, Sample};
use evolver::reading::Reading;
use evolver::screen::paper::{share_constraint, wilson, UnipolarValue};
use evolver::screen::{paper_distance, PAPER_GEN0_BEST};

/// One study: a replication under one reading.
#[derive(Debug, Clone, Copy)]
pub struct Study<'a> {
    /// Where it is (shown as its name).
    pub name: &'a str,
    /// Its reading (the manifest's).
    pub reading: &'a Reading,
    /// Its complete runs.
    pub runs: &'a [RunData],
    /// Runs in its plan.
    pub planned: usize,
    /// Its synapse types.
    pub synapses: &'a [SynapseType],
    /// Whether it is smaller than the paper's study (a pilot: shown for generation 0 and
    /// evolvability, left out of the claims).
    pub pilot: bool,
}

impl Study<'_> {
    /// Whether every run of its plan is complete.
    pub fn complete(&self) -> bool {
        self.runs.len() == self.planned
    }

    /// Mean over repeats of generation 0's best fitness, per [`PAPER_GEN0_BEST`] cell
    /// (`None` for a cell without runs).
    pub fn gen0_best(&self) -> Vec<Option<f64>> {
        PAPER_GEN0_BEST
            .iter()
            .map(|&(task, synapse, _)| {
                let v: Vec<f64> = self
                    .runs
                    .iter()
                    .filter(|r| r.task == task && r.synapse == synapse)
                    .filter_map(|r| r.curve.first().map(|g| g.best))
                    .collect();
                (!v.is_empty()).then(|| Sample::of(&v).mean)
            })
            .collect()
    }

    /// Per [`PAPER_GEN0_BEST`] cell, how many of its runs' first populations held a
    /// phototaxis solver (generation 0 solved) or a controller that reached R1 (a T-maze
    /// best below 8000: only a run that reaches R1 scores less), and the runs.
    pub fn gen0_holding(&self) -> Vec<(usize, usize)> {
        PAPER_GEN0_BEST
            .iter()
            .map(|&(task, synapse, _)| {
                let cell: Vec<&RunData> = self
                    .runs
                    .iter()
                    .filter(|r| r.task == task && r.synapse == synapse)
                    .collect();
                let held = cell
                    .iter()
                    .filter(|r| match task {
                        Task::Phototaxis => r.first_solved == Some(0),
                        Task::TMaze => r.curve.first().is_some_and(|g| g.best < 8000.0),
                    })
                    .count();
                (held, cell.len())
            })
            .collect()
    }

    /// How many cells' generation-0 shares meet the paper's constraints (their Wilson
    /// intervals, as the screen scores them), under each unipolar value.
    pub fn gen0_cells_met(&self) -> [usize; 2] {
        let holding = self.gen0_holding();
        UnipolarValue::BOTH.map(|pu| {
            PAPER_GEN0_BEST
                .iter()
                .zip(&holding)
                .filter(|(&(t, s, _), &(k, n))| {
                    n > 0 && share_constraint(t, s, pu).meets(wilson(k, n))
                })
                .count()
        })
    }

    /// [`paper_distance`] of [`Study::gen0_best`], when every cell has runs.
    pub fn gen0_distance(&self) -> Option<f64> {
        let best: Option<Vec<f64>> = self.gen0_best().into_iter().collect();
        best.map(|b| paper_distance(&b))
    }

    /// The fewest runs of any cell (repeats complete everywhere).
    pub fn repeats(&self) -> usize {
        PAPER_GEN0_BEST
            .iter()
            .map(|&(task, synapse, _)| {
                self.runs
                    .iter()
                    .filter(|r| r.task == task && r.synapse == synapse)
                    .count()
            })
            .min()
            .unwrap_or(0)
    }
}
