//! Part 1 of the study bench: whole evaluations (every run of §6/§7, sensors, physics,
//! network, task rules) of each cell's subjects, the reference kernel and the candidate
//! alternately, in robot steps per CPU second of this thread.

use std::hint::black_box;

use evolver::evaluation::Evaluation;

use crate::clock::{timed, Tally};
use crate::kernel::Kernel;
use crate::subjects::Cell;

/// One cell's figures.
#[derive(Debug, Clone)]
pub struct CellTrials {
    /// `<task>/<synapse>`.
    pub cell: String,
    /// Genomes evaluated in a pass.
    pub genomes: usize,
    /// Reference and candidate; `units` = robot steps of one pass.
    pub tally: Tally,
}

/// One pass over `cell`'s subjects: their evaluations.
fn pass(kernel: Kernel, cell: &Cell) -> Vec<Evaluation> {
    kernel.evaluate_all(&cell.subjects)
}

/// Checks a pass: a best evaluates to the fitness its run recorded, and the candidate's
/// evaluations are the reference's.
fn check(cell: &Cell, reference: &[Evaluation], candidate: &[Evaluation]) {
    for ((s, r), c) in cell.subjects.iter().zip(reference).zip(candidate) {
        if let Some(fitness) = s.recorded_fitness {
            assert_eq!(
                r.fitness, fitness,
                "{}: not the fitness its run recorded",
                s.label
            );
        }
        assert_eq!(r, c, "{}: the candidate's evaluation differs", s.label);
    }
}

/// `rounds` rounds over every cell: the reference's pass and the candidate's, their order
/// swapped every round (so a drift of the host's speed within a round falls on both).
pub fn measure(cells: &[Cell], candidate: Kernel, rounds: u32) -> Vec<CellTrials> {
    let mut out: Vec<CellTrials> = cells
        .iter()
        .map(|c| CellTrials {
            cell: c.name(),
            genomes: c.subjects.len(),
            tally: Tally::default(),
        })
        .collect();
    for round in 0..rounds {
        for (cell, figures) in cells.iter().zip(&mut out) {
            let run = |k| timed(|| black_box(pass(k, cell)));
            let ((reference, r_ns), (cand, c_ns)) = match round % 2 {
                0 => {
                    let r = run(Kernel::Today);
                    (r, run(candidate))
                }
                _ => {
                    let c = run(candidate);
                    (run(Kernel::Today), c)
                }
            };
            check(cell, &reference, &cand);
            figures.tally.units = reference.iter().map(Evaluation::steps).sum();
            figures.tally.add(1, r_ns, c_ns);
        }
    }
    out
}
