//! What the report's text is made from: the study ([`Inputs`]) and what the report re-ran
//! to explain its results ([`Analyses`]).

use evolver::evaluation::Evaluation;
use evolver::observer::{ObservedStep, VecObserver};
use evolver::replicate::ReplicationConfig;
use snn_network::genome::SynapseType;

use crate::gen0::Gen0Sample;
use crate::routes::RouteCounts;
use crate::RunData;

/// A best T-maze controller re-run for Figures 9 and 10.
pub struct Replayed {
    /// Its run.
    pub run: RunData,
    /// The evaluation the re-run gave (equal to the GA's).
    pub evaluation: Evaluation,
    /// Everything recorded.
    pub recorder: VecObserver,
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

/// Per synapse type, the phase-2 routes of the final best T-maze controllers.
pub type Routes = [(SynapseType, RouteCounts)];

/// What the report re-ran to explain its results.
pub struct Analyses<'a> {
    /// The best T-maze controller of each type (Figures 9 and 10).
    pub replayed: &'a [Replayed],
    /// Their run 0 steps.
    pub run0: &'a [Vec<ObservedStep>],
    /// Phase-2 routes of every T-maze repeat's final best controller.
    pub routes: &'a Routes,
    /// The re-created generation 0 of the first phototaxis repeats.
    pub gen0: &'a [(SynapseType, Gen0Sample)],
}
