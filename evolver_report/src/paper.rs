//! The paper's published values of Tables 1–4 (mean, sd and its significance markers), and
//! the claims its text makes about them, to set beside a replication's figures.

use snn_arena::Task;
use snn_network::genome::SynapseType;

use super::Metric;

/// One published cell: mean, standard deviation, and the types it is marked better/higher
/// than. `None` for "NA" (μ of memristive networks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperValue {
    /// Mean over 30 repeats.
    pub mean: f64,
    /// Standard deviation.
    pub sd: f64,
    /// Types this value is marked significantly better (or higher) than.
    pub marks: &'static [SynapseType],
}

const U: SynapseType = SynapseType::Unipolar;
const B: SynapseType = SynapseType::Bipolar;
const C: SynapseType = SynapseType::Constant;

const fn v(mean: f64, sd: f64, marks: &'static [SynapseType]) -> Option<PaperValue> {
    Some(PaperValue { mean, sd, marks })
}

/// The published value of `metric` for `synapse` on `task` (Tables 1–4).
pub fn paper_value(task: Task, synapse: SynapseType, metric: Metric) -> Option<PaperValue> {
    use Metric::*;
    match (task, synapse, metric) {
        // Table 1: phototaxis controllers.
        (Task::Phototaxis, SynapseType::Unipolar, Best) => v(11718.0, 186.0, &[B, C]),
        (Task::Phototaxis, SynapseType::Bipolar, Best) => v(11363.0, 398.0, &[]),
        (Task::Phototaxis, SynapseType::Constant, Best) => v(11420.0, 423.0, &[]),
        (Task::Phototaxis, SynapseType::Unipolar, Mean) => v(11362.0, 452.0, &[]),
        (Task::Phototaxis, SynapseType::Bipolar, Mean) => v(11058.0, 728.0, &[]),
        (Task::Phototaxis, SynapseType::Constant, Mean) => v(11402.0, 277.0, &[B]),
        (Task::Phototaxis, SynapseType::Unipolar, GensToSolve) => v(0.26, 1.28, &[B, C]),
        (Task::Phototaxis, SynapseType::Bipolar, GensToSolve) => v(14.7, 32.5, &[C]),
        (Task::Phototaxis, SynapseType::Constant, GensToSolve) => v(77.6, 130.0, &[]),
        (Task::Phototaxis, SynapseType::Unipolar, Nodes) => v(16.9, 0.4, &[]),
        (Task::Phototaxis, SynapseType::Bipolar, Nodes) => v(16.89, 0.54, &[]),
        (Task::Phototaxis, SynapseType::Constant, Nodes) => v(17.10, 0.7, &[]),
        (Task::Phototaxis, SynapseType::Unipolar, Connectivity) => v(51.75, 4.47, &[]),
        (Task::Phototaxis, SynapseType::Bipolar, Connectivity) => v(51.06, 4.06, &[]),
        (Task::Phototaxis, SynapseType::Constant, Connectivity) => v(51.24, 3.58, &[]),
        // Table 2: phototaxis mutation rates.
        (Task::Phototaxis, SynapseType::Constant, Mu) => v(0.018, 0.01, &[]),
        (Task::Phototaxis, SynapseType::Unipolar, Psi) => v(0.065, 0.03, &[]),
        (Task::Phototaxis, SynapseType::Bipolar, Psi) => v(0.052, 0.02, &[]),
        (Task::Phototaxis, SynapseType::Constant, Psi) => v(0.056, 0.03, &[]),
        (Task::Phototaxis, SynapseType::Unipolar, Omega) => v(0.092, 0.03, &[]),
        (Task::Phototaxis, SynapseType::Bipolar, Omega) => v(0.135, 0.07, &[]),
        (Task::Phototaxis, SynapseType::Constant, Omega) => v(0.122, 0.09, &[]),
        (Task::Phototaxis, SynapseType::Unipolar, Tau) => v(0.01, 0.01, &[]),
        (Task::Phototaxis, SynapseType::Bipolar, Tau) => v(0.01, 0.01, &[]),
        (Task::Phototaxis, SynapseType::Constant, Tau) => v(0.011, 0.01, &[]),
        // Table 3: T-maze controllers.
        (Task::TMaze, SynapseType::Unipolar, Best) => v(1602.5, 422.0, &[]),
        (Task::TMaze, SynapseType::Bipolar, Best) => v(1368.3, 806.0, &[]),
        (Task::TMaze, SynapseType::Constant, Best) => v(1671.6, 656.0, &[]),
        (Task::TMaze, SynapseType::Unipolar, Mean) => v(3115.0, 631.0, &[]),
        (Task::TMaze, SynapseType::Bipolar, Mean) => v(2679.6, 966.0, &[]),
        (Task::TMaze, SynapseType::Constant, Mean) => v(2837.1, 1284.0, &[]),
        (Task::TMaze, SynapseType::Unipolar, GensToSolve) => v(12.47, 10.7, &[B, C]),
        (Task::TMaze, SynapseType::Bipolar, GensToSolve) => v(47.93, 70.8, &[]),
        (Task::TMaze, SynapseType::Constant, GensToSolve) => v(27.73, 38.9, &[]),
        (Task::TMaze, SynapseType::Unipolar, Nodes) => v(17.01, 0.62, &[]),
        (Task::TMaze, SynapseType::Bipolar, Nodes) => v(17.07, 0.56, &[]),
        (Task::TMaze, SynapseType::Constant, Nodes) => v(16.9, 0.69, &[]),
        (Task::TMaze, SynapseType::Unipolar, Connectivity) => v(52.98, 3.7, &[]),
        (Task::TMaze, SynapseType::Bipolar, Connectivity) => v(51.7, 5.98, &[]),
        (Task::TMaze, SynapseType::Constant, Connectivity) => v(52.38, 4.32, &[]),
        // Table 4: T-maze mutation rates.
        (Task::TMaze, SynapseType::Constant, Mu) => v(0.044, 0.03, &[]),
        (Task::TMaze, SynapseType::Unipolar, Psi) => v(0.11, 0.03, &[B, C]),
        (Task::TMaze, SynapseType::Bipolar, Psi) => v(0.09, 0.03, &[]),
        (Task::TMaze, SynapseType::Constant, Psi) => v(0.074, 0.04, &[]),
        (Task::TMaze, SynapseType::Unipolar, Omega) => v(0.358, 0.18, &[]),
        (Task::TMaze, SynapseType::Bipolar, Omega) => v(0.315, 0.17, &[]),
        (Task::TMaze, SynapseType::Constant, Omega) => v(0.33, 0.22, &[]),
        (Task::TMaze, SynapseType::Unipolar, Tau) => v(0.049, 0.04, &[C]),
        (Task::TMaze, SynapseType::Bipolar, Tau) => v(0.04, 0.03, &[]),
        (Task::TMaze, SynapseType::Constant, Tau) => v(0.033, 0.02, &[]),
        (_, SynapseType::Unipolar | SynapseType::Bipolar, Mu) => None,
        // The paper reports no re-evaluated best.
        (_, _, BestReevaluated) => None,
    }
}

/// What a claim says about the pair (a, b).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Relation {
    /// a is significantly better (or higher) than b.
    Better,
    /// a and b do not differ significantly.
    NoDifference,
}

/// One claim of the paper's text about a table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Claim {
    /// The table (1–4).
    pub table: u8,
    /// The metric.
    pub metric: Metric,
    /// First type.
    pub a: SynapseType,
    /// Second type.
    pub b: SynapseType,
    /// The stated relation.
    pub relation: Relation,
}

const fn claim(
    table: u8,
    metric: Metric,
    a: SynapseType,
    b: SynapseType,
    relation: Relation,
) -> Claim {
    Claim {
        table,
        metric,
        a,
        b,
        relation,
    }
}

/// The claims of the Results sections, table by table.
pub const CLAIMS: &[Claim] = &[
    // Table 1 text: unipolar best fit better than both; plastic networks solve faster than
    // constant, unipolar faster than bipolar; constant avg fit better than bipolar; nodes
    // and connectivity do not vary.
    claim(1, Metric::Best, U, B, Relation::Better),
    claim(1, Metric::Best, U, C, Relation::Better),
    claim(1, Metric::GensToSolve, U, B, Relation::Better),
    claim(1, Metric::GensToSolve, U, C, Relation::Better),
    claim(1, Metric::GensToSolve, B, C, Relation::Better),
    claim(1, Metric::Mean, C, B, Relation::Better),
    claim(1, Metric::Nodes, U, B, Relation::NoDifference),
    claim(1, Metric::Nodes, U, C, Relation::NoDifference),
    claim(1, Metric::Connectivity, U, B, Relation::NoDifference),
    claim(1, Metric::Connectivity, U, C, Relation::NoDifference),
    // Table 2 text: the rates do not differ between synapse types.
    claim(2, Metric::Psi, U, B, Relation::NoDifference),
    claim(2, Metric::Psi, U, C, Relation::NoDifference),
    claim(2, Metric::Omega, U, B, Relation::NoDifference),
    claim(2, Metric::Omega, U, C, Relation::NoDifference),
    claim(2, Metric::Tau, U, B, Relation::NoDifference),
    claim(2, Metric::Tau, U, C, Relation::NoDifference),
    // Table 3 text: unipolar solves faster than both; best and avg fit do not vary; nor
    // nodes and connectivity.
    claim(3, Metric::GensToSolve, U, B, Relation::Better),
    claim(3, Metric::GensToSolve, U, C, Relation::Better),
    claim(3, Metric::Best, U, B, Relation::NoDifference),
    claim(3, Metric::Best, U, C, Relation::NoDifference),
    claim(3, Metric::Mean, U, B, Relation::NoDifference),
    claim(3, Metric::Mean, U, C, Relation::NoDifference),
    claim(3, Metric::Nodes, U, B, Relation::NoDifference),
    claim(3, Metric::Connectivity, U, B, Relation::NoDifference),
    // Table 4 text: ψ higher in unipolar than both; τ higher in unipolar than constant.
    claim(4, Metric::Psi, U, B, Relation::Better),
    claim(4, Metric::Psi, U, C, Relation::Better),
    claim(4, Metric::Tau, U, C, Relation::Better),
];
