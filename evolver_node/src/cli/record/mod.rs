//! Recording: writing evaluations as rosbag2 bags over `evolver_record::rerun`. `record DIR`
//! is the one way to write a bag of one evaluation (in process or from the graph, under any
//! reading; `evaluate --record` points there); `evolve --record best|improvements|all`
//! records the GA's evaluations. Here: `record`, the parsers of both options, and the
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
use evolver_record::bag_recorder::EvaluationInfo;
use evolver_record::rerun::evolve::RecordMode;
use evolver_record::rerun::{arm, evaluation_info, record_in_process, RecordRuns};

pub use signals::SignalStop;

use super::backend::{Backend, BackendArgs};
use super::evaluate::WearArgs;
use super::job::{evaluation_json, JobArgs};
use super::ReadingArgs;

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

/// `evolver_node record`: the one way to write a bag of one evaluation (the evaluation
/// `evaluate` makes, under `--reading`), in process or from the graph, with a choice of runs
/// (a T-maze bag of run 0 alone is a sixth of the whole evaluation's).
#[derive(Debug, clap::Args)]
pub struct RecordArgs {
    /// The evaluation.
    #[command(flatten)]
    pub job: JobArgs,
    /// Runs whose messages are written: all, or first (run 0 only; in process).
    #[arg(long, value_parser = record_runs_parser(), default_value_t = RecordRuns::All)]
    pub runs: RecordRuns,
    /// Where the evaluation is made: in process (inprocess), or from the graph (graph: the
    /// pair of --record-worker, else the first of --workers, its arena_sim with --topics all;
    /// the same messages).
    #[command(flatten)]
    pub backend: BackendArgs,
    /// The reading of the paper's open choices (stored in the bag unless `spec`).
    #[command(flatten)]
    pub reading: ReadingArgs,
    /// Wear counting, written into the bag.
    #[command(flatten)]
    pub wear: WearArgs,
    /// The bag folder to write (must not exist).
    pub dir: PathBuf,
}

/// Runs `record`: prints the evaluation as `evaluate` does (JSON) after the bag is finished.
pub fn run(args: RecordArgs) -> anyhow::Result<()> {
    let job = &args.job;
    let reading = args.reading.reading;
    let graph = match args.backend.backend {
        Backend::Inprocess => false,
        Backend::Graph if args.runs == RecordRuns::All => true,
        Backend::Graph => {
            anyhow::bail!("--runs first records in process only: drop it with --backend graph")
        }
        Backend::Lanes => anyhow::bail!(
            "record makes its bag in process (inprocess) or from the graph (graph), not in lanes"
        ),
    };
    let genome = super::files::load_genome(&job.genome, reading.network.sites)?;
    let signals = SignalStop::install()?;
    let _armed = arm(&signals);
    let wear = args.wear.endurance();
    let info = |source: String| EvaluationInfo {
        wear,
        ..evaluation_info(
            &genome,
            job.task,
            job.seed,
            job.individual,
            &reading,
            source,
        )
    };
    let (bag, from) = if graph {
        let mut worker = args.backend.recording_worker("evolver")?;
        let info = info("evolver_node record --backend graph".to_string());
        let bag = evolver_graph::record_bag(&mut worker, &args.dir, info, Some(&signals))?;
        (bag, " from the graph")
    } else {
        let info = info(format!(
            "evolver_node record --runs {} (in process)",
            args.runs
        ));
        let bag = record_in_process(info, &args.dir, Some(&signals), args.runs)?;
        (bag, "")
    };
    eprintln!(
        "recorded {} messages{from} to {}",
        bag.message_count,
        args.dir.display()
    );
    let mut report = evaluation_json(
        job.task,
        &genome,
        job.seed,
        job.individual,
        &reading,
        &bag.evaluation,
    );
    if wear.is_some() {
        // The wear as the bag holds it (its `wear` record), beside the evaluation, as
        // `evaluate --wear` prints it.
        let metadata = snn_bag::BagReader::open(&args.dir)?.metadata()?;
        let record = metadata
            .get(evolver::trial_record::WEAR)
            .ok_or_else(|| anyhow::anyhow!("{}: no wear record", args.dir.display()))?;
        let counted = evolver::wear::Wear::from_record(record)?;
        report["wear"] = serde_json::to_value(&counted)?;
    }
    super::say(format_args!("{}", serde_json::to_string_pretty(&report)?));
    Ok(())
}
