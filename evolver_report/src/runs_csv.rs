//! `runs.csv`, the report's one row per run with its final figures: written and read here,
//! one format in one place (the file's name is `evolver::run_folder::RUNS_CSV`).
//!
//! The columns are [`COLUMNS`]. An empty field is "none": a run never solved
//! (`first_solved`), a run folder that recorded no robot steps or wall time, a report made
//! without re-evaluation (the last three). Numbers are written in Rust's shortest form that
//! reads back to the same `f64`, wall seconds to two decimals.
//!
//! ```
//! use evolver_report::runs_csv::{parse, write, COLUMNS};
//! let text = format!(
//!     "{}\nphototaxis,unipolar,0,7,,11800,5000.5,17,44.5,0.1,0.2,0.3,0.4,99,,,,,\n",
//!     COLUMNS.join(",")
//! );
//! let rows = parse(&text).unwrap();
//! assert_eq!(rows[0].first_solved, None);
//! assert_eq!(rows[0].best, 11800.0);
//! assert_eq!(write(&rows), text);
//! ```

use crate::RunData;

/// The columns of `runs.csv`, in order.
pub const COLUMNS: [&str; 19] = [
    "task",
    "synapse",
    "repeat",
    "seed",
    "first_solved",
    "best",
    "mean",
    "nodes",
    "connectivity",
    "mu",
    "tau",
    "omega",
    "psi",
    "best_id",
    "robot_steps",
    "wall_seconds",
    "reevaluated_mean",
    "reevaluated_solved",
    "reevaluations",
];

/// One row of `runs.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct RunsRow {
    /// Task, as written (`phototaxis`, `tmaze`).
    pub task: String,
    /// Synapse type, as written (`unipolar`, `bipolar`, `constant`).
    pub synapse: String,
    /// Repeat index.
    pub repeat: u32,
    /// The run's experiment seed.
    pub seed: u64,
    /// First generation with a solved controller; none if the run never solved.
    pub first_solved: Option<u64>,
    /// Final generation's best fitness.
    pub best: f64,
    /// Final generation's mean fitness.
    pub mean: f64,
    /// Final generation's mean node count.
    pub nodes: f64,
    /// Final generation's mean connectivity (percent).
    pub connectivity: f64,
    /// Final generation's mean μ.
    pub mu: f64,
    /// Final generation's mean τ.
    pub tau: f64,
    /// Final generation's mean ω.
    pub omega: f64,
    /// Final generation's mean ψ.
    pub psi: f64,
    /// Id of the final best individual.
    pub best_id: u64,
    /// Robot steps the run took, if recorded.
    pub robot_steps: Option<u64>,
    /// Wall seconds the run took, if recorded (written to two decimals).
    pub wall_seconds: Option<f64>,
    /// Mean fitness of the final best re-evaluated on fresh seeds, if it was.
    pub reevaluated_mean: Option<f64>,
    /// How many of those fresh evaluations solved.
    pub reevaluated_solved: Option<usize>,
    /// How many fresh evaluations were made.
    pub reevaluations: Option<usize>,
}

impl From<&RunData> for RunsRow {
    fn from(r: &RunData) -> RunsRow {
        let f = &r.final_stats;
        RunsRow {
            task: r.task.to_string(),
            synapse: r.synapse.to_string(),
            repeat: r.repeat,
            seed: r.seed,
            first_solved: r.first_solved,
            best: f.best,
            mean: f.mean,
            nodes: f.nodes_mean,
            connectivity: f.connectivity_mean,
            mu: f.mu_mean,
            tau: f.tau_mean,
            omega: f.omega_mean,
            psi: f.psi_mean,
            best_id: r.best_id,
            robot_steps: r.robot_steps,
            wall_seconds: r.wall_seconds,
            reevaluated_mean: r.reevaluated.as_ref().map(|e| e.mean()),
            reevaluated_solved: r.reevaluated.as_ref().map(|e| e.solved),
            reevaluations: r.reevaluated.as_ref().map(|e| e.evaluations()),
        }
    }
}

/// `runs.csv` of `runs`, header first.
pub fn of_runs(runs: &[RunData]) -> String {
    write(&runs.iter().map(RunsRow::from).collect::<Vec<_>>())
}

/// `runs.csv` of `rows`, header first.
pub fn write(rows: &[RunsRow]) -> String {
    fn opt<T: ToString>(v: Option<T>) -> String {
        v.map(|v| v.to_string()).unwrap_or_default()
    }
    let mut out = COLUMNS.join(",");
    out.push('\n');
    for r in rows {
        let fields = [
            r.task.clone(),
            r.synapse.clone(),
            r.repeat.to_string(),
            r.seed.to_string(),
            opt(r.first_solved),
            r.best.to_string(),
            r.mean.to_string(),
            r.nodes.to_string(),
            r.connectivity.to_string(),
            r.mu.to_string(),
            r.tau.to_string(),
            r.omega.to_string(),
            r.psi.to_string(),
            r.best_id.to_string(),
            opt(r.robot_steps),
            r.wall_seconds
                .map(|s| format!("{s:.2}"))
                .unwrap_or_default(),
            opt(r.reevaluated_mean),
            opt(r.reevaluated_solved),
            opt(r.reevaluations),
        ];
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

/// Reads `runs.csv` back, in the file's order. Refuses a header other than [`COLUMNS`], a
/// row with another number of fields, and a field that is not its column's type, naming
/// the line and the column.
pub fn parse(text: &str) -> Result<Vec<RunsRow>, String> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, header)) if header == COLUMNS.join(",") => {}
        Some((_, header)) => return Err(format!("line 1: not runs.csv's header: {header:?}")),
        None => return Err("empty: no header".into()),
    }
    let mut rows = Vec::new();
    for (index, line) in lines {
        if line.is_empty() {
            continue;
        }
        let at = |column: usize, e: String| format!("line {}, {}: {e}", index + 1, COLUMNS[column]);
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != COLUMNS.len() {
            return Err(format!(
                "line {}: {} fields, not {}",
                index + 1,
                fields.len(),
                COLUMNS.len()
            ));
        }
        fn value<T: std::str::FromStr>(text: &str) -> Result<T, String>
        where
            T::Err: std::fmt::Display,
        {
            text.parse::<T>().map_err(|e| format!("{text:?}: {e}"))
        }
        fn optional<T: std::str::FromStr>(text: &str) -> Result<Option<T>, String>
        where
            T::Err: std::fmt::Display,
        {
            if text.is_empty() {
                Ok(None)
            } else {
                value(text).map(Some)
            }
        }
        let f = |c: usize| value::<f64>(fields[c]).map_err(|e| at(c, e));
        rows.push(RunsRow {
            task: fields[0].to_string(),
            synapse: fields[1].to_string(),
            repeat: value(fields[2]).map_err(|e| at(2, e))?,
            seed: value(fields[3]).map_err(|e| at(3, e))?,
            first_solved: optional(fields[4]).map_err(|e| at(4, e))?,
            best: f(5)?,
            mean: f(6)?,
            nodes: f(7)?,
            connectivity: f(8)?,
            mu: f(9)?,
            tau: f(10)?,
            omega: f(11)?,
            psi: f(12)?,
            best_id: value(fields[13]).map_err(|e| at(13, e))?,
            robot_steps: optional(fields[14]).map_err(|e| at(14, e))?,
            wall_seconds: optional(fields[15]).map_err(|e| at(15, e))?,
            reevaluated_mean: optional(fields[16]).map_err(|e| at(16, e))?,
            reevaluated_solved: optional(fields[17]).map_err(|e| at(17, e))?,
            reevaluations: optional(fields[18]).map_err(|e| at(18, e))?,
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The committed study's runs.csv reads back and writes out byte for byte.
    #[test]
    fn the_committed_runs_csv_round_trips() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../results/runs.csv");
        let text = std::fs::read_to_string(path).unwrap();
        let rows = parse(&text).unwrap();
        assert_eq!(rows.len(), 180);
        assert_eq!(write(&rows), text);
    }

    #[test]
    fn bad_rows_are_refused_with_their_line_and_column() {
        let header = COLUMNS.join(",");
        let row = "tmaze,bipolar,3,9,x,1,2,3,4,5,6,7,8,9,,,,,";
        let e = parse(&format!("{header}\n{row}\n")).unwrap_err();
        assert!(e.starts_with("line 2, first_solved: \"x\""), "{e}");
        let e = parse(&format!("{header}\ntmaze,bipolar\n")).unwrap_err();
        assert_eq!(e, "line 2: 2 fields, not 19");
        assert!(parse("task,synapse\n")
            .unwrap_err()
            .contains("not runs.csv's header"));
        assert!(parse("").is_err());
    }
}
