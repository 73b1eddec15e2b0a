//! The T-maze's runs under the `retests` and `tmaze-fitness` readings (MODEL.md §7,
//! docs/model-notes/readings.md): which phases each run of an evaluation takes, and how the
//! runs become the controller's fitness and "solved". [`crate::evaluation::Course`] asks
//! [`next_phases`] for its schedule and [`crate::evaluation::combine_runs`] asks [`combine`].
//!
//! - Whole runs (`retests=fresh`, `kept-state`): run 0, and if it reached R1 five retests
//!   (runs 1..=5), each a whole run (phase 1, then phase 2 after R1).
//! - `retests=per-phase`: run 0 takes phase 1 only; if it reached R1, runs 1..=5 retest
//!   phase 1, run 6 takes phase 2, and if run 6 reached R2, runs 7..=11 retest phase 2.
//!
//! The fitness is §7's st₁ + st₂ with each phase's term taken over the runs of that phase:
//! a whole run's fitness is its own (8000, 4000 + st₁ or st₁ + st₂); under `per-phase` a
//! phase-1 run's term is its fitness − 4000 (st₁, or 4000 without R1), a phase-2 run's its
//! fitness (st₂, or 4000 without R2), and the controller's fitness is the phase-1 terms'
//! aggregate + the phase-2 terms' aggregate (4000 when no phase-2 run was made).

use snn_arena::task::{tmaze_fitness, TMAZE_PHASE_STEPS};

use super::{RunPhases, TMAZE_RETESTS};
use crate::observer::RunResult;
use crate::reading::{EvaluationReading, RetestState, SolvedRule, TMazeFitness};

/// Under `retests=per-phase`: the index of the first phase-2 run (after run 0 and its five
/// phase-1 retests).
pub const FIRST_PHASE2_RUN: usize = 1 + TMAZE_RETESTS as usize;

/// Under `retests=per-phase`: runs in a complete evaluation (6 of each phase).
pub const PER_PHASE_RUNS: usize = 2 * FIRST_PHASE2_RUN;

/// The phases of the next T-maze run after `runs`, or `None` when the evaluation is
/// complete (see the module docs).
pub fn next_phases(retests: RetestState, runs: &[RunResult]) -> Option<RunPhases> {
    let made = runs.len();
    let r1 = runs.first().is_some_and(|r| r.reached_r1);
    match retests {
        RetestState::Fresh | RetestState::KeptState => {
            (made == 0 || (r1 && made <= TMAZE_RETESTS as usize)).then_some(RunPhases::Whole)
        }
        RetestState::PerPhase => match made {
            0 => Some(RunPhases::Phase1Only),
            _ if !r1 => None,
            1..FIRST_PHASE2_RUN => Some(RunPhases::Phase1Only),
            FIRST_PHASE2_RUN => Some(RunPhases::Phase2Only),
            _ if made < PER_PHASE_RUNS && runs[FIRST_PHASE2_RUN].reached_goal => {
                Some(RunPhases::Phase2Only)
            }
            _ => None,
        },
    }
}

/// The T-maze controller's fitness and "solved" from its runs (in order, at least one),
/// under `rules` (the module docs; each value's definition: readings.md, `tmaze-fitness`
/// and `solved`).
pub fn combine(runs: &[RunResult], rules: &EvaluationReading) -> (f64, bool) {
    let per_phase = rules.retests == RetestState::PerPhase;
    let split = match per_phase {
        true => FIRST_PHASE2_RUN.min(runs.len()),
        false => runs.len(),
    };
    let (seek_r1, phase2) = runs.split_at(split);
    let offset = match per_phase {
        true => TMAZE_PHASE_STEPS as f64,
        false => 0.0,
    };
    let phase1_terms: Vec<f64> = seek_r1.iter().map(|r| r.fitness - offset).collect();
    let phase2_terms: Vec<f64> = phase2.iter().map(|r| r.fitness).collect();
    let gate_failed = !seek_r1.iter().all(|r| r.reached_r1);
    // Run 0 is always made, so the phase-1 terms are never empty.
    let how: fn(&[f64]) -> f64 = match rules.tmaze_fitness {
        TMazeFitness::Mean | TMazeFitness::Gate => mean,
        TMazeFitness::Run0 => first,
        TMazeFitness::Worst => largest,
    };
    let fitness = match rules.tmaze_fitness == TMazeFitness::Gate && gate_failed {
        true => tmaze_fitness(None, None),
        false => how(&phase1_terms) + phase2_part(per_phase, &phase2_terms, how),
    };
    let solved = match (per_phase, rules.solved) {
        (false, SolvedRule::FirstRun) => runs[0].reached_goal,
        (false, SolvedRule::AllRuns) => {
            runs.len() == 1 + TMAZE_RETESTS as usize && runs.iter().all(|r| r.reached_goal)
        }
        (true, SolvedRule::FirstRun) => phase2.first().is_some_and(|r| r.reached_goal),
        (true, SolvedRule::AllRuns) => {
            runs.len() == PER_PHASE_RUNS && !gate_failed && phase2.iter().all(|r| r.reached_goal)
        }
    };
    (fitness, solved)
}

/// The phase-2 part of a per-phase fitness: `how` of its runs' terms, or 4000 (§7's
/// maximum for R2) when phase 2 was not run; whole runs hold their phase 2 in their own
/// fitness (0 here).
fn phase2_part(per_phase: bool, terms: &[f64], how: fn(&[f64]) -> f64) -> f64 {
    match (per_phase, terms.is_empty()) {
        (false, _) => 0.0,
        (true, true) => TMAZE_PHASE_STEPS as f64,
        (true, false) => how(terms),
    }
}

/// The mean, summed in run order from 0.0 (MODEL.md's, bit for bit).
fn mean(terms: &[f64]) -> f64 {
    terms.iter().sum::<f64>() / terms.len() as f64
}

/// The first term.
fn first(terms: &[f64]) -> f64 {
    terms[0]
}

/// The largest term (the worst: lower is better in the T-maze).
fn largest(terms: &[f64]) -> f64 {
    terms.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}
