//! Which runs of a plan one `replicate` process makes: all of them, a list of indices
//! (`--runs 0-9,20`), a shard (`--shard K/N`: the K-th of N contiguous blocks), or the block
//! of a job-array task (index i with M runs per task: runs i·M … i·M+M−1).
//!
//! Pure: the array index is handed in by the caller (the command reads it from the
//! environment). Indices are positions in [`ReplicationConfig::plan`]; they are stable for a
//! given config, so every process of a study agrees on them.
//!
//! ```
//! use evolver::replicate::{RunList, Selection, Shard};
//! let runs: RunList = "0-2,7".parse().unwrap();
//! assert_eq!(Selection::Runs(runs).indices(180).unwrap(), [0, 1, 2, 7]);
//! let shard: Shard = "1/4".parse().unwrap();
//! assert_eq!(Selection::Shard(shard).indices(10).unwrap(), [2, 3, 4]);
//! assert_eq!(Selection::Block { index: 2, per: 3 }.indices(8).unwrap(), [6, 7]);
//! ```
//!
//! [`ReplicationConfig::plan`]: super::ReplicationConfig::plan

use std::ops::RangeInclusive;
use std::str::FromStr;

use crate::EvolverError;

/// A list of run indices and inclusive ranges, `0-9,20,30-35`, in any order; duplicates are
/// allowed and count once.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunList {
    text: String,
    ranges: Vec<RangeInclusive<usize>>,
}

impl FromStr for RunList {
    type Err = EvolverError;

    fn from_str(text: &str) -> Result<RunList, EvolverError> {
        let bad = |problem: &str| EvolverError::Selection {
            option: "--runs",
            text: text.to_owned(),
            problem: format!("{problem}; expected indices and ranges like 0-9,20"),
        };
        let number = |part: &str| {
            part.trim()
                .parse::<usize>()
                .map_err(|_| bad(&format!("`{}` is not a run index", part.trim())))
        };
        let mut ranges = Vec::new();
        for item in text.split(',') {
            if item.trim().is_empty() {
                return Err(bad("an empty item"));
            }
            let range = match item.split_once('-') {
                Some((a, b)) => {
                    let (a, b) = (number(a)?, number(b)?);
                    if a > b {
                        return Err(bad(&format!("the range {a}-{b} goes down")));
                    }
                    a..=b
                }
                None => {
                    let a = number(item)?;
                    a..=a
                }
            };
            ranges.push(range);
        }
        Ok(RunList {
            text: text.to_owned(),
            ranges,
        })
    }
}

impl std::fmt::Display for RunList {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// Shard K of N (`K/N`, 0 ≤ K < N): the K-th of N contiguous, nearly equal blocks of the plan
/// (block sizes differ by one at most).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, from 0.
    pub k: usize,
    /// How many shards.
    pub n: usize,
}

impl FromStr for Shard {
    type Err = EvolverError;

    fn from_str(text: &str) -> Result<Shard, EvolverError> {
        let bad = |problem: String| EvolverError::Selection {
            option: "--shard",
            text: text.to_owned(),
            problem,
        };
        let parsed = text
            .split_once('/')
            .and_then(|(k, n)| Some((k.trim().parse().ok()?, n.trim().parse().ok()?)));
        let Some((k, n)) = parsed else {
            return Err(bad("expected K/N, e.g. 0/4 (shard K of N, K from 0)".into()));
        };
        if n == 0 {
            return Err(bad("N must be at least 1".into()));
        }
        if k >= n {
            return Err(bad(format!(
                "K counts from 0 and must be below N: 0/{n} to {}/{n}",
                n - 1
            )));
        }
        Ok(Shard { k, n })
    }
}

/// The runs one process makes.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum Selection {
    /// The whole plan.
    #[default]
    All,
    /// The listed indices.
    Runs(RunList),
    /// One shard of the plan.
    Shard(Shard),
    /// Job-array task `index` of a study cut into blocks of `per` runs.
    Block {
        /// The array index, from 0.
        index: usize,
        /// Runs per array task, at least 1.
        per: usize,
    },
}

impl Selection {
    /// The selected plan indices, ascending and distinct, for a plan of `len` runs; an index
    /// beyond the plan is an error that gives the valid range.
    pub fn indices(&self, len: usize) -> Result<Vec<usize>, EvolverError> {
        let valid = if len == 0 {
            "the plan is empty".to_owned()
        } else {
            format!("the plan has {len} runs, 0-{}", len - 1)
        };
        match self {
            Selection::All => Ok((0..len).collect()),
            Selection::Runs(list) => {
                let mut out: Vec<usize> = Vec::new();
                for r in &list.ranges {
                    if *r.end() >= len {
                        return Err(EvolverError::Selection {
                            option: "--runs",
                            text: list.text.clone(),
                            problem: format!("run {} is beyond the plan: {valid}", r.end()),
                        });
                    }
                    out.extend(r.clone());
                }
                out.sort_unstable();
                out.dedup();
                Ok(out)
            }
            Selection::Shard(Shard { k, n }) => {
                if *n > len {
                    return Err(EvolverError::Selection {
                        option: "--shard",
                        text: format!("{k}/{n}"),
                        problem: format!("more shards than runs: {valid}"),
                    });
                }
                Ok((k * len / n..(k + 1) * len / n).collect())
            }
            Selection::Block { index, per } => {
                let start = index.saturating_mul(*per);
                if *per == 0 || start >= len {
                    let tasks = if *per == 0 { 0 } else { len.div_ceil(*per) };
                    return Err(EvolverError::Selection {
                        option: "array index",
                        text: index.to_string(),
                        problem: format!(
                            "with {per} runs per task it starts at run {start}, beyond the plan: \
                             {valid}, array indices 0-{}",
                            tasks.saturating_sub(1)
                        ),
                    });
                }
                Ok((start..(start + per).min(len)).collect())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem(e: EvolverError) -> String {
        e.to_string()
    }

    #[test]
    fn lists_and_ranges_parse_sort_and_dedupe() {
        let list: RunList = "20, 0-3,2-4".parse().unwrap();
        assert_eq!(
            Selection::Runs(list).indices(180).unwrap(),
            [0, 1, 2, 3, 4, 20]
        );
        let all: RunList = "0-179".parse().unwrap();
        assert_eq!(Selection::Runs(all).indices(180).unwrap().len(), 180);
    }

    #[test]
    fn malformed_lists_say_what_is_expected() {
        for (text, says) in [
            ("5-2", "goes down"),
            ("a", "`a` is not a run index"),
            ("1,,2", "empty item"),
            ("-3", "`` is not a run index"),
            ("1-2-3", "`2-3` is not a run index"),
        ] {
            let e = problem(text.parse::<RunList>().unwrap_err());
            assert!(e.contains(says) && e.contains("like 0-9,20"), "{text}: {e}");
        }
    }

    #[test]
    fn runs_beyond_the_plan_give_the_valid_range() {
        let list: RunList = "3,500".parse().unwrap();
        let e = problem(Selection::Runs(list).indices(180).unwrap_err());
        assert_eq!(
            e,
            "--runs `3,500`: run 500 is beyond the plan: the plan has 180 runs, 0-179"
        );
    }

    /// Shards are contiguous, cover the plan exactly once and differ in size by one at most.
    #[test]
    fn shards_partition_the_plan() {
        for (len, n) in [(180, 7), (18, 18), (5, 2), (1, 1)] {
            let mut all = Vec::new();
            let mut sizes = Vec::new();
            for k in 0..n {
                let part = Selection::Shard(Shard { k, n }).indices(len).unwrap();
                sizes.push(part.len());
                all.extend(part);
            }
            assert_eq!(all, (0..len).collect::<Vec<_>>(), "{len} in {n}");
            let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
            assert!(hi - lo <= 1, "{sizes:?}");
        }
    }

    #[test]
    fn bad_shards_are_refused() {
        let e = problem("3/2".parse::<Shard>().unwrap_err());
        assert_eq!(
            e,
            "--shard `3/2`: K counts from 0 and must be below N: 0/2 to 1/2"
        );
        assert!(problem("1/0".parse::<Shard>().unwrap_err()).contains("at least 1"));
        assert!(problem("2".parse::<Shard>().unwrap_err()).contains("expected K/N"));
        let e = problem(
            Selection::Shard("0/200".parse().unwrap())
                .indices(180)
                .unwrap_err(),
        );
        assert!(
            e.contains("more shards than runs: the plan has 180 runs, 0-179"),
            "{e}"
        );
    }

    /// Array task i with M runs per task makes runs i·M … i·M+M−1, the last one cut at the
    /// plan's end; an index past the end says which indices exist.
    #[test]
    fn array_blocks() {
        let block = |index, per| Selection::Block { index, per }.indices(18);
        assert_eq!(block(0, 1).unwrap(), [0]);
        assert_eq!(block(17, 1).unwrap(), [17]);
        assert_eq!(block(2, 4).unwrap(), [8, 9, 10, 11]);
        assert_eq!(block(4, 4).unwrap(), [16, 17]);
        let e = problem(block(5, 4).unwrap_err());
        assert!(
            e.contains("starts at run 20") && e.contains("0-17, array indices 0-4"),
            "{e}"
        );
        assert!(problem(block(0, 0).unwrap_err()).contains("with 0 runs per task"));
    }
}
