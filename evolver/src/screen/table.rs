//! The screen's files: `screen.csv` (written and read here, one format in one place) and
//! `screen.md`.
//!
//! `screen.csv` has one line per (reading, cell). The reading is a quoted field (a combined
//! reading holds commas; a quote inside is doubled, as RFC 4180 writes it); every other
//! field is plain. Files written before the share columns existed (no `holding`) read back
//! with the count taken from `share_holding × repeats`.
//!
//! ```
//! use evolver::screen::table::{parse_csv, split_csv_line};
//! assert_eq!(split_csv_line(r#""lowlow=keep,input=mean-in",tmaze,1"#).unwrap(),
//!     vec!["lowlow=keep,input=mean-in", "tmaze", "1"]);
//! assert!(parse_csv("").is_err());
//! ```

use std::fmt::Write as _;

use snn_arena::Task;
use snn_network::genome::SynapseType;

use super::paper::{share_constraint, UnipolarValue};
use super::{CellSummary, ReadingSummary, PAPER_GEN0_BEST};
use crate::reading::Reading;

/// The columns of `screen.csv`, in order.
pub const COLUMNS: [&str; 20] = [
    "reading",
    "task",
    "synapse",
    "screened",
    "repeats",
    "gen0_best_mean",
    "gen0_best_se",
    "gen0_mean_mean",
    "gen0_mean_se",
    "share_holding",
    "holding",
    "share_lo",
    "share_hi",
    "constraint_lo_026",
    "constraint_hi_026",
    "constraint_lo_076",
    "constraint_hi_076",
    "paper_gen0_best",
    "distance",
    "cells_met",
];

/// `screen.csv` of `rows`: one line per (reading, cell); `cells_met` is the reading's
/// [`ReadingSummary::best_score`] over both tasks.
pub fn csv(rows: &[ReadingSummary]) -> String {
    let mut out = COLUMNS.join(",");
    out.push('\n');
    for row in rows {
        let (score, _) = row.best_score(&[Task::Phototaxis, Task::TMaze]);
        for (cell, paper) in row.cells.iter().zip(PAPER_GEN0_BEST) {
            let (lo, hi) = cell.share_interval();
            let [table, text] =
                UnipolarValue::BOTH.map(|pu| share_constraint(cell.task, cell.synapse, pu));
            let _ = writeln!(
                out,
                "\"{}\",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                row.reading.to_string().replace('"', "\"\""),
                cell.task,
                cell.synapse.as_str(),
                cell.screened,
                cell.repeats,
                cell.best.0,
                cell.best.1,
                cell.mean.0,
                cell.mean.1,
                cell.share,
                cell.holding,
                lo,
                hi,
                table.lo,
                table.hi,
                text.lo,
                text.hi,
                paper.2,
                row.distance(),
                score.met
            );
        }
    }
    out
}

/// Splits one CSV line into its fields: a field in double quotes may hold commas and
/// doubled quotes. A quote left open is refused.
pub fn split_csv_line(line: &str) -> Result<Vec<String>, String> {
    let mut fields = Vec::new();
    let mut chars = line.chars().peekable();
    loop {
        let mut field = String::new();
        if chars.peek() == Some(&'"') {
            chars.next();
            loop {
                match chars.next() {
                    Some('"') if chars.peek() == Some(&'"') => {
                        chars.next();
                        field.push('"');
                    }
                    Some('"') => break,
                    Some(c) => field.push(c),
                    None => return Err("a quoted field is not closed".into()),
                }
            }
        }
        while let Some(&c) = chars.peek() {
            if c == ',' {
                break;
            }
            field.push(c);
            chars.next();
        }
        fields.push(field);
        if chars.next().is_none() {
            return Ok(fields);
        }
    }
}

/// Reads `screen.csv` back into its readings' rows, in the file's order (each reading's six
/// cells in [`PAPER_GEN0_BEST`] order).
pub fn parse_csv(text: &str) -> Result<Vec<ReadingSummary>, String> {
    let mut lines = text.lines();
    let header = split_csv_line(lines.next().ok_or("empty file")?)?;
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("no column `{name}`"))
    };
    // The columns every screen.csv has had; `holding` and after came with the share score.
    let cols: [Result<usize, String>; 10] = std::array::from_fn(|i| col(COLUMNS[i]));
    let [reading, task, synapse, screened, repeats, best, best_se, mean, mean_se, share] = cols;
    let (reading, task, synapse, screened, repeats) =
        (reading?, task?, synapse?, screened?, repeats?);
    let (best, best_se, mean, mean_se, share) = (best?, best_se?, mean?, mean_se?, share?);
    let holding = col("holding").ok();
    let mut out: Vec<ReadingSummary> = Vec::new();
    for (k, line) in lines.enumerate() {
        let bad = |what: &str| format!("line {}: {what}", k + 2);
        let f = split_csv_line(line).map_err(|e| bad(&e))?;
        let field = |i: usize| {
            f.get(i)
                .map(String::as_str)
                .ok_or_else(|| bad("too few fields"))
        };
        let number = |i: usize| -> Result<f64, String> {
            field(i)?.parse().map_err(|_| bad("not a number"))
        };
        let r: Reading = field(reading)?.parse().map_err(|e| bad(&format!("{e}")))?;
        let (t, s): (Task, SynapseType) = (
            field(task)?.parse().map_err(|_| bad("unknown task"))?,
            field(synapse)?
                .parse()
                .map_err(|_| bad("unknown synapse"))?,
        );
        if !PAPER_GEN0_BEST
            .iter()
            .any(|&(pt, ps, _)| (pt, ps) == (t, s))
        {
            return Err(bad("not one of the six cells"));
        }
        let n: usize = field(repeats)?.parse().map_err(|_| bad("repeats"))?;
        let share_value = number(share)?;
        let held = match holding {
            Some(i) => field(i)?.parse().map_err(|_| bad("holding"))?,
            None => (share_value * n as f64).round() as usize,
        };
        let cell = CellSummary {
            task: t,
            synapse: s,
            screened: field(screened)? == "true",
            repeats: n,
            best: (number(best)?, number(best_se)?),
            mean: (number(mean)?, number(mean_se)?),
            share: share_value,
            holding: held,
        };
        match out.last_mut() {
            Some(row) if row.reading == r && row.cells.len() < PAPER_GEN0_BEST.len() => {
                row.cells.push(cell)
            }
            _ => out.push(ReadingSummary {
                reading: r,
                cells: vec![cell],
            }),
        }
    }
    for row in &out {
        let cells: Vec<(Task, SynapseType)> =
            row.cells.iter().map(|c| (c.task, c.synapse)).collect();
        let want: Vec<(Task, SynapseType)> = PAPER_GEN0_BEST.iter().map(|c| (c.0, c.1)).collect();
        if cells != want {
            return Err(format!(
                "reading `{}`: not the six cells in order",
                row.reading
            ));
        }
    }
    Ok(out)
}

/// The letters of a cell: P/T and U/B/C.
pub fn cell_letters(task: Task, synapse: SynapseType) -> String {
    let t = match task {
        Task::Phototaxis => "P",
        Task::TMaze => "T",
    };
    let s = match synapse {
        SynapseType::Unipolar => "U",
        SynapseType::Bipolar => "B",
        SynapseType::Constant => "C",
    };
    format!("{t}{s}")
}

/// A share cell of the table: "29/30 [0.83, 0.99]", in italics when not screened under
/// the reading, bold when its interval meets the constraint under `pu`.
fn share_text(cell: &CellSummary, pu: UnipolarValue) -> String {
    let (lo, hi) = cell.share_interval();
    let text = format!("{}/{} [{lo:.2}, {hi:.2}]", cell.holding, cell.repeats);
    let text = if share_constraint(cell.task, cell.synapse, pu).meets((lo, hi)) {
        format!("**{text}**")
    } else {
        text
    };
    if cell.screened {
        text
    } else {
        format!("*{text}*")
    }
}

/// The screen's markdown: the constraints, then the readings ranked by their share score
/// over `tasks` (nearest the paper's tables first), each cell's share with its Wilson
/// interval, the old best-fitness distance as a last column; then the readings not run.
pub fn markdown(
    rows: &[ReadingSummary],
    not_run: &[Reading],
    repeats: usize,
    tasks: &[Task],
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Generation 0 re-created as the GA makes it ({repeats} repeats × 100 random networks per cell). \
         Each cell: how many first populations hold a phototaxis solver (P) or a controller whose first run \
         reached R1 (T), of the repeats, with the share's Wilson 95 % interval; **bold** where the interval \
         meets the paper's constraint (below; PU under Table 1's 0.26), in italics where the reading cannot \
         change the cell (`spec`'s figures). Ranked by cells met, then by the RMS of the shares' distances \
         to their constraints, under whichever of the paper's two unipolar values (0.26 in Table 1, 0.76 in \
         the text) the reading meets better. The last column is the old distance of the mean best fitness \
         to the paper's first-generation figures (it no longer ranks).\n"
    );
    out.push_str("| constraint |");
    for &(task, synapse, _) in PAPER_GEN0_BEST.iter().filter(|c| tasks.contains(&c.0)) {
        let _ = write!(out, " {} |", cell_letters(task, synapse));
    }
    out.push('\n');
    out.push_str(&"|---".repeat(1 + cells_in(tasks)));
    out.push_str("|\n");
    for pu in UnipolarValue::BOTH {
        let _ = write!(out, "| PU {} |", pu.label());
        for &(task, synapse, _) in PAPER_GEN0_BEST.iter().filter(|c| tasks.contains(&c.0)) {
            let c = share_constraint(task, synapse, pu);
            let _ = write!(out, " {:.2}–{:.2} ({}) |", c.lo, c.hi, c.source);
        }
        out.push('\n');
    }
    out.push('\n');
    let mut sorted: Vec<&ReadingSummary> = rows.iter().collect();
    sorted.sort_by(|a, b| a.best_score(tasks).0.order(&b.best_score(tasks).0));
    out.push_str("| reading | cells met (PU 0.26 / 0.76) | miss |");
    for &(task, synapse, _) in PAPER_GEN0_BEST.iter().filter(|c| tasks.contains(&c.0)) {
        let _ = write!(out, " {} |", cell_letters(task, synapse));
    }
    out.push_str(" best-fitness distance |\n");
    out.push_str(&"|---".repeat(4 + cells_in(tasks)));
    out.push_str("|\n");
    for row in sorted {
        let [table, text] = UnipolarValue::BOTH.map(|pu| row.score(pu, tasks));
        let (best, pu) = row.best_score(tasks);
        let _ = write!(
            out,
            "| `{}` | {} / {} of {} | {:.3} |",
            row.reading, table.met, text.met, table.cells, best.miss
        );
        for cell in row.cells.iter().filter(|c| tasks.contains(&c.task)) {
            let _ = write!(out, " {} |", share_text(cell, pu));
        }
        let _ = writeln!(out, " {:.3} |", row.distance());
    }
    if !not_run.is_empty() {
        out.push_str("\nNot run (they change no generation-0 fitness, only what a study counts): ");
        let names: Vec<String> = not_run.iter().map(|r| format!("`{r}`")).collect();
        out.push_str(&names.join(", "));
        out.push_str(".\n");
    }
    out
}

fn cells_in(tasks: &[Task]) -> usize {
    PAPER_GEN0_BEST
        .iter()
        .filter(|c| tasks.contains(&c.0))
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(reading: &str, holding: [usize; 6]) -> ReadingSummary {
        ReadingSummary {
            reading: reading.parse().unwrap(),
            cells: PAPER_GEN0_BEST
                .iter()
                .zip(holding)
                .map(|(&(task, synapse, paper), held)| CellSummary {
                    task,
                    synapse,
                    screened: true,
                    repeats: 30,
                    best: (paper + 0.5, 12.25),
                    mean: (600.125, 3.0),
                    share: held as f64 / 30.0,
                    holding: held,
                })
                .collect(),
        }
    }

    /// A combined reading (commas in its text) survives the file: what is written reads back
    /// as the same rows, and the ranking puts the reading that meets more constraints first.
    #[test]
    fn screen_csv_round_trips_combined_readings() {
        let rows = vec![
            row("spec", [29, 25, 29, 30, 28, 30]),
            row(
                "lowlow=keep,input=mean-in,coincidence=consecutive",
                [28, 20, 8, 30, 20, 25],
            ),
        ];
        let text = csv(&rows);
        let back = parse_csv(&text).unwrap();
        assert_eq!(back, rows);
        assert_eq!(csv(&back), text);
        let both = [Task::Phototaxis, Task::TMaze];
        let (spec, new) = (rows[0].best_score(&both).0, rows[1].best_score(&both).0);
        assert_eq!((spec.met, new.met), (5, 6), "{spec:?} {new:?}");
        assert!(new.better_than(&spec));
        let md = markdown(&rows, &[], 30, &both);
        let first = md.find("`lowlow=keep,input").unwrap();
        assert!(first < md.find("| `spec`").unwrap(), "{md}");
    }

    /// A file written before the share columns (no `holding`) still reads.
    #[test]
    fn old_screen_files_read_with_the_count_from_the_share() {
        let old = "reading,task,synapse,screened,repeats,gen0_best_mean,gen0_best_se,gen0_mean_mean,gen0_mean_se,share_holding,paper_gen0_best,distance\n";
        let mut text = String::from(old);
        for &(task, synapse, paper) in &PAPER_GEN0_BEST {
            text.push_str(&format!(
                "\"spec\",{task},{},true,30,{paper},1,2,3,0.8333333333333334,{paper},0.6\n",
                synapse.as_str()
            ));
        }
        let rows = parse_csv(&text).unwrap();
        assert_eq!(rows.len(), 1);
        assert!(rows[0].cells.iter().all(|c| c.holding == 25));
        assert!(split_csv_line("\"open,x").is_err());
        assert_eq!(split_csv_line("\"a\"\"b\",c").unwrap(), vec!["a\"b", "c"]);
    }
}
