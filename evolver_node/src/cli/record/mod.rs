//! `--record`: the options that record evaluations as rosbag2 bags (`trial --record DIR`,
//! `record`, `evolve --record best|improvements|all`) over `evolver_record::rerun`, and the
//! signal flags that stop a recording cleanly ([`SignalStop`]).
//!
//! Signals: while a bag is being written, SIGINT and SIGTERM only set flags (signal-hook,
//! no logic in the handler); the recorder sees the flag at its next step, the runner stops,
//! and the bag is finished as a valid bag marked `complete = false` (`stopped_by`). A
//! second signal exits at once (the bag stays `.partial`). Outside a recording (`evolve`
//! between recordings) the signals keep their default action. SIGKILL cannot be caught: the
//! bag being written stays under `<name>.partial/`; finished bags are never touched.

mod signals;

use std::path::PathBuf;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use evolver::reading::Reading;
use evolver_record::rerun::evolve::RecordMode;
use evolver_record::rerun::{arm, record_in_process, trial_info, RecordRuns};

pub use signals::SignalStop;

use super::job::{evaluation_json, JobArgs};

/// `--record`'s parser: the modes with their help, as clap's `value_enum` would list them.
pub fn record_mode_parser() -> impl TypedValueParser<Value = RecordMode> {
    let values = RecordMode::ALL.map(|m| PossibleValue::new(m.as_str()).help(m.describe()));
    PossibleValuesParser::new(values).try_map(|text| text.parse::<RecordMode>())
}

/// `--runs`' parser (see [`record_mode_parser`]).
pub fn record_runs_parser() -> impl TypedValueParser<Value = RecordRuns> {
    let values = RecordRuns::ALL.map(|r| PossibleValue::new(r.as_str()).help(r.describe()));
    PossibleValuesParser::new(values).try_map(|text| text.parse::<RecordRuns>())
}

/// `evolver_node record`: one evaluation into a bag, as `trial --record`, with a choice of
/// runs (a T-maze bag of run 0 alone is a sixth of the whole evaluation's).
#[derive(Debug, clap::Args)]
pub struct RecordArgs {
    /// The evaluation.
    #[command(flatten)]
    pub job: JobArgs,
    /// Runs whose messages are written: all, or first (run 0 only).
    #[arg(long, value_parser = record_runs_parser(), default_value_t = RecordRuns::All)]
    pub runs: RecordRuns,
    /// The bag folder to write (must not exist).
    pub dir: PathBuf,
}

/// Runs `record`: prints the evaluation as `trial` does (JSON) after the bag is finished.
pub fn run(args: RecordArgs) -> anyhow::Result<()> {
    let job = &args.job;
    let reading = Reading::spec();
    let genome = super::files::load_genome(&job.genome, reading.network.sites)?;
    let signals = SignalStop::install()?;
    let _armed = arm(&signals);
    let source = format!("evolver_node record --runs {} (in process)", args.runs);
    let info = trial_info(
        &genome,
        job.task,
        job.seed,
        job.individual,
        &reading,
        source,
    );
    let bag = record_in_process(info, &args.dir, Some(&signals), args.runs)?;
    eprintln!(
        "recorded {} messages to {}",
        bag.message_count,
        args.dir.display()
    );
    let report = evaluation_json(
        job.task,
        &genome,
        job.seed,
        job.individual,
        &reading,
        &bag.evaluation,
    );
    super::say(format_args!("{}", serde_json::to_string_pretty(&report)?));
    Ok(())
}
