//! READINGS.md (issue 9, part 4): which readings of the paper make which of its claims hold.
//!
//! It puts side by side the `spec` study (results/) and each study run under another
//! reading (results/readings/<name>/): their first-generation figures against the paper's
//! constraints of its tables (the screen's score, [`evolver::screen::paper`]), every claim of the
//! paper's Tables 1–4 text with its verdict, t and p ([`claim_verdicts`]), the headline
//! (unipolar solves in significantly fewer generations than both others, in both tasks),
//! and a conclusion written from those verdicts. A study that is not finished is shown with
//! its run count and its verdicts marked preliminary.
//!
//! Pure: studies come in as parsed runs, the screen as its CSV text; the `readings`
//! command reads the folders and writes the file.

use std::fmt::Write as _;

use snn_arena::Task;
use snn_network::genome::SynapseType;

use super::paper::{Claim, CLAIMS};
use super::tables::{cannot_be_tested, claim_verdicts, num, pval, Verdict, ALPHA, MIN_SOLVED};
use super::Metric;
use crate::censored::SolveComparison;
use crate::fingerprint::StudyFingerprints;
pub use crate::study::Study;
use evolver::screen::paper::{share_constraint, UnipolarValue};
use evolver::screen::{table, ReadingSummary, PAPER_GEN0_BEST};

/// The headline's four comparisons: unipolar's generations to solve against bipolar's and
/// constant's, in Table 1 (phototaxis) and Table 3 (T-maze).
pub fn is_headline(claim: &Claim) -> bool {
    claim.metric == Metric::GensToSolve
        && claim.a == SynapseType::Unipolar
        && (claim.table == 1 || claim.table == 3)
        && claim.b != SynapseType::Unipolar
}

fn cell_name(task: Task, synapse: SynapseType) -> String {
    let t = if task == Task::Phototaxis { "P" } else { "T" };
    let s = match synapse {
        SynapseType::Unipolar => "U",
        SynapseType::Bipolar => "B",
        SynapseType::Constant => "C",
    };
    format!("{t}{s}")
}

fn verdict_cell(v: Option<&Verdict>) -> String {
    let Some(v) = v else {
        return "—".into();
    };
    let word = match v.holds {
        Some(true) => "**holds**",
        Some(false) => "does not hold",
        None => "cannot be tested",
    };
    let cell = match v.test {
        Some(t) => format!("{word} (t = {:.2}, p = {})", t.t, pval(t.p_value)),
        None if v.too_few() => cannot_be_tested(v.n.0, v.n.1),
        None => word.into(),
    };
    match &v.every_run {
        Some(c) => format!("{cell}; every run: {}", every_run_short(c, &v.claim)),
        None => cell,
    }
}

/// The tests of a generations-to-solve claim with every run, short: "log-rank p = 0.126 (B
/// sooner), Fisher p = 0.254".
fn every_run_short(c: &SolveComparison, claim: &Claim) -> String {
    let log_rank = c.log_rank.map_or("no solve".into(), |t| {
        let sooner = if t.first_sooner() { claim.a } else { claim.b };
        let letter = &cell_name(Task::Phototaxis, sooner)[1..];
        format!("{} ({letter} sooner)", pval(t.p_value))
    });
    format!("log-rank p = {log_rank}, Fisher p = {}", pval(c.fisher_p))
}

/// A mean over the solved runs, "—" over none.
fn solved_mean(mean: f64, n: usize) -> String {
    if n == 0 {
        "—".into()
    } else {
        num(mean)
    }
}

fn claim_text(c: &Claim) -> String {
    let task = if c.table <= 2 { "P" } else { "T" };
    let relation = match c.relation {
        super::paper::Relation::Better => ">",
        super::paper::Relation::NoDifference => "≈",
    };
    let short = |s: SynapseType| cell_name(Task::Phototaxis, s)[1..].to_owned();
    format!(
        "T{} {task} {}: {} {relation} {}",
        c.table,
        c.metric.label(),
        short(c.a),
        short(c.b)
    )
}

/// A screen's rows and the folder they were read from (named in READINGS.md).
#[derive(Debug, Clone, Copy)]
pub struct Screen<'a> {
    /// The screen's folder as the user gave it, e.g. `results/readings/screen-30`.
    pub folder: &'a str,
    /// Its `screen.csv` ([`evolver::screen::table::parse_csv`]), one row per reading.
    pub rows: &'a [ReadingSummary],
}

/// READINGS.md: the screen (if given), then every study against the paper: generation 0,
/// evolvability ([`crate::evolvability`]), the T-maze ordering ([`crate::ordering`]), the plasticity fingerprint of its final bests
/// (`fingerprints`, [`crate::fingerprint`]; the section is left out when empty), the claims.
pub fn markdown(
    studies: &[Study<'_>],
    screen: Option<Screen<'_>>,
    fingerprints: &[StudyFingerprints<'_>],
) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Which readings of the paper make which of its claims hold\n\n\
         Written by `evolver_node readings`. MODEL.md's choices are the reading `spec`; every \
         other reading changes one or more of the choices the paper leaves open \
         (docs/model-notes/readings.md has each option, with the sentence of the paper it \
         reads). Cells: phototaxis (P) and T-maze (T) × unipolar (U), bipolar (B), constant \
         (C). Generation 0 is measured by what the paper's tables fix about it: the share of \
         first populations that hold a phototaxis solver (Table 1's generations to solve) or a \
         controller reaching R1 (Table 3's), against the constraints derived in \
         docs/model-notes/readings.md (\"The instrument\"), under both of the paper's unipolar \
         phototaxis values (Table 1's 0.26, the text's 0.76). Distance, kept as a column: the \
         root mean square over the six cells of (generation 0's mean best here − the paper's \
         first-generation figure) / the paper's.\n"
    );
    if let Some(screen) = screen {
        screen_section(&mut out, screen);
    }
    studies_section(&mut out, studies);
    crate::evolvability::section(&mut out, studies);
    crate::ordering::section(&mut out, studies);
    if !fingerprints.is_empty() {
        crate::fingerprint::section(&mut out, fingerprints);
    }
    claims_section(&mut out, studies);
    conclusion(&mut out, studies, screen.map(|s| s.rows));
    out
}

fn screen_section(out: &mut String, Screen { folder, rows }: Screen<'_>) {
    let repeats = rows.first().map_or(0, |r| r.cells[0].repeats);
    let _ = writeln!(
        out,
        "## The screen: generation 0 under each reading\n\n`{folder}/`. {}",
        table::markdown(rows, &[], repeats, &BOTH_TASKS)
    );
}

/// The six cells' tasks.
const BOTH_TASKS: [Task; 2] = [Task::Phototaxis, Task::TMaze];

fn studies_section(out: &mut String, studies: &[Study<'_>]) {
    let _ = writeln!(
        out,
        "## The studies\n\n\
         Each is the paper's study (30 repeats × 3 synapse types × 2 tasks, §9 sizes) under \
         one reading, or a pilot (fewer repeats, tasks or generations: shown here and under \
         evolvability and plasticity, left out of the claims): generation 0's first populations holding a solver / an R1-reacher, \
         the cells whose share meets the tables' constraint (PU 0.26 / 0.76), and generation \
         0's mean best fitness from its runs.\n"
    );
    let mut header = "| study | reading | runs | cells met | distance |".to_owned();
    let mut rule = "|---|---|---|---|---|".to_owned();
    for &(task, synapse, _) in PAPER_GEN0_BEST.iter() {
        let _ = write!(header, " {} |", cell_name(task, synapse));
        rule.push_str("---|");
    }
    let _ = writeln!(out, "{header}\n{rule}");
    let mut paper = "| **paper** | | | 6 / 6 | 0 |".to_owned();
    for &(t, s, p) in PAPER_GEN0_BEST.iter() {
        let [a, b] = UnipolarValue::BOTH.map(|pu| share_constraint(t, s, pu));
        let range = |c: evolver::screen::paper::ShareConstraint| {
            format!("{:.0}–{:.0}/30", c.lo * 30.0, c.hi * 30.0)
        };
        let shares = if a == b {
            range(a)
        } else {
            format!("{} or {}", range(a), range(b))
        };
        let _ = write!(paper, " {shares}; {p} |");
    }
    let _ = writeln!(out, "{paper}");
    for s in studies {
        let distance = s.gen0_distance().map_or("—".into(), |d| format!("{d:.3}"));
        let cells: Vec<String> = s
            .gen0_best()
            .iter()
            .zip(s.gen0_holding())
            .map(|(b, (k, n))| b.map_or("—".into(), |b| format!("{k}/{n}; {b:.0}")))
            .collect();
        let [met_table, met_text] = s.gen0_cells_met();
        let runs = match (s.complete(), s.pilot) {
            (true, false) => format!("{} (complete)", s.runs.len()),
            (false, false) => format!("{} of {} (not finished)", s.runs.len(), s.planned),
            (true, true) => format!("{} (pilot, complete)", s.runs.len()),
            (false, true) => format!("{} of {} (pilot, not finished)", s.runs.len(), s.planned),
        };
        let _ = writeln!(
            out,
            "| `{}` | `{}` | {runs} | {met_table} / {met_text} | {distance} | {} |",
            s.name,
            s.reading,
            cells.join(" | ")
        );
    }
    out.push('\n');
}

fn claims_section(out: &mut String, studies: &[Study<'_>]) {
    let studies: Vec<&Study<'_>> = studies.iter().filter(|s| !s.pilot).collect();
    let _ = writeln!(
        out,
        "## The paper's claims, study by study\n\n\
         Each claim of the Results text about Tables 1–4 (P: phototaxis, T: T-maze; `>`: \
         significantly better or higher, `≈`: not significantly different), tested as in \
         REPORT.md (two-tailed Student's t-test, p < 0.05; generations to solve only where at \
         least {MIN_SOLVED} runs solved on each side, and beside it the tests that count every \
         run: the log-rank test of the Kaplan–Meier curves, a run never solved censored at its \
         last generation, and Fisher's exact test on the counts of solved runs). The \
         headline's four comparisons are in bold. A study that is not finished has fewer \
         repeats: its verdicts are preliminary.\n"
    );
    let mut header = "| claim |".to_owned();
    let mut rule = "|---|".to_owned();
    for s in &studies {
        let _ = write!(header, " `{}` (n ≈ {}) |", s.name, s.repeats());
        rule.push_str("---|");
    }
    let _ = writeln!(out, "{header}\n{rule}");
    let verdicts: Vec<Vec<Verdict>> = studies
        .iter()
        .map(|s| claim_verdicts(s.runs, s.synapses))
        .collect();
    for claim in CLAIMS {
        let text = claim_text(claim);
        let text = if is_headline(claim) {
            format!("**{text}**")
        } else {
            text
        };
        let cells: Vec<String> = verdicts
            .iter()
            .map(|vs| verdict_cell(vs.iter().find(|v| v.claim == *claim)))
            .collect();
        let _ = writeln!(out, "| {text} | {} |", cells.join(" | "));
    }
    let mut held = "| claims that hold |".to_owned();
    for vs in &verdicts {
        let n = vs.iter().filter(|v| v.holds == Some(true)).count();
        let _ = write!(held, " {n} of {} |", vs.len());
    }
    let _ = writeln!(out, "{held}\n");
}

fn headline_holds(verdicts: &[Verdict]) -> (usize, usize) {
    let head: Vec<&Verdict> = verdicts.iter().filter(|v| is_headline(&v.claim)).collect();
    (
        head.iter().filter(|v| v.holds == Some(true)).count(),
        head.len(),
    )
}

fn conclusion(out: &mut String, studies: &[Study<'_>], screen: Option<&[ReadingSummary]>) {
    let _ = writeln!(out, "## Conclusion\n");
    let _ = writeln!(
        out,
        "- **The paper's own statements that cannot hold together.** (1) Unipolar phototaxis \
         generations to solve are 0.26 (1.28) in Table 1 and 0.76 (1.28) in the text: 30 integer \
         values with the first fit only 28 first populations holding a solver, with the second \
         13 to 21. (2) The T-maze text says no first population holds even a partial solution \
         (every fitness 8000), but with equal roulette weights a run then waits for a random \
         network to reach R1, which Table 3's solve times (12.47, 47.93 and 27.73 generations) \
         allow only if at least 65 %, 35 % and 47 % of first populations hold an R1-reacher \
         (docs/model-notes/readings.md, \"The instrument\"). No reading can meet both halves \
         of either pair; the screen scores the tables' halves (both unipolar values)."
    );
    if let Some(rows) = screen {
        let spec = rows.iter().find(|r| r.reading.is_spec());
        let best = rows.iter().min_by(|a, b| {
            a.best_score(&BOTH_TASKS)
                .0
                .order(&b.best_score(&BOTH_TASKS).0)
        });
        if let (Some(spec), Some(best)) = (spec, best) {
            let (b, bpu) = best.best_score(&BOTH_TASKS);
            let (sp, spu) = spec.best_score(&BOTH_TASKS);
            let missed: Vec<String> = best
                .cells
                .iter()
                .filter(|c| !share_constraint(c.task, c.synapse, bpu).meets(c.share_interval()))
                .map(|c| {
                    format!(
                        "{} ({}/{})",
                        cell_name(c.task, c.synapse),
                        c.holding,
                        c.repeats
                    )
                })
                .collect();
            let _ = writeln!(
                out,
                "- **Generation 0 against the tables.** The screen's best reading, `{}`, meets {} \
                 of 6 constraints (PU {}; RMS miss {:.3}){}; `spec` meets {} (PU {}; miss {:.3}).",
                best.reading,
                b.met,
                bpu.label(),
                b.miss,
                if missed.is_empty() {
                    String::new()
                } else {
                    format!(", missing {}", missed.join(", "))
                },
                sp.met,
                spu.label(),
                sp.miss
            );
        }
    }
    for s in studies.iter().filter(|s| !s.pilot) {
        let verdicts = claim_verdicts(s.runs, s.synapses);
        let (held, of) = headline_holds(&verdicts);
        let all = verdicts.iter().filter(|v| v.holds == Some(true)).count();
        let head = if held == of && of > 0 {
            "the headline **holds**".to_owned()
        } else {
            format!("the headline does not hold ({held} of its {of} comparisons hold)")
        };
        let status = if s.complete() {
            String::new()
        } else {
            format!(
                " — preliminary: {} of {} runs (≈ {} repeats per cell)",
                s.runs.len(),
                s.planned,
                s.repeats()
            )
        };
        let [met_table, met_text] = s.gen0_cells_met();
        let (evolvable, cells) = crate::evolvability::cells_met(s.runs);
        let gen0 = format!(
            "generation 0 meets {met_table} (PU 0.26) / {met_text} (PU 0.76) of 6 constraints, \
             evolvability {evolvable} of {cells}; "
        );
        let _ = writeln!(
            out,
            "- **`{}`** (`{}`): {gen0}{head}; {all} of {} claims hold{status}.",
            s.name,
            s.reading,
            verdicts.len()
        );
        for v in verdicts.iter().filter(|v| is_headline(&v.claim)) {
            let mut line = match v.test {
                Some(t) => format!(
                    "{} vs {} (t = {:.2}, p = {})",
                    num(v.means.0),
                    num(v.means.1),
                    t.t,
                    pval(t.p_value)
                ),
                None if v.too_few() => format!(
                    "{} vs {} over the solved runs, t-test {}",
                    solved_mean(v.means.0, v.n.0),
                    solved_mean(v.means.1, v.n.1),
                    cannot_be_tested(v.n.0, v.n.1)
                ),
                None => "cannot be tested: no variance".into(),
            };
            if let Some(c) = &v.every_run {
                line.push_str(&format!("; every run: {}", every_run_short(c, &v.claim)));
            }
            let _ = writeln!(out, "  - {}: {line}", claim_text(&v.claim));
        }
    }
    across_studies(out, studies);
    out.push('\n');
}

/// The last bullet: the headline's four comparisons over every complete study, counted by
/// the test that takes every run (the log-rank test at p < 0.05), so that a study where few
/// runs solve still counts.
fn across_studies(out: &mut String, studies: &[Study<'_>]) {
    let complete: Vec<&Study<'_>> = studies
        .iter()
        .filter(|s| !s.pilot && s.complete())
        .collect();
    if complete.is_empty() {
        return;
    }
    let verdicts: Vec<Vec<Verdict>> = complete
        .iter()
        .map(|s| claim_verdicts(s.runs, s.synapses))
        .collect();
    let holds = verdicts
        .iter()
        .filter(|vs| {
            let (held, of) = headline_holds(vs);
            held == of && of > 0
        })
        .count();
    let mut parts = Vec::new();
    let headline: Vec<&Claim> = verdicts[0]
        .iter()
        .map(|v| &v.claim)
        .filter(|c| is_headline(c))
        .collect();
    for claim in headline {
        let (mut sooner, mut later) = (0, 0);
        for vs in &verdicts {
            let Some(c) = vs
                .iter()
                .find(|v| v.claim == *claim)
                .and_then(|v| v.every_run.as_ref())
            else {
                continue;
            };
            let significant = c.log_rank.filter(|t| t.p_value < ALPHA);
            match significant {
                Some(t) if t.first_sooner() => sooner += 1,
                Some(_) => later += 1,
                None => {}
            }
        }
        let short = |s: SynapseType| cell_name(Task::Phototaxis, s)[1..].to_owned();
        parts.push(format!(
            "{}: {} sooner in {sooner}, {} sooner in {later}, no difference in {}",
            claim_text(claim),
            short(claim.a),
            short(claim.b),
            complete.len() - sooner - later
        ));
    }
    let _ = writeln!(
        out,
        "- **Over the {} complete studies**: the headline holds in {holds}. By the log-rank \
         test of every run (p < {ALPHA}): {}.",
        complete.len(),
        parts.join("; ")
    );
}

#[cfg(test)]
mod tests;
