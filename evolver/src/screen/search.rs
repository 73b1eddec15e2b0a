//! A search of the readings' space with the screen's score ([`super::ReadingSummary::score`]),
//! not a one-at-a-time table: best-improvement local search (steepest ascent) from `spec`.
//!
//! At each step every *neighbour* of the current reading is scored: every reading that
//! differs from it in one option (any other value of any key that can change the cells
//! searched, back to `spec`'s value included). The best neighbour becomes the current
//! reading if it scores strictly better; otherwise the search stops at a local optimum (or
//! after `max_steps`). Why this and not greedy forward selection: forward selection never
//! takes a change back, while options interact (a `lowlow` value that helps alone may hurt
//! beside an input rule); steepest ascent can undo, and each step costs what a forward
//! selection step costs (one screen of the ≈ 20 neighbours). An exhaustive search of the
//! ≈ 10⁵ combinations is out of reach at minutes a reading.
//!
//! Pure: the caller scores readings (the screen, in the binary) and this module decides
//! the next ones and keeps the path.
//!
//! ```
//! use snn_arena::Task;
//! use evolver::reading::Reading;
//! use evolver::screen::search::neighbours;
//! let n = neighbours(&Reading::spec(), &[Task::Phototaxis]);
//! assert!(n.iter().all(|r| r.changed_keys().len() == 1));
//! assert!(n.iter().all(|r| !r.gen0_tasks().is_empty()));
//! ```

use std::fmt::Write as _;

use snn_arena::Task;

use super::{ReadingSummary, Score};
use crate::reading::Reading;

/// Every reading one option away from `current`, over the options that can change a
/// generation-0 cell of `tasks`, in key then value order.
pub fn neighbours(current: &Reading, tasks: &[Task]) -> Vec<Reading> {
    let mut out = Vec::new();
    for key in Reading::keys() {
        if !key.effect.tasks().iter().any(|t| tasks.contains(t)) {
            continue;
        }
        for value in key.values() {
            if value == key.value_in(current) {
                continue;
            }
            if let Some(r) = key.with(current, value) {
                out.push(r);
            }
        }
    }
    out
}

/// One step of the search's path.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// 0 for the start (`spec`).
    pub step: usize,
    /// The reading after the step.
    pub reading: Reading,
    /// The option changed (`key=value`), none at the start.
    pub changed: Option<String>,
    /// Its score over the searched cells.
    pub score: Score,
    /// Its summary (cells with their shares and intervals).
    pub summary: ReadingSummary,
    /// Neighbours scored to take this step.
    pub tried: usize,
}

/// Where the search is: the path so far and whether it has stopped.
#[derive(Debug, Clone)]
pub struct Search {
    /// The cells' tasks searched.
    pub tasks: Vec<Task>,
    /// The steps taken, the start first.
    pub path: Vec<Step>,
    /// The search stopped (no neighbour scored better, or the step budget is spent).
    pub stopped: Option<&'static str>,
    max_steps: usize,
}

impl Search {
    /// A search over the cells of `tasks` from the start `start` (scored), at most
    /// `max_steps` steps.
    pub fn new(tasks: &[Task], start: ReadingSummary, max_steps: usize) -> Search {
        let score = start.best_score(tasks).0;
        Search {
            tasks: tasks.to_vec(),
            path: vec![Step {
                step: 0,
                reading: start.reading,
                changed: None,
                score,
                summary: start,
                tried: 0,
            }],
            stopped: (max_steps == 0).then_some("the step budget is 0"),
            max_steps,
        }
    }

    /// The current reading.
    pub fn current(&self) -> &Step {
        self.path.last().expect("the path holds the start")
    }

    /// The readings to score for the next step (none once stopped).
    pub fn candidates(&self) -> Vec<Reading> {
        if self.stopped.is_some() {
            return Vec::new();
        }
        neighbours(&self.current().reading, &self.tasks)
    }

    /// Takes the step given the scored candidates: moves to the best if it beats the
    /// current reading (ties: the first in candidate order), else stops.
    pub fn advance(&mut self, scored: Vec<ReadingSummary>) {
        let tried = scored.len();
        let best = scored
            .into_iter()
            .map(|s| (s.best_score(&self.tasks).0, s))
            .reduce(|a, b| if b.0.better_than(&a.0) { b } else { a });
        let current = self.current().clone();
        match best {
            Some((score, summary)) if score.better_than(&current.score) => {
                let changed = summary
                    .reading
                    .changed_keys()
                    .into_iter()
                    .chain(current.reading.changed_keys())
                    .find(|k| k.value_in(&summary.reading) != k.value_in(&current.reading))
                    .map(|k| format!("{}={}", k.name, k.value_in(&summary.reading)));
                self.path.push(Step {
                    step: current.step + 1,
                    reading: summary.reading,
                    changed,
                    score,
                    summary,
                    tried,
                });
                if self.path.len() > self.max_steps {
                    self.stopped = Some("the step budget is spent");
                }
            }
            _ => self.stopped = Some("no neighbour scores better: a local optimum"),
        }
    }

    /// The path as a markdown table: each step, the change, the score (cells met and miss)
    /// and each searched cell's share with its Wilson interval.
    pub fn markdown(&self) -> String {
        let mut out =
            String::from("| step | change | reading | neighbours scored | cells met | miss |");
        let cells: Vec<String> = self
            .current()
            .summary
            .cells
            .iter()
            .filter(|c| self.tasks.contains(&c.task))
            .map(|c| super::table::cell_letters(c.task, c.synapse))
            .collect();
        for c in &cells {
            let _ = write!(out, " {c} |");
        }
        out.push('\n');
        out.push_str(&"|---".repeat(6 + cells.len()));
        out.push_str("|\n");
        for s in &self.path {
            let _ = write!(
                out,
                "| {} | {} | `{}` | {} | {} of {} | {:.3} |",
                s.step,
                s.changed
                    .as_deref()
                    .map_or("start".to_owned(), |c| format!("`{c}`")),
                s.reading,
                s.tried,
                s.score.met,
                s.score.cells,
                s.score.miss
            );
            for c in s
                .summary
                .cells
                .iter()
                .filter(|c| self.tasks.contains(&c.task))
            {
                let (lo, hi) = c.share_interval();
                let _ = write!(out, " {}/{} [{lo:.2}, {hi:.2}] |", c.holding, c.repeats);
            }
            out.push('\n');
        }
        if let Some(why) = self.stopped {
            let _ = writeln!(out, "\nStopped: {why}.");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::screen::{CellSummary, PAPER_GEN0_BEST};

    fn summary(reading: Reading, holding: [usize; 3]) -> ReadingSummary {
        ReadingSummary {
            reading,
            cells: PAPER_GEN0_BEST
                .iter()
                .enumerate()
                .map(|(i, &(task, synapse, _))| {
                    let held = if i < 3 { holding[i] } else { 30 };
                    CellSummary {
                        task,
                        synapse,
                        screened: true,
                        repeats: 30,
                        best: (0.0, 0.0),
                        mean: (0.0, 0.0),
                        share: held as f64 / 30.0,
                        holding: held,
                    }
                })
                .collect(),
        }
    }

    /// Neighbours change one option of the current reading, may take a change back, and
    /// leave out the options that cannot change the searched cells.
    #[test]
    fn neighbours_are_one_option_away() {
        let current: Reading = "lowlow=keep".parse().unwrap();
        let n = neighbours(&current, &[Task::Phototaxis]);
        assert!(n.contains(&Reading::spec()), "back to spec's lowlow");
        assert!(n.contains(&"lowlow=keep,input=mean-in".parse().unwrap()));
        assert!(
            !n.iter().any(|r| r.to_string().contains("bulb")),
            "T-maze only"
        );
        assert!(
            !n.iter().any(|r| r.to_string().contains("solved")),
            "no gen-0 effect"
        );
        for r in &n {
            let differ = Reading::keys()
                .iter()
                .filter(|k| k.value_in(r) != k.value_in(&current))
                .count();
            assert_eq!(differ, 1, "{r}");
        }
    }

    /// The search moves to a strictly better neighbour, names the change, and stops when
    /// none is better.
    #[test]
    fn the_search_climbs_and_stops_at_a_local_optimum() {
        let tasks = [Task::Phototaxis];
        let mut s = Search::new(&tasks, summary(Reading::spec(), [29, 25, 29]), 5);
        let better: Reading = "lowlow=keep".parse().unwrap();
        let worse: Reading = "lowlow=stop".parse().unwrap();
        s.advance(vec![
            summary(worse, [10, 30, 30]),
            summary(better, [28, 24, 20]),
        ]);
        assert_eq!(s.current().reading, better);
        assert_eq!(s.current().changed.as_deref(), Some("lowlow=keep"));
        assert_eq!(s.current().score.met, 3);
        s.advance(vec![summary(Reading::spec(), [29, 25, 29])]);
        assert_eq!(s.path.len(), 2);
        assert!(s.stopped.unwrap().contains("local optimum"));
        assert!(s.candidates().is_empty());
        let md = s.markdown();
        assert!(md.contains("`lowlow=keep`") && md.contains("28/30"), "{md}");
    }
}
