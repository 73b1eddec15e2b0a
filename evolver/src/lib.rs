//! `evolver`: the steady-state genetic algorithm, the trial runner and the paper's study
//! as a plan (MODEL.md §6–§10). The pure core of the evolver.
//!
//! - [`reading`]: the paper's open choices as one typed [`reading::Reading`] (`spec` =
//!   MODEL.md);
//! - [`seeds`]: per-trial seeds and the experiment generator (§10);
//! - [`mutation`]: random genomes and mutation (§8, §8a);
//! - [`observer`]: the [`observer::Observer`] trait the runner reports every robot step to;
//! - [`evaluation`]: the evaluation seam, what §6, §7 and §10 say about one controller's
//!   evaluation (runs, seeds, retests, the kept-state rule, the cutoff, the fitness, the
//!   retry policy) with each run made by a [`evaluation::RunMaker`];
//! - [`runner`]: the in-process run maker (a run closed with `Controller::step` and
//!   `Trial::step`);
//! - [`evaluator`]: the [`evaluator::Evaluator`] trait the GA evaluates batches with, and its
//!   in-process backend;
//! - [`ga`]: the steady-state GA (§9); [`roulette`]: its parent selection; [`stats`]: its
//!   generation statistics, written and read as `generations.csv` by [`generations_csv`]; [`cutoff`]: a child's evaluation stopped once the GA is sure to
//!   delete it;
//! - [`screen`]: generation 0 re-created under readings, against the paper's figures;
//! - [`run_folder`]: the run and study folders' file names, `summary.json` and `timing.json`
//!   as types;
//! - [`trial_record`]: a trial bag's metadata records (`trial_header`, `trial`, `runs`) as types;
//! - [`replicate`]: the paper's study as a plan of runs;
//! - [`error`]: [`EvolverError`], the error of what goes through the GA and the evaluation
//!   seam (the other evolver crates' own operations, replay, plots, playing a bag, the
//!   report's re-runs, have error types of their own).
//!
//! What this crate does NOT know: DDS and the ROS 2 graph (`evolver_graph`), bags and
//! plots (`evolver_record`), the report (`evolver_report`), command lines, files, clocks
//! and progress bars (`evolver_node`). Recorders write to any `std::io::Write`; the
//! purity test (`tests/tests/purity.rs`) checks its dependency tree with `cargo tree`.

pub mod cutoff;
pub mod error;
pub mod evaluation;
pub mod evaluator;
pub mod ga;
pub mod generations_csv;
pub mod lanes;
pub mod mutation;
pub mod observer;
pub mod reading;
pub mod replicate;
pub mod roulette;
pub mod run_folder;
pub mod runner;
pub mod screen;
pub mod seeds;
pub mod stats;
pub mod trial_record;
pub mod wear;

pub use error::EvolverError;
