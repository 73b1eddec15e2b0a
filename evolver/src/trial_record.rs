//! The MCAP metadata records of a trial bag as types, each with one (de)serialisation (an
//! MCAP metadata record is a map of strings to strings):
//! - [`TrialHeader`], record `trial_header`: what the evaluation is (task, synapse, seeds,
//!   source, robot step), written and flushed when a recording starts;
//! - [`TrialRecord`], record `trial`: the header's fields plus the outcome (fitness, solved,
//!   run counts, `complete`, `stopped_by`), written when the recording ends;
//! - [`RunsRecord`], record `runs`: one [`RunRecord`] per run, keys `<run>.<field>`;
//! - [`Wear`], record `wear`: the network's wear over the evaluation (each synapse's
//!   switches or steps, their total, maximum, Gini coefficient, the busiest 10 %'s share and
//!   the projected life), only in a bag recorded with wear counted (`record --wear`):
//!   a bag without it is as before.
//!
//! The recorder ([`evolver_record::bag_recorder`]), the recovery ([`evolver_record::bag_recovery`]) and
//! replay read and write these records through these types only. Numbers are written as
//! Rust prints them (`f64` with `{:?}`: round-trip exact, `NaN` for none), booleans as
//! `true`/`false`.
//!
//! ```
//! use evolver::trial_record::{RunsRecord, TrialRecord, RUNS, TRIAL};
//! let bag = std::path::Path::new("../bags/tmaze_unipolar");
//! let meta = snn_bag::BagReader::open(bag).unwrap().metadata().unwrap();
//! let (trial_map, runs_map) = (&meta[TRIAL], &meta[RUNS]);
//! let trial = TrialRecord::from_record(trial_map).unwrap();
//! let runs = RunsRecord::from_record(runs_map).unwrap();
//! assert_eq!((trial.runs, trial.complete), (runs.runs.len(), true));
//! assert_eq!(&trial.to_record(), trial_map);
//! assert_eq!(&runs.to_record(), runs_map);
//! ```

use std::collections::BTreeMap;
use std::fmt;
use std::str::FromStr;

use snn_arena::Task;
use snn_network::genome::SynapseType;

use crate::wear::Wear;

/// Name of the record written when a recording starts ([`TrialHeader`]).
pub const TRIAL_HEADER: &str = "trial_header";
/// Name of the record of the evaluation's outcome ([`TrialRecord`]).
pub const TRIAL: &str = "trial";
/// Name of the per-run record ([`RunsRecord`]).
pub const RUNS: &str = "runs";
/// Name of the wear record ([`Wear`]), written only when wear was counted.
pub const WEAR: &str = "wear";
/// The key of the reading in the [`TRIAL_HEADER`] and [`TRIAL`] records (absent: `spec`).
pub const READING: &str = "reading";

/// One MCAP metadata record: keys to values.
pub type Record = BTreeMap<String, String>;

/// A metadata value a reader needs is missing or malformed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("bag metadata {record}.{key} is missing or invalid: {reason}")]
pub struct MetadataError {
    /// Record name.
    pub record: &'static str,
    /// Key in it.
    pub key: String,
    /// What is wrong.
    pub reason: String,
}

/// Reads the values of one record, naming the record in every error.
struct Reader<'a> {
    record: &'static str,
    map: &'a Record,
}

impl Reader<'_> {
    fn error(&self, key: &str, reason: String) -> MetadataError {
        MetadataError {
            record: self.record,
            key: key.to_string(),
            reason,
        }
    }
    fn optional<T: FromStr>(&self, key: &str) -> Result<Option<T>, MetadataError>
    where
        T::Err: fmt::Display,
    {
        self.map
            .get(key)
            .map(|text| {
                text.parse()
                    .map_err(|e: T::Err| self.error(key, e.to_string()))
            })
            .transpose()
    }
    fn required<T: FromStr>(&self, key: &str) -> Result<T, MetadataError>
    where
        T::Err: fmt::Display,
    {
        self.optional(key)?
            .ok_or_else(|| self.error(key, "missing".into()))
    }
}

fn put(map: &mut Record, key: impl Into<String>, value: impl fmt::Display) {
    map.insert(key.into(), value.to_string());
}

/// An `f64` as the records write it: `{:?}` (round-trip exact; `NaN`).
struct Exact(f64);
impl fmt::Display for Exact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.0)
    }
}

/// The `trial_header` record: what the evaluation is, known before any run.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialHeader {
    /// The task.
    pub task: Task,
    /// The genome's synapse type (`None`: not recorded, bags from before it was).
    pub synapse: Option<SynapseType>,
    /// Experiment seed (§10).
    pub experiment_seed: u64,
    /// Individual id (feeds the trial seeds, §10).
    pub individual: u64,
    /// How the bag was made (empty when not recorded).
    pub source: String,
    /// The robot step, ns (`None`: not recorded).
    pub robot_step_ns: Option<u64>,
    /// The reading the evaluation ran under, in its text form (key `reading`); `None`:
    /// `spec`, which is never written, so bags made under MODEL.md's reading (all bags
    /// from before readings could be recorded) have no such key.
    pub reading: Option<String>,
}

impl TrialHeader {
    /// The record's map.
    pub fn to_record(&self) -> Record {
        let mut m = Record::new();
        put(&mut m, "task", self.task);
        if let Some(s) = self.synapse {
            put(&mut m, "synapse", s.as_str());
        }
        put(&mut m, "experiment_seed", self.experiment_seed);
        put(&mut m, "individual", self.individual);
        put(&mut m, "source", &self.source);
        if let Some(ns) = self.robot_step_ns {
            put(&mut m, "robot_step_ns", ns);
        }
        if let Some(reading) = &self.reading {
            put(&mut m, READING, reading);
        }
        m
    }

    /// Reads the header's fields of a `trial_header` or `trial` record (`record`: its name).
    pub fn from_record(record: &'static str, map: &Record) -> Result<TrialHeader, MetadataError> {
        let r = Reader { record, map };
        Ok(TrialHeader {
            task: r.required("task")?,
            synapse: r.optional("synapse")?,
            experiment_seed: r.required("experiment_seed")?,
            individual: r.required("individual")?,
            source: map.get("source").cloned().unwrap_or_default(),
            robot_step_ns: r.optional("robot_step_ns")?,
            reading: map.get(READING).cloned(),
        })
    }
}

/// The `trial` record: the header and the evaluation's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialRecord {
    /// What the evaluation is.
    pub header: TrialHeader,
    /// The evaluation's fitness (of the finished runs when incomplete; `NaN` when none).
    pub fitness: f64,
    /// Whether it solved the task.
    pub solved: bool,
    /// Runs of the evaluation, recorded or not (a run stopped inside counts).
    pub runs: usize,
    /// Runs the messages hold (the first ones). Bags without the key hold every run.
    pub recorded_runs: usize,
    /// Whether the bag holds the whole evaluation. Bags without the key are complete.
    pub complete: bool,
    /// What stopped the recording (a signal name, or what `bag reindex` says), if it was.
    pub stopped_by: Option<String>,
}

impl TrialRecord {
    /// The record's map.
    pub fn to_record(&self) -> Record {
        let mut m = self.header.to_record();
        put(&mut m, "fitness", Exact(self.fitness));
        put(&mut m, "solved", self.solved);
        put(&mut m, "runs", self.runs);
        put(&mut m, "recorded_runs", self.recorded_runs);
        put(&mut m, "complete", self.complete);
        if let Some(by) = &self.stopped_by {
            put(&mut m, "stopped_by", by);
        }
        m
    }

    /// Reads a `trial` record.
    pub fn from_record(map: &Record) -> Result<TrialRecord, MetadataError> {
        let r = Reader { record: TRIAL, map };
        let runs = r.required("runs")?;
        Ok(TrialRecord {
            header: TrialHeader::from_record(TRIAL, map)?,
            fitness: r.required("fitness")?,
            solved: r.optional("solved")?.unwrap_or(false),
            runs,
            recorded_runs: r.optional("recorded_runs")?.unwrap_or(runs),
            complete: r.optional("complete")?.unwrap_or(true),
            stopped_by: map.get("stopped_by").cloned(),
        })
    }
}

/// One run in the `runs` record. What a run has depends on how it ended and who wrote it
/// (module [`evolver_record::bag_recorder`]: a finished run has every field but `complete`, a run
/// evaluated but not recorded no `start_ns`, the run a recording was stopped in `seed`,
/// `steps`, `start_ns` and `complete = false`; [`evolver_record::bag_recovery`] knows no seed).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunRecord {
    /// Its trial seed.
    pub seed: Option<u64>,
    /// Its fitness.
    pub fitness: Option<f64>,
    /// Robot steps (answered observations for a run cut short).
    pub steps: u64,
    /// T-maze phase 1 steps.
    pub steps_phase1: Option<u64>,
    /// T-maze phase 2 steps.
    pub steps_phase2: Option<u64>,
    /// Whether it reached R1.
    pub reached_r1: Option<bool>,
    /// Whether it reached the goal.
    pub reached_goal: Option<bool>,
    /// Log time of its first message, ns (`None`: not recorded).
    pub start_ns: Option<u64>,
    /// `false`: the recording ended inside the run. (Written only when `false`.)
    pub complete: bool,
}

/// The `runs` record: every run of the evaluation, by index.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunsRecord {
    /// Run index → what the record says of it.
    pub runs: BTreeMap<u32, RunRecord>,
}

impl RunsRecord {
    /// The record's map (`<run>.<field>`).
    pub fn to_record(&self) -> Record {
        let mut m = Record::new();
        for (r, run) in &self.runs {
            let mut field = |k: &str, v: &dyn fmt::Display| put(&mut m, format!("{r}.{k}"), v);
            if let Some(v) = run.seed {
                field("seed", &v);
            }
            if let Some(v) = run.fitness {
                field("fitness", &Exact(v));
            }
            field("steps", &run.steps);
            if let Some(v) = run.steps_phase1 {
                field("steps_phase1", &v);
            }
            if let Some(v) = run.steps_phase2 {
                field("steps_phase2", &v);
            }
            if let Some(v) = run.reached_r1 {
                field("reached_r1", &v);
            }
            if let Some(v) = run.reached_goal {
                field("reached_goal", &v);
            }
            if let Some(v) = run.start_ns {
                field("start_ns", &v);
            }
            if !run.complete {
                field("complete", &false);
            }
        }
        m
    }

    /// Reads a `runs` record.
    pub fn from_record(map: &Record) -> Result<RunsRecord, MetadataError> {
        let r = Reader { record: RUNS, map };
        let mut indices = std::collections::BTreeSet::new();
        for key in map.keys() {
            let index = key
                .split_once('.')
                .and_then(|(i, _)| i.parse::<u32>().ok())
                .ok_or_else(|| r.error(key, "not `<run>.<field>`".into()))?;
            indices.insert(index);
        }
        let mut runs = BTreeMap::new();
        for i in indices {
            let k = |f: &str| format!("{i}.{f}");
            runs.insert(
                i,
                RunRecord {
                    seed: r.optional(&k("seed"))?,
                    fitness: r.optional(&k("fitness"))?,
                    steps: r.required(&k("steps"))?,
                    steps_phase1: r.optional(&k("steps_phase1"))?,
                    steps_phase2: r.optional(&k("steps_phase2"))?,
                    reached_r1: r.optional(&k("reached_r1"))?,
                    reached_goal: r.optional(&k("reached_goal"))?,
                    start_ns: r.optional(&k("start_ns"))?,
                    complete: r.optional(&k("complete"))?.unwrap_or(true),
                },
            );
        }
        Ok(RunsRecord { runs })
    }

    /// The start of each of the first `n` runs, ns (replay places messages by them).
    pub fn starts(&self, n: usize) -> Result<Vec<u64>, MetadataError> {
        (0..n as u32)
            .map(|i| {
                self.runs
                    .get(&i)
                    .and_then(|r| r.start_ns)
                    .ok_or_else(|| MetadataError {
                        record: RUNS,
                        key: format!("{i}.start_ns"),
                        reason: "missing".into(),
                    })
            })
            .collect()
    }
}

impl Wear {
    /// The `wear` record's map: `per_synapse` (the counts, comma-separated, storage order),
    /// `total`, `max`, `gini`, `top_decile_share`, `endurance` and `life_evaluations`
    /// (`NaN` when nothing changed). The summary keys are for readers of the bag; reading
    /// the record back rebuilds them from the counts and the endurance.
    pub fn to_record(&self) -> Record {
        let mut m = Record::new();
        let counts: Vec<String> = self.per_synapse.iter().map(u64::to_string).collect();
        put(&mut m, "per_synapse", counts.join(","));
        put(&mut m, "total", self.total);
        put(&mut m, "max", self.max);
        put(&mut m, "gini", Exact(self.gini));
        put(&mut m, "top_decile_share", Exact(self.top_decile_share));
        put(&mut m, "endurance", self.endurance);
        put(
            &mut m,
            "life_evaluations",
            Exact(self.life_evaluations.unwrap_or(f64::NAN)),
        );
        m
    }

    /// Reads a `wear` record: the counts and the endurance, the rest derived from them
    /// (and checked against the record's `total`).
    pub fn from_record(map: &Record) -> Result<Wear, MetadataError> {
        let r = Reader { record: WEAR, map };
        let text: String = r.required("per_synapse")?;
        let per_synapse = match text.as_str() {
            "" => Vec::new(),
            text => (text.split(','))
                .map(|c| c.parse::<u64>())
                .collect::<Result<Vec<u64>, _>>()
                .map_err(|e| r.error("per_synapse", e.to_string()))?,
        };
        let wear = Wear::from_counts(per_synapse, r.required("endurance")?);
        let total: u64 = r.required("total")?;
        if total != wear.total {
            let reason = format!("{total}, but the counts add up to {}", wear.total);
            return Err(r.error("total", reason));
        }
        Ok(wear)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(pairs: &[(&str, &str)]) -> Record {
        pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    }

    /// Every shape a run takes (finished, not recorded, stopped inside, recovered) reads
    /// back to the map it came from.
    #[test]
    fn every_run_shape_round_trips() {
        let map = record(&[
            ("0.seed", "7"),
            ("0.fitness", "1234.5"),
            ("0.steps", "8000"),
            ("0.steps_phase1", "0"),
            ("0.steps_phase2", "0"),
            ("0.reached_r1", "false"),
            ("0.reached_goal", "true"),
            ("0.start_ns", "0"),
            ("1.seed", "8"),
            ("1.steps", "100"),
            ("1.start_ns", "512000000"),
            ("1.complete", "false"),
            ("10.fitness", "NaN"),
            ("10.steps", "3"),
            ("10.reached_r1", "true"),
            ("10.reached_goal", "false"),
        ]);
        let runs = RunsRecord::from_record(&map).unwrap();
        assert!(!runs.runs[&1].complete && runs.runs[&10].fitness.unwrap().is_nan());
        assert_eq!(runs.to_record(), map);
        assert_eq!(runs.starts(2).unwrap(), [0, 512_000_000]);
        let e = runs.starts(3).unwrap_err();
        assert_eq!(
            e.to_string(),
            "bag metadata runs.2.start_ns is missing or invalid: missing"
        );
    }

    /// A `trial` record without the keys older bags lack reads with their defaults; a bad
    /// value is named by record and key.
    #[test]
    fn trial_defaults_and_errors_name_the_key() {
        let old = record(&[
            ("task", "tmaze"),
            ("experiment_seed", "1"),
            ("individual", "2"),
            ("fitness", "3.0"),
            ("runs", "6"),
        ]);
        let t = TrialRecord::from_record(&old).unwrap();
        assert_eq!(
            (t.recorded_runs, t.complete, t.header.source.as_str()),
            (6, true, "")
        );
        let mut bad = old.clone();
        bad.insert("complete".into(), "maybe".into());
        let e = TrialRecord::from_record(&bad).unwrap_err();
        assert_eq!((e.record, e.key.as_str()), (TRIAL, "complete"));
        let mut bad = old;
        bad.insert("task".into(), "maze".into());
        assert_eq!(TrialRecord::from_record(&bad).unwrap_err().key, "task");
    }

    /// The wear record reads back to the wear it came from (none changed too), and a
    /// total that is not the counts' sum is refused by key.
    #[test]
    fn wear_round_trips() {
        for counts in [vec![3, 0, 9, 1], vec![0, 0], Vec::new()] {
            let wear = Wear::from_counts(counts, 1_000);
            let map = wear.to_record();
            assert_eq!(Wear::from_record(&map).unwrap(), wear);
        }
        let mut map = Wear::from_counts(vec![1, 2], 10).to_record();
        assert_eq!(
            (map["per_synapse"].as_str(), map["total"].as_str()),
            ("1,2", "3")
        );
        map.insert("total".into(), "4".into());
        assert_eq!(Wear::from_record(&map).unwrap_err().key, "total");
    }
}
