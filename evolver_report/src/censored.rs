//! Generations to solve of two synapse types compared with every run, beside the paper's
//! t-test on the solved runs: the log-rank test of their Kaplan–Meier curves (runs that never
//! solved censored at their last generation, [`crate::survival`]) and Fisher's exact test on
//! how many solved ([`crate::fisher`]).

use snn_arena::Task;
use snn_network::genome::SynapseType;

use crate::fisher::fisher_exact;
use crate::survival::{log_rank, KaplanMeier, LogRank, Median, Observation};
use crate::{observations, RunData};

/// One cell's generations to solve with every run counted.
#[derive(Debug, Clone, PartialEq)]
pub struct CellSolving {
    /// Runs.
    pub runs: usize,
    /// Runs that solved.
    pub solved: usize,
    /// The Kaplan–Meier estimate.
    pub curve: KaplanMeier,
    /// Its median with the 95 % interval.
    pub median: Median,
}

/// The cell (task, synapse).
pub fn cell_solving(runs: &[RunData], task: Task, synapse: SynapseType) -> CellSolving {
    let curve = KaplanMeier::estimate(&observations(runs, task, synapse));
    CellSolving {
        runs: curve.n,
        solved: curve.solved(),
        median: curve.median(),
        curve,
    }
}

/// Two types' generations to solve compared with every run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveComparison {
    /// Runs of the first type that solved, and its runs.
    pub a: (usize, usize),
    /// The same of the second type.
    pub b: (usize, usize),
    /// The log-rank test of the first against the second (`None`: no run of either solved).
    pub log_rank: Option<LogRank>,
    /// Fisher's exact test (two-sided) on solved against not solved.
    pub fisher_p: f64,
}

impl SolveComparison {
    /// Whether the first type solves significantly sooner than the second by the log-rank
    /// test at `alpha`.
    pub fn first_sooner(&self, alpha: f64) -> bool {
        self.log_rank
            .is_some_and(|t| t.p_value < alpha && t.first_sooner())
    }
}

/// Types `a` and `b` on `task`.
pub fn compare_solving(
    runs: &[RunData],
    task: Task,
    a: SynapseType,
    b: SynapseType,
) -> SolveComparison {
    compare_observations(&observations(runs, task, a), &observations(runs, task, b))
}

/// Two samples of generations to solve (`a` first), each run solved or censored.
pub fn compare_observations(a: &[Observation], b: &[Observation]) -> SolveComparison {
    let solved = |o: &[Observation]| o.iter().filter(|x| x.solved).count();
    let (sa, sb) = (solved(a), solved(b));
    let table = [
        [sa as u64, (a.len() - sa) as u64],
        [sb as u64, (b.len() - sb) as u64],
    ];
    SolveComparison {
        a: (sa, a.len()),
        b: (sb, b.len()),
        log_rank: log_rank(a, b),
        fisher_p: fisher_exact(table),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::run;

    /// 12 unipolar runs solved at generation 0 against 12 bipolar ones of which 2 solved at
    /// generation 1 and 10 never did (censored at generation 1, the runs' last): the censored tests see
    /// what a mean over 12 and 2 solved runs cannot test. Fisher on 12/12 against 2/12: the only
    /// tables at most as likely as the observed one are it and its mirror,
    /// p = 2 · C(12,12) C(12,2) / C(24,14) = 2 · 66 / 1961256.
    #[test]
    fn every_run_counts() {
        let mut runs = Vec::new();
        for k in 0..12 {
            runs.push(run(Task::TMaze, SynapseType::Unipolar, k, Some(0), 3000.0));
            let solved = (k < 2).then_some(1);
            runs.push(run(Task::TMaze, SynapseType::Bipolar, k, solved, 3000.0));
        }
        let c = compare_solving(
            &runs,
            Task::TMaze,
            SynapseType::Unipolar,
            SynapseType::Bipolar,
        );
        assert_eq!((c.a, c.b), ((12, 12), (2, 12)));
        assert!(
            (c.fisher_p - 2.0 * 66.0 / 1_961_256.0).abs() < 1e-15,
            "{c:?}"
        );
        assert!(c.first_sooner(0.05), "{c:?}");
        let cell = cell_solving(&runs, Task::TMaze, SynapseType::Bipolar);
        assert_eq!((cell.runs, cell.solved), (12, 2));
        // Censored at generation 1 (the test runs' last): S stays at 10/12 and no median.
        assert_eq!(cell.median.estimate, None);
        assert_eq!(cell.curve.survival_at(1), 10.0 / 12.0);
    }
}
