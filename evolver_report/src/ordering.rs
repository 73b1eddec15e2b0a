//! The T-maze ordering under each reading (issue 27): Table 3's half of the headline is an
//! ordering, unipolar solving in fewer generations (12.47) than bipolar (47.93) and
//! constant (27.73), so a reading is scored here by how it orders the three types, not by
//! one type alone.
//!
//! Studies under one reading are pooled, whatever folder they are in: a pilot of one type
//! (`scripts/scan-tmaze.sh` makes one folder per type), a pilot of all three and a full
//! study. A repeat made in two of them is counted once (the first study given holds it): a
//! GA run is the same in its first generations whatever its length, so a 50-generation
//! pilot's repeat 3 is the full study's repeat 3 cut at 50. Every run is censored at the
//! group's *horizon*, the last generation of its shortest study, so that a type's runs
//! from a long study are not compared with another's from a short one. Then the log-rank
//! test of unipolar against each other type and Fisher's exact test on their solved counts
//! ([`crate::censored`]).

use std::collections::BTreeSet;
use std::fmt::Write as _;

use snn_arena::Task;
use snn_network::genome::SynapseType;

use crate::censored::{compare_observations, SolveComparison};
use crate::study::Study;
use crate::survival::Observation;
use crate::tables::{pval, ALPHA};

/// The types in the order of the tables' columns.
const TYPES: [SynapseType; 3] = SynapseType::ALL;

/// One reading's pooled runs of one task.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderingRow<'a> {
    /// The reading, as its manifests spell it.
    pub reading: String,
    /// The studies pooled, in the order given.
    pub studies: Vec<&'a str>,
    /// The generation every run is censored at.
    pub horizon: u64,
    /// Per type of [`SynapseType::ALL`]: (runs solved by the horizon, runs); (0, 0) for a
    /// type without runs.
    pub cells: [(usize, usize); 3],
    /// Unipolar against bipolar, when both have runs.
    pub vs_bipolar: Option<SolveComparison>,
    /// Unipolar against constant, when both have runs.
    pub vs_constant: Option<SolveComparison>,
}

impl OrderingRow<'_> {
    /// Whether unipolar solves significantly sooner (log-rank, [`ALPHA`]) than both others.
    pub fn unipolar_first(&self) -> bool {
        [self.vs_bipolar, self.vs_constant]
            .iter()
            .all(|c| c.is_some_and(|c| c.first_sooner(ALPHA)))
    }

    /// How far unipolar is ahead of the type it leads least: the smaller of its two
    /// log-rank z scores, signed (positive: unipolar sooner). Rows without both
    /// comparisons rank last.
    pub fn lead(&self) -> f64 {
        let z = |c: Option<SolveComparison>| {
            c.and_then(|c| c.log_rank).map_or(f64::NEG_INFINITY, |t| {
                let z = t.chi_square.sqrt();
                if t.first_sooner() {
                    z
                } else {
                    -z
                }
            })
        };
        z(self.vs_bipolar).min(z(self.vs_constant))
    }
}

/// The last generation a study's runs of `task` reached (`None`: no run of the task).
fn last_generation(study: &Study<'_>, task: Task) -> Option<u64> {
    study
        .runs
        .iter()
        .filter(|r| r.task == task)
        .map(|r| r.final_stats.generation)
        .max()
}

/// Every reading whose pooled runs of `task` hold unipolar and another type, ordered by
/// [`OrderingRow::lead`], highest first (ties by reading).
pub fn rows<'a>(studies: &[Study<'a>], task: Task) -> Vec<OrderingRow<'a>> {
    let mut readings: Vec<String> = Vec::new();
    for s in studies {
        let text = s.reading.to_string();
        if !readings.contains(&text) && last_generation(s, task).is_some() {
            readings.push(text);
        }
    }
    let mut rows: Vec<OrderingRow<'a>> = readings
        .into_iter()
        .filter_map(|reading| pooled(studies, task, reading))
        .collect();
    rows.sort_by(|a, b| {
        b.lead()
            .total_cmp(&a.lead())
            .then_with(|| a.reading.cmp(&b.reading))
    });
    rows
}

/// One reading's row, if its runs hold unipolar and another type.
fn pooled<'a>(studies: &[Study<'a>], task: Task, reading: String) -> Option<OrderingRow<'a>> {
    let group: Vec<&Study<'a>> = studies
        .iter()
        .filter(|s| s.reading.to_string() == reading && last_generation(s, task).is_some())
        .collect();
    let horizon = group
        .iter()
        .filter_map(|s| last_generation(s, task))
        .min()?;
    let mut seen = BTreeSet::new();
    let mut observations: [Vec<Observation>; 3] = Default::default();
    for s in &group {
        for r in s.runs.iter().filter(|r| r.task == task) {
            let k = TYPES.iter().position(|&t| t == r.synapse)?;
            if !seen.insert((k, r.repeat)) {
                continue;
            }
            observations[k].push(match r.first_solved {
                Some(g) if g <= horizon => Observation {
                    time: g,
                    solved: true,
                },
                _ => Observation {
                    time: horizon,
                    solved: false,
                },
            });
        }
    }
    let cells = observations
        .each_ref()
        .map(|o| (o.iter().filter(|x| x.solved).count(), o.len()));
    let compare = |k: usize| {
        (!observations[0].is_empty() && !observations[k].is_empty())
            .then(|| compare_observations(&observations[0], &observations[k]))
    };
    let (vs_bipolar, vs_constant) = (compare(1), compare(2));
    (vs_bipolar.is_some() || vs_constant.is_some()).then(|| OrderingRow {
        reading,
        studies: group.iter().map(|s| s.name).collect(),
        horizon,
        cells,
        vs_bipolar,
        vs_constant,
    })
}

/// One comparison of unipolar with `other` ("B" or "C").
fn comparison_cell(c: Option<SolveComparison>, other: &str) -> String {
    let Some(c) = c else {
        return "—".into();
    };
    let rank = match c.log_rank {
        Some(t) => format!(
            "χ² = {:.2}, p = {}, {} sooner",
            t.chi_square,
            pval(t.p_value),
            if t.first_sooner() { "U" } else { other }
        ),
        None => "no run solved".into(),
    };
    let mark = if c.first_sooner(ALPHA) { " ✓" } else { "" };
    format!("{rank}; Fisher p = {}{mark}", pval(c.fisher_p))
}

/// The section of READINGS.md; left out when no reading has unipolar and another type in
/// the T-maze.
pub fn section(out: &mut String, studies: &[Study<'_>]) {
    let rows = rows(studies, Task::TMaze);
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(
        out,
        "## The T-maze ordering: unipolar against bipolar and constant\n\n\
         Table 3's half of the headline is an ordering: unipolar solves the T-maze in 12.47 \
         generations, bipolar in 47.93, constant in 27.73. Per reading, the T-maze runs of \
         every study under it pooled (a repeat in two studies counted once: a run's first \
         generations do not depend on its length), each censored at the group's horizon (the \
         shortest study's last generation); runs solved by then; the log-rank test of \
         unipolar against each other type and Fisher's exact test on the solved counts. ✓: \
         unipolar significantly sooner (log-rank p < {ALPHA}). Sorted by unipolar's lead over \
         the type it leads least (the smaller signed log-rank z). Ten runs a type can show \
         only a large difference.\n"
    );
    let _ = writeln!(
        out,
        "| reading | studies | horizon | U solved | B solved | C solved | U vs B | U vs C |\n\
         |---|---|---|---|---|---|---|---|"
    );
    let cell = |(solved, runs): (usize, usize)| {
        if runs == 0 {
            "—".to_string()
        } else {
            format!("{solved}/{runs}")
        }
    };
    for r in &rows {
        let names: Vec<String> = r.studies.iter().map(|s| format!("`{s}`")).collect();
        let _ = writeln!(
            out,
            "| `{}` | {} | {} | {} | {} | {} | {} | {} |",
            r.reading,
            names.join(", "),
            r.horizon,
            cell(r.cells[0]),
            cell(r.cells[1]),
            cell(r.cells[2]),
            comparison_cell(r.vs_bipolar, "B"),
            comparison_cell(r.vs_constant, "C"),
        );
    }
    let first: Vec<String> = rows
        .iter()
        .filter(|r| r.unipolar_first())
        .map(|r| format!("`{}`", r.reading))
        .collect();
    let _ = writeln!(
        out,
        "\nUnipolar significantly sooner than both others: {}.\n",
        if first.is_empty() {
            "under no reading".to_string()
        } else {
            first.join(", ")
        }
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::run;
    use crate::RunData;
    use evolver::reading::Reading;

    fn study<'a>(name: &'a str, reading: &'a Reading, runs: &'a [RunData]) -> Study<'a> {
        Study {
            name,
            reading,
            runs,
            planned: runs.len(),
            synapses: &SynapseType::ALL,
            pilot: true,
        }
    }

    /// Ends a run's curve at `last` (the test runs end at generation 1).
    fn until(mut r: RunData, last: u64) -> RunData {
        r.final_stats.generation = last;
        r
    }

    /// A unipolar pilot of 12 runs to generation 50, all solved at 5, pooled with a full
    /// study (to 500) of bipolar runs solved at 100 and constant runs solved at 3, whose
    /// unipolar repeats 0–11 are already in the pilot and must not count twice: the
    /// horizon is 50, so bipolar's runs are censored there (0 solved) and unipolar leads
    /// it; constant is sooner than unipolar, so unipolar is not first.
    #[test]
    fn studies_under_one_reading_pool_at_the_shortest_horizon() {
        let reading = Reading::spec();
        let other: Reading = "lowlow=keep".parse().unwrap();
        let pilot: Vec<RunData> = (0..12)
            .map(|k| until(run(Task::TMaze, SynapseType::Unipolar, k, Some(5), 0.0), 50))
            .collect();
        let mut full: Vec<RunData> = Vec::new();
        for k in 0..12 {
            full.push(until(
                run(Task::TMaze, SynapseType::Unipolar, k, Some(400), 0.0),
                500,
            ));
            full.push(until(
                run(Task::TMaze, SynapseType::Bipolar, k, Some(100), 0.0),
                500,
            ));
            full.push(until(
                run(Task::TMaze, SynapseType::Constant, k, Some(3), 0.0),
                500,
            ));
        }
        let unrelated = [until(
            run(Task::TMaze, SynapseType::Unipolar, 0, None, 0.0),
            50,
        )];
        let studies = [
            study("pilot", &reading, &pilot),
            study("full", &reading, &full),
            study("other", &other, &unrelated),
        ];
        let rows = rows(&studies, Task::TMaze);
        assert_eq!(rows.len(), 1, "a reading with unipolar alone has no row");
        let r = &rows[0];
        assert_eq!(r.studies, ["pilot", "full"]);
        assert_eq!(r.horizon, 50);
        assert_eq!(r.cells, [(12, 12), (0, 12), (12, 12)]);
        assert!(r.vs_bipolar.unwrap().first_sooner(ALPHA), "{r:?}");
        let vs_c = r.vs_constant.unwrap().log_rank.unwrap();
        assert!(!vs_c.first_sooner(), "constant solves at 3, before 5");
        assert!(!r.unipolar_first());
        assert!(r.lead() < 0.0);
        let mut text = String::new();
        section(&mut text, &studies);
        assert!(text.contains("| `spec` | `pilot`, `full` | 50 | 12/12 | 0/12 | 12/12 |"));
        assert!(text.contains("U sooner; Fisher p = "), "{text}");
        assert!(text.contains(", C sooner; Fisher p = "), "{text}");
        assert!(text.contains("Unipolar significantly sooner than both others: under no reading."));
    }
}
