//! The library's error type, and [`Chain`], an error with its causes on one line.
//!
//! Errors are said once: a variant's message never repeats its source's (the source is
//! reached through `source()`), so a caller prints the whole chain with anyhow's `{:#}` or
//! [`Chain`] and each cause appears once.

use std::path::PathBuf;

/// Everything that can go wrong in `evolver_node`'s library.
#[derive(Debug, thiserror::Error)]
pub enum EvolverError {
    /// A text value (task, synapse type, node rule, …) was not one of the accepted spellings.
    #[error("`{text}` is not a valid {what}: expected {expected}")]
    Parse {
        /// What was being parsed.
        what: &'static str,
        /// The text given.
        text: String,
        /// The accepted values.
        expected: &'static str,
    },
    /// A reading's text (`--reading`, a manifest, a bag) is not a valid reading.
    #[error("`{text}` is not a valid reading: {problem}")]
    Reading {
        /// The text given.
        text: String,
        /// What is wrong with it, and what is accepted.
        problem: String,
    },
    /// Something made under one reading met another (a resume, a node, a bag).
    #[error("reading mismatch: asked for `{wanted}`, but {what} is under `{found}`")]
    ReadingMismatch {
        /// The reading asked for.
        wanted: String,
        /// The reading found.
        found: String,
        /// Where `found` comes from.
        what: String,
    },
    /// A genome handed to the runner or the GA failed validation.
    #[error("invalid genome for individual {individual}")]
    Genome {
        /// The individual the genome belongs to.
        individual: u64,
        /// What was wrong with it.
        #[source]
        source: snn_network::genome::GenomeError,
    },
    /// A GA setting is outside its range.
    #[error("invalid GA setting {field} = {value}: {expected}")]
    Config {
        /// The setting.
        field: &'static str,
        /// Its value, as text.
        value: String,
        /// What is accepted.
        expected: &'static str,
    },
    /// A recorder could not write.
    #[error("recorder {recorder} failed to write{}", path.as_ref().map(|p| format!(" {}", p.display())).unwrap_or_default())]
    Record {
        /// Which recorder.
        recorder: &'static str,
        /// The file, if known.
        path: Option<PathBuf>,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// Work was stopped on request (a stop flag, a signal) before it finished: not a failure
    /// of the work itself; the caller decides what the stop means (e.g. a bag finished and
    /// marked incomplete).
    #[error("{what} stopped on request")]
    Stopped {
        /// What was stopped (`"recording"`, `"evaluation"`).
        what: &'static str,
    },
    /// A bag recording stopped on request (a signal): the bag was finished, valid and marked
    /// incomplete (`complete = false`, `stopped_by`).
    #[error("stopped by {reason}: bag {} finished with {messages} messages, marked incomplete", dir.display())]
    BagStopped {
        /// What stopped it (`"SIGINT"`).
        reason: String,
        /// The finished bag folder.
        dir: PathBuf,
        /// Messages it holds.
        messages: u64,
    },
    /// Starting, writing or finishing the bag `dir` failed.
    #[error("{action} bag {}", dir.display())]
    InBag {
        /// What was being done (`"cannot start"`, `"while recording"`, `"cannot finish"`).
        action: &'static str,
        /// The bag folder.
        dir: PathBuf,
        /// Why.
        #[source]
        source: Box<EvolverError>,
    },
    /// What was recorded or re-run does not match what it should repeat (the runner's step
    /// records against the trial they came from, a message against its topic's type).
    #[error("{what}")]
    Mismatch {
        /// What differs, where (run, step, topic).
        what: String,
    },
    /// A backend could not make a run (the graph: a worker pair did not answer in time,
    /// refused, or its recording was incomplete); `source` is the backend's own error type
    /// (`evolver_graph::AttemptError`), so a caller can match it.
    #[error("evaluator {backend} failed on individual {individual}, run {run} ({place})")]
    Run {
        /// Which backend.
        backend: &'static str,
        /// Where it made the run (a worker pair's namespace).
        place: String,
        /// The individual being evaluated.
        individual: u64,
        /// The run index.
        run: u32,
        /// Why.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// An evaluator backend failed (reserved for backends other than in-process).
    #[error("evaluator {backend} failed on individual {individual}: {message}")]
    Backend {
        /// Which backend.
        backend: &'static str,
        /// The individual being evaluated.
        individual: u64,
        /// What happened.
        message: String,
    },
    /// The evaluator returned a different number of results than it was given jobs.
    #[error("evaluator returned {got} evaluations for {expected} jobs")]
    BatchSize {
        /// Jobs handed over.
        expected: usize,
        /// Evaluations returned.
        got: usize,
    },
    /// A choice of runs of a replication's plan (`--runs`, `--shard`, an array index) is
    /// malformed or outside the plan.
    #[error("{option} `{text}`: {problem}")]
    Selection {
        /// The option or variable it came from.
        option: &'static str,
        /// The text given.
        text: String,
        /// What is wrong with it, and what is accepted.
        problem: String,
    },
}

/// Displays an error and its causes, `outer: cause: root cause`, each once (anyhow's `{:#}`
/// for a plain `std::error::Error`; for logs and messages that hold an error as text).
///
/// ```
/// use evolver::error::Chain;
/// let io = std::io::Error::other("disk full");
/// let e = evolver::EvolverError::Record { recorder: "bag", path: None, source: io };
/// assert_eq!(Chain(&e).to_string(), "recorder bag failed to write: disk full");
/// ```
pub struct Chain<'a>(pub &'a (dyn std::error::Error + 'static));

impl std::fmt::Display for Chain<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)?;
        let mut next = self.0.source();
        while let Some(e) = next {
            write!(f, ": {e}")?;
            next = e.source();
        }
        Ok(())
    }
}
