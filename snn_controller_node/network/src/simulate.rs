//! Offline simulation: a genome driven by a table of scaled inputs, one robot step per
//! row, as the `simulate` subcommand and the conformance vectors use it. Works on
//! text, not files.

use std::fmt::Write as _;

use crate::genome::{Genome, GenomeError};
use crate::network::{Network, StepReport};
use crate::reading::NetworkReading;

/// The header the inputs table must start with.
pub const INPUTS_HEADER: &str = "s0,s1,s2,s3,s4,s5";
/// The header of the output table.
pub const OUTPUT_HEADER: &str = "step,out0_spikes,out1_spikes,action,mean_weight,weight_changes";

/// A bad inputs table, with the 1-based line it was found on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputsError {
    /// The first line is not the header.
    #[error("line 1: header is `{found}`: expected `{INPUTS_HEADER}`")]
    Header {
        /// What the first line held.
        found: String,
    },
    /// A row with the wrong number of fields.
    #[error("line {line}: {found} fields: expected 6 (s0..s5)")]
    FieldCount {
        /// 1-based line.
        line: usize,
        /// Number of fields found.
        found: usize,
    },
    /// A field that is not a number in [0, 1].
    #[error("line {line}, s{column}: `{value}`: expected a number in [0, 1]")]
    Value {
        /// 1-based line.
        line: usize,
        /// Input index 0..5.
        column: usize,
        /// The text of the field.
        value: String,
    },
}

/// Parses an inputs table: the header `s0,…,s5`, then one row of six scaled inputs
/// (MODEL.md §5, in [0, 1]) per robot step. Blank lines are skipped.
///
/// ```
/// use snn_network::simulate::parse_inputs;
/// let rows = parse_inputs("s0,s1,s2,s3,s4,s5\n0,0.5,1,0,0,0.25\n").unwrap();
/// assert_eq!(rows, vec![[0.0, 0.5, 1.0, 0.0, 0.0, 0.25]]);
/// let err = parse_inputs("s0,s1,s2,s3,s4,s5\n0,0,0,0,0,x\n").unwrap_err();
/// assert_eq!(err.to_string(), "line 2, s5: `x`: expected a number in [0, 1]");
/// ```
pub fn parse_inputs(text: &str) -> Result<Vec<[f64; 6]>, InputsError> {
    let mut lines = text.lines().map(|l| l.trim_end_matches('\r')).enumerate();
    let header = lines.next().map(|(_, l)| l.trim()).unwrap_or("");
    let normalized: String = header
        .split(',')
        .map(str::trim)
        .collect::<Vec<_>>()
        .join(",");
    if normalized != INPUTS_HEADER {
        return Err(InputsError::Header {
            found: header.to_owned(),
        });
    }
    let mut rows = Vec::new();
    for (index, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let line_no = index + 1;
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != 6 {
            return Err(InputsError::FieldCount {
                line: line_no,
                found: fields.len(),
            });
        }
        let mut row = [0.0; 6];
        for (column, (slot, field)) in row.iter_mut().zip(&fields).enumerate() {
            *slot = field
                .parse::<f64>()
                .ok()
                .filter(|v| (0.0..=1.0).contains(v))
                .ok_or_else(|| InputsError::Value {
                    line: line_no,
                    column,
                    value: (*field).to_owned(),
                })?;
        }
        rows.push(row);
    }
    Ok(rows)
}

/// Runs a fresh network of `genome` under `reading` over the rows, one robot step each.
pub fn simulate(
    genome: &Genome,
    reading: NetworkReading,
    inputs: &[[f64; 6]],
) -> Result<Vec<StepReport>, GenomeError> {
    genome.validate(reading.sites)?;
    let mut net = Network::with_reading(genome, reading);
    Ok(inputs.iter().map(|row| net.robot_step(row)).collect())
}

/// The output table: [`OUTPUT_HEADER`], then one row per report, mean weight with
/// 12 decimals.
///
/// ```
/// use snn_network::{action::Action, network::StepReport, simulate::format_reports};
/// let r = StepReport { action: Action::Left, output_spikes: [11, 3], mean_weight: 0.5,
///                      weight_changes: 7, lrs_synapses: 0 };
/// assert_eq!(format_reports(&[r]).lines().nth(1), Some("0,11,3,left,0.500000000000,7"));
/// ```
pub fn format_reports(reports: &[StepReport]) -> String {
    let mut out = String::with_capacity(OUTPUT_HEADER.len() + 1 + reports.len() * 40);
    out.push_str(OUTPUT_HEADER);
    out.push('\n');
    for (step, r) in reports.iter().enumerate() {
        // Writing to a String cannot fail.
        let _ = writeln!(
            out,
            "{step},{},{},{},{:.12},{}",
            r.output_spikes[0], r.output_spikes[1], r.action, r.mean_weight, r.weight_changes
        );
    }
    out
}
