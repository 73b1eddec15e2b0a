//! Tables 1–4 in the paper's layout (markdown) with the paper's values beside each row, and
//! the verdict on each claim of the paper's text.
//!
//! Generations to solve are averaged, and t-tested, over the runs that solved, as the paper
//! does; a t-test on fewer than [`MIN_SOLVED`] solved runs on a side is not made ("cannot be
//! tested (n = 2 and 6)"). Beside every generations-to-solve claim stand the tests that count
//! every run ([`crate::censored`]): the log-rank test and Fisher's exact test.

use snn_arena::Task;
use snn_network::genome::SynapseType;

use super::paper::{paper_value, Claim, Relation, CLAIMS};
use super::{counts, values, Metric, RunData, Sample};
use crate::censored::{compare_solving, SolveComparison};
use crate::ttest::{student, TTest};

/// Significance level of the markers (§9).
pub const ALPHA: f64 = 0.05;

/// The fewest solved runs on a side a generations-to-solve t-test is made on. The other
/// columns have one value per repeat, as many as the study chose; gens to solve has one per
/// run that solved, a number the outcome chooses (2 of 30, say), and a mean over so few
/// selected runs says little.
pub const MIN_SOLVED: usize = 10;

/// Whether a t-test of `metric` on `na` against `nb` values is not made: generations to
/// solve with fewer than [`MIN_SOLVED`] on a side.
pub fn too_few(metric: Metric, na: usize, nb: usize) -> bool {
    metric == Metric::GensToSolve && na.min(nb) < MIN_SOLVED
}

/// What stands where a t-test was not made for too few values.
pub fn cannot_be_tested(na: usize, nb: usize) -> String {
    format!("cannot be tested (n = {na} and {nb})")
}

/// The tests with every run of `a` against `b`, in words: "log-rank χ² = 2.35, p = 0.126,
/// Bipolar sooner; solved 2/30 vs 6/30, Fisher's exact p = 0.254".
pub fn every_run_figures(c: &SolveComparison, a: SynapseType, b: SynapseType) -> String {
    let log_rank = match c.log_rank {
        Some(t) => format!(
            "log-rank χ² = {:.2}, p = {}, {} sooner",
            t.chi_square,
            pval(t.p_value),
            name(if t.first_sooner() { a } else { b })
        ),
        None => "log-rank: no solve to test".to_owned(),
    };
    format!(
        "{log_rank}; solved {}/{} vs {}/{}, Fisher's exact p = {}",
        c.a.0,
        c.a.1,
        c.b.0,
        c.b.1,
        pval(c.fisher_p)
    )
}

/// The paper's marker of a synapse type: ° unipolar, † bipolar, * constant.
pub fn symbol(synapse: SynapseType) -> &'static str {
    match synapse {
        SynapseType::Unipolar => "°",
        SynapseType::Bipolar => "†",
        SynapseType::Constant => "\\*",
    }
}

fn name(synapse: SynapseType) -> &'static str {
    match synapse {
        SynapseType::Unipolar => "Unipolar",
        SynapseType::Bipolar => "Bipolar",
        SynapseType::Constant => "Constant",
    }
}

/// A number as the paper prints it: one decimal from 100 up, two from 1, three below.
pub fn num(x: f64) -> String {
    let a = x.abs();
    if a >= 100.0 {
        format!("{x:.1}")
    } else if a >= 1.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.3}")
    }
}

/// A p-value: three decimals, or scientific below 0.001.
pub fn pval(p: f64) -> String {
    if p < 0.001 {
        format!("{p:.1e}")
    } else {
        format!("{p:.3}")
    }
}

/// The task and metrics of table 1–4.
pub fn table_layout(table: u8) -> (Task, &'static [Metric]) {
    match table {
        1 => (Task::Phototaxis, &Metric::CONTROLLER),
        2 => (Task::Phototaxis, &Metric::RATES),
        3 => (Task::TMaze, &Metric::CONTROLLER),
        _ => (Task::TMaze, &Metric::RATES),
    }
}

/// The Student t-test of `metric` between two types (None if impossible, or not made:
/// [`too_few`]).
pub fn test(
    runs: &[RunData],
    task: Task,
    metric: Metric,
    a: SynapseType,
    b: SynapseType,
) -> Option<TTest> {
    let (va, vb) = (values(runs, task, a, metric), values(runs, task, b, metric));
    if too_few(metric, va.len(), vb.len()) {
        return None;
    }
    student(&va, &vb)
}

/// The types `synapse`'s value is significantly better (or higher) than.
fn marks(
    runs: &[RunData],
    task: Task,
    metric: Metric,
    synapse: SynapseType,
    all: &[SynapseType],
) -> Vec<SynapseType> {
    let mine = Sample::of(&values(runs, task, synapse, metric));
    all.iter()
        .copied()
        .filter(|&o| o != synapse)
        .filter(|&o| {
            let other = Sample::of(&values(runs, task, o, metric));
            test(runs, task, metric, synapse, o).is_some_and(|t| {
                t.significant(ALPHA) && metric.a_is_better(task, mine.mean, other.mean)
            })
        })
        .collect()
}

fn cell(mean: f64, sd: f64, marks: &[SynapseType]) -> String {
    let m: String = marks.iter().map(|&s| symbol(s)).collect();
    format!(
        "{}{} ({})",
        num(mean),
        if m.is_empty() {
            String::new()
        } else {
            format!(" {m}")
        },
        num(sd)
    )
}

/// Table `table` (1–4) as markdown: for each synapse type a row of this replication's
/// mean (sd) with markers, and below it the paper's row.
pub fn render_table(table: u8, runs: &[RunData], synapses: &[SynapseType]) -> String {
    let (task, metrics) = table_layout(table);
    let mut out = String::from("| |");
    for m in metrics {
        out.push_str(&format!(" {} |", m.label()));
    }
    out.push_str("\n|---|");
    out.push_str(&"---|".repeat(metrics.len()));
    out.push('\n');
    for &s in synapses {
        let (n, unsolved) = counts(runs, task, s);
        out.push_str(&format!("| **{}** here (n = {n}) |", name(s)));
        for &m in metrics {
            let vals = values(runs, task, s, m);
            let text = if m == Metric::Mu && s != SynapseType::Constant {
                "NA".to_string()
            } else if vals.is_empty() {
                "—".to_string()
            } else {
                let sample = Sample::of(&vals);
                cell(sample.mean, sample.sd, &marks(runs, task, m, s, synapses))
            };
            let extra = match m {
                Metric::GensToSolve => format!(" [never: {unsolved}/{n}]"),
                Metric::BestReevaluated if !vals.is_empty() => {
                    let (solved, made) = reevaluated_solved(runs, task, s);
                    format!(" [solved: {solved}/{made}]")
                }
                _ => String::new(),
            };
            out.push_str(&format!(" {text}{extra} |"));
        }
        out.push_str(&format!("\n| {} paper (n = 30) |", name(s)));
        for &m in metrics {
            let text = match paper_value(task, s, m) {
                Some(p) => cell(p.mean, p.sd, p.marks),
                None if m == Metric::BestReevaluated => "—".into(),
                None => "NA".into(),
            };
            out.push_str(&format!(" {text} |"));
        }
        out.push('\n');
    }
    out
}

/// Fresh evaluations of the cell's final best controllers that solved, and all made.
pub fn reevaluated_solved(runs: &[RunData], task: Task, synapse: SynapseType) -> (usize, usize) {
    runs.iter()
        .filter(|r| r.task == task && r.synapse == synapse)
        .filter_map(|r| r.reevaluated.as_ref())
        .fold((0, 0), |(s, n), e| (s + e.solved, n + e.evaluations()))
}

/// A claim of the paper checked on this replication.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// The claim.
    pub claim: Claim,
    /// Whether it holds here by the paper's t-test (None: no test possible or made, e.g. a
    /// type never solved, or fewer than [`MIN_SOLVED`] solved).
    pub holds: Option<bool>,
    /// The test behind it.
    pub test: Option<TTest>,
    /// Means of a and b here.
    pub means: (f64, f64),
    /// Values of a and b the t-test had (for gens to solve: runs that solved).
    pub n: (usize, usize),
    /// For a generations-to-solve claim, the tests with every run.
    pub every_run: Option<SolveComparison>,
    /// One sentence.
    pub text: String,
}

impl Verdict {
    /// The t-test was not made: too few values ([`too_few`]).
    pub fn too_few(&self) -> bool {
        too_few(self.claim.metric, self.n.0, self.n.1)
    }
}

/// Every claim of [`CLAIMS`] whose two types are in `synapses`, checked on `runs`.
pub fn claim_verdicts(runs: &[RunData], synapses: &[SynapseType]) -> Vec<Verdict> {
    CLAIMS
        .iter()
        .filter(|c| synapses.contains(&c.a) && synapses.contains(&c.b))
        .map(|&claim| {
            let (task, _) = table_layout(claim.table);
            let (va, vb) = (
                values(runs, task, claim.a, claim.metric),
                values(runs, task, claim.b, claim.metric),
            );
            let (sa, sb) = (Sample::of(&va), Sample::of(&vb));
            let few = too_few(claim.metric, sa.n, sb.n);
            let t = if few { None } else { student(&va, &vb) };
            let holds = t.map(|t| match claim.relation {
                Relation::Better => {
                    t.significant(ALPHA) && claim.metric.a_is_better(task, sa.mean, sb.mean)
                }
                Relation::NoDifference => !t.significant(ALPHA),
            });
            let stated = match claim.relation {
                Relation::Better => match claim.metric {
                    Metric::Best | Metric::Mean | Metric::GensToSolve => {
                        "significantly better than"
                    }
                    _ => "significantly higher than",
                },
                Relation::NoDifference => "not significantly different from",
            };
            let figures = match t {
                Some(t) => format!("t({:.0}) = {:.2}, p = {}", t.df, t.t, pval(t.p_value)),
                None => format!("no test possible (n = {} and {})", sa.n, sb.n),
            };
            let verdict = match holds {
                Some(true) => "holds here",
                Some(false) => "does not hold here",
                None if few => "",
                None => "cannot be tested here",
            };
            let claimed = format!(
                "{} {}: {} {stated} {}",
                claim.metric.label(),
                task,
                name(claim.a),
                name(claim.b),
            );
            // A mean over no values (a type that never solved) is none, not 0.
            let mean = |s: &Sample| if s.n == 0 { "—".into() } else { num(s.mean) };
            let (ma, mb) = (mean(&sa), mean(&sb));
            let mut text = if few {
                format!(
                    "{claimed} — {} by a t-test: fewer than {MIN_SOLVED} solved runs on a side ({ma} vs {mb} over the solved runs).",
                    cannot_be_tested(sa.n, sb.n)
                )
            } else {
                format!("{claimed} — {verdict} ({ma} vs {mb}; {figures}).")
            };
            let every_run = (claim.metric == Metric::GensToSolve)
                .then(|| compare_solving(runs, task, claim.a, claim.b));
            if let Some(c) = &every_run {
                text.push_str(&format!(
                    " Every run counted (unsolved ones censored at their last generation): {}.",
                    every_run_figures(c, claim.a, claim.b)
                ));
            }
            Verdict {
                claim,
                holds,
                test: t,
                means: (sa.mean, sb.mean),
                n: (sa.n, sb.n),
                every_run,
                text,
            }
        })
        .collect()
}

/// Tables 1–4 as JSON: per table, task, synapse and metric the sample, and the paper's value.
pub fn tables_json(runs: &[RunData], synapses: &[SynapseType]) -> serde_json::Value {
    let mut tables = serde_json::Map::new();
    for table in 1..=4u8 {
        let (task, metrics) = table_layout(table);
        let mut rows = serde_json::Map::new();
        for &s in synapses {
            let mut row = serde_json::Map::new();
            for &m in metrics {
                let sample = Sample::of(&values(runs, task, s, m));
                let p = paper_value(task, s, m);
                row.insert(
                    m.label().to_string(),
                    serde_json::json!({
                        "n": sample.n, "mean": sample.mean, "sd": sample.sd,
                        "better_than": marks(runs, task, m, s, synapses),
                        "paper": p.map(|p| serde_json::json!({"mean": p.mean, "sd": p.sd, "better_than": p.marks})),
                    }),
                );
            }
            rows.insert(s.to_string(), serde_json::Value::Object(row));
        }
        tables.insert(
            format!("table{table}"),
            serde_json::json!({ "task": task.to_string(), "rows": rows }),
        );
    }
    serde_json::Value::Object(tables)
}
