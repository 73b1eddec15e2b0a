//! `generations.csv`, a run's generation statistics (MODEL.md §9): its header, its row, its
//! writer and its parser, here and nowhere else. A row per generation, the fields of
//! [`GenerationStats`] in [`HEADER`]'s order, floats in Rust's shortest round-trip form and
//! `first_solved` empty while nothing has been solved, so that text → [`parse`] → [`text`]
//! gives the same bytes.
//!
//! ```
//! use evolver::generations_csv::{parse, text, HEADER};
//! let csv = format!("{HEADER}\n0,4271.5,7001.25,9,50,0.5,0.25,0.125,0.0625,0,\n");
//! let stats = parse(&csv).unwrap();
//! assert_eq!(stats[0].best, 4271.5);
//! assert_eq!(stats[0].first_solved, None);
//! assert_eq!(text(&stats), csv);
//! ```

use crate::stats::GenerationStats;
use crate::EvolverError;

/// The header line (no newline).
pub const HEADER: &str = "generation,best,mean,nodes_mean,connectivity_mean,mu_mean,tau_mean,omega_mean,psi_mean,solved,first_solved";

/// The number of fields of a row.
const FIELDS: usize = 11;

/// One row (no newline), the fields in [`HEADER`]'s order.
pub fn row(s: &GenerationStats) -> String {
    format!(
        "{},{},{},{},{},{},{},{},{},{},{}",
        s.generation,
        s.best,
        s.mean,
        s.nodes_mean,
        s.connectivity_mean,
        s.mu_mean,
        s.tau_mean,
        s.omega_mean,
        s.psi_mean,
        s.solved,
        s.first_solved.map(|g| g.to_string()).unwrap_or_default()
    )
}

/// The file: the header, then one row a generation, each line ended by a newline.
pub fn text(stats: &[GenerationStats]) -> String {
    let mut out = String::with_capacity((stats.len() + 1) * 120);
    out.push_str(HEADER);
    out.push('\n');
    for s in stats {
        out.push_str(&row(s));
        out.push('\n');
    }
    out
}

/// Parses the file: the header, then one row a generation (blank lines are skipped). A row
/// that is not [`HEADER`]'s eleven fields is [`EvolverError::Parse`] naming the row.
pub fn parse(text: &str) -> Result<Vec<GenerationStats>, EvolverError> {
    let bad = |line: &str| EvolverError::Parse {
        what: "generations.csv row",
        text: line.chars().take(120).collect(),
        expected: HEADER,
    };
    let mut lines = text.lines();
    match lines.next() {
        Some(HEADER) => {}
        other => {
            return Err(EvolverError::Parse {
                what: "generations.csv header",
                text: other.unwrap_or_default().chars().take(120).collect(),
                expected: HEADER,
            })
        }
    }
    let mut rows = Vec::new();
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != FIELDS {
            return Err(bad(line));
        }
        let num = |k: usize| f[k].parse::<f64>().map_err(|_| bad(line));
        let int = |k: usize| f[k].parse::<u64>().map_err(|_| bad(line));
        rows.push(GenerationStats {
            generation: int(0)?,
            best: num(1)?,
            mean: num(2)?,
            nodes_mean: num(3)?,
            connectivity_mean: num(4)?,
            mu_mean: num(5)?,
            tau_mean: num(6)?,
            omega_mean: num(7)?,
            psi_mean: num(8)?,
            solved: int(9)? as usize,
            first_solved: match f[10] {
                "" => None,
                _ => Some(int(10)?),
            },
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluator::InProcess;
    use crate::ga::{Ga, GaConfig};
    use crate::reading::Reading;
    use snn_arena::Task;
    use snn_network::genome::SynapseType;

    /// A short GA run under a combined reading (several options at once) writes its
    /// statistics, parses them back to the same values and writes the same bytes again.
    #[test]
    fn a_run_under_a_combined_reading_round_trips() {
        let reading: Reading = "lowlow=stop,retests=kept-state,roulette=rank"
            .parse()
            .unwrap();
        let config = GaConfig {
            population: 8,
            generations: 6,
            seed: 3,
            reading,
            ..GaConfig::new(Task::TMaze, SynapseType::Unipolar)
        };
        let mut ga = Ga::new(config, InProcess::new(reading)).unwrap();
        let mut stats = vec![ga.stats()];
        for _ in 0..6 {
            stats.push(ga.step().unwrap());
        }
        let csv = text(&stats);
        assert_eq!(csv.lines().next(), Some(HEADER));
        assert_eq!(csv.lines().count(), 1 + stats.len());
        let back = parse(&csv).unwrap();
        assert_eq!(back, stats);
        assert_eq!(text(&back), csv);
    }

    /// A row of the wrong shape and a missing header are refused, naming what is expected.
    #[test]
    fn bad_files_name_what_was_expected() {
        let err = parse(&format!("{HEADER}\n1,2,3\n"))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("generations.csv row") && err.contains(HEADER),
            "{err}"
        );
        let err = parse("gen,best\n").unwrap_err().to_string();
        assert!(err.contains("generations.csv header"), "{err}");
        assert_eq!(parse(&format!("{HEADER}\n")).unwrap(), vec![]);
    }
}
