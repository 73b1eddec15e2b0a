//! `evolver_node`: the steady-state genetic algorithm, the trial runner and its recorders
//! (MODEL.md §6–§10).
//!
//! - [`reading`]: the paper's open choices as one typed [`reading::Reading`] (`spec` =
//!   MODEL.md);
//! - [`seeds`]: per-trial seeds and the experiment generator (§10);
//! - [`mutation`]: random genomes and mutation (§8, §8a);
//! - [`recorder`]: the [`recorder::Recorder`] trait the runner reports every robot step to;
//! - [`runner`]: one controller's evaluation in process, T-maze retests included (§6, §7);
//! - [`evaluator`]: the [`evaluator::Evaluator`] backends the GA evaluates through;
//! - [`ga`]: the steady-state GA (§9); [`stats`]: its generation statistics;
//! - [`screen`]: generation 0 re-created under readings, against the paper's figures;
//! - [`run_folder`]: the run and study folders' file names, `summary.json` and `timing.json`
//!   as types;
//! - [`trial_record`]: a trial bag's metadata records (`trial_header`, `trial`, `runs`) as types;
//! - [`replicate`]: the paper's study as a plan of runs; [`report`]: its tables and figures;
//!   [`ttest`]: the report's t-tests.
//!
//! The library is pure: no DDS, no clock, no files (recorders write to any `std::io::Write`).

pub mod bag_recorder;
pub mod bag_recovery;
pub mod error;
pub mod evaluator;
pub mod ga;
#[cfg(feature = "graph")]
pub mod graph;
pub mod mutation;
pub mod plot;
pub mod reading;
pub mod recorder;
pub mod replay;
pub mod replicate;
pub mod report;
pub mod run_folder;
pub mod runner;
pub mod screen;
pub mod seeds;
pub mod stats;
pub mod trial_record;
pub mod ttest;

pub use error::EvolverError;
