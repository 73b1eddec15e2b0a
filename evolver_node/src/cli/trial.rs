//! `evolver_node trial`: evaluate one genome as the GA would (§6, §7 retests) and print JSON.

use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use evolver::evaluation::{Evaluation, Plan};
use evolver::reading::Reading;
use evolver::recorder::{CsvPathRecorder, NullRecorder};
use evolver::runner::evaluate_in_process;
use snn_arena::Task;
use snn_network::genome::Genome;

use super::evolve::{Backend, BackendArgs};
use super::files::load_genome;
use super::job::{evaluation_json, JobArgs};
use super::record::SignalStop;
use super::ReadingArgs;
use evolver_record::bag_recorder::TrialInfo;
use evolver_record::rerun::{arm, record_in_process, trial_info, RecordRuns};

/// Arguments of `trial`.
#[derive(Debug, Args)]
pub struct TrialArgs {
    /// The evaluation.
    #[command(flatten)]
    pub job: JobArgs,
    /// Write the path as CSV (step,run,phase,x,y,heading,action) to this file.
    #[arg(long)]
    pub path: Option<PathBuf>,
    /// Record the evaluation as a rosbag2 bag folder DIR (every topic; genome, seeds and
    /// fitness as metadata); not together with --path. In process by default; with
    /// `--backend graph`, from the graph (the first of --workers; arena_sim with --topics all).
    #[arg(long, value_name = "DIR")]
    pub record: Option<PathBuf>,
    /// Evaluation backend (graph: over the ROS 2 graph; same JSON).
    #[command(flatten)]
    pub backend: BackendArgs,
    /// The reading of the paper's open choices.
    #[command(flatten)]
    pub reading: ReadingArgs,
    /// Also count each synapse's weight changes (its wear: switches or steps) and add them
    /// to the JSON as `wear`, with their total, maximum, Gini coefficient, the busiest
    /// 10 %'s share and a projected life (evaluated in process on the device kernel: the
    /// same evaluation); with --record also to the bag, as its `wear` metadata record. Not
    /// with --path, nor with --backend graph unless recording (the bag's wear is then
    /// counted in process, the same evaluation bit for bit).
    #[arg(long)]
    pub wear: bool,
    /// The device endurance (switching cycles) `wear`'s projected life is for.
    #[arg(long, default_value_t = 1_000_000, value_parser = clap::value_parser!(u64).range(1..), requires = "wear")]
    pub endurance: u64,
}

/// A validated `trial`: the genome is loaded and valid.
#[derive(Debug)]
pub struct TrialConfig {
    task: Task,
    genome: Genome,
    seed: u64,
    individual: u64,
    path: Option<PathBuf>,
    record: Option<PathBuf>,
    backend: BackendArgs,
    reading: Reading,
    /// `--wear`'s endurance, when wear is counted.
    wear: Option<u64>,
}

impl TrialArgs {
    /// Loads and validates the genome.
    pub fn validate(self) -> anyhow::Result<TrialConfig> {
        let reading = self.reading.reading;
        let genome = load_genome(&self.job.genome, reading.network.sites)?;
        if self.record.is_some() && self.path.is_some() {
            anyhow::bail!("--record and --path both record the trial: choose one");
        }
        if self.wear
            && (self.path.is_some()
                || (self.backend.backend == Backend::Graph && self.record.is_none()))
        {
            anyhow::bail!("--wear counts in process on the device kernel: drop --path, and --backend graph unless you --record");
        }
        if self.backend.backend == Backend::Graph && self.path.is_some() {
            anyhow::bail!("--path records in process only: drop it with --backend graph (record the graph with a bag instead)");
        }
        Ok(TrialConfig {
            task: self.job.task,
            genome,
            seed: self.job.seed,
            individual: self.job.individual,
            path: self.path,
            backend: self.backend,
            record: self.record,
            reading,
            wear: self.wear.then_some(self.endurance),
        })
    }
}

/// The JSON printed by `trial`.
pub fn report(config: &TrialConfig, eval: &Evaluation) -> serde_json::Value {
    evaluation_json(
        config.task,
        &config.genome,
        config.seed,
        config.individual,
        &config.reading,
        eval,
    )
}

/// Runs the trial and prints its JSON on stdout.
pub fn run(config: TrialConfig) -> anyhow::Result<()> {
    if let Some(dir) = &config.record {
        let signals = SignalStop::install()?;
        let _armed = arm(&signals);
        let info = |source: &str| TrialInfo {
            wear: config.wear,
            ..trial_info(
                &config.genome,
                config.task,
                config.seed,
                config.individual,
                &config.reading,
                source.to_string(),
            )
        };
        let (bag, from) = if config.backend.backend == Backend::Graph {
            let mut worker = config.backend.recording_worker("evolver")?;
            let info = info("evolver_node trial --backend graph --record");
            let bag = evolver_graph::record_bag(&mut worker, dir, info, Some(&signals))?;
            (bag, " from the graph")
        } else {
            let info = info("evolver_node trial --record (in process)");
            let bag = record_in_process(info, dir, Some(&signals), RecordRuns::All)?;
            (bag, "")
        };
        eprintln!(
            "recorded {} messages{from} to {}",
            bag.message_count,
            dir.display()
        );
        if config.wear.is_none() {
            super::say(format_args!(
                "{}",
                serde_json::to_string_pretty(&report(&config, &bag.evaluation))?
            ));
            return Ok(());
        }
    }
    if let Some(endurance) = config.wear {
        let plan = Plan::new(config.task, config.seed, config.individual).under(&config.reading);
        let (eval, wear) = evolver::wear::evaluate_with_wear(&config.genome, &plan, endurance)?;
        let mut json = report(&config, &eval);
        json["wear"] = serde_json::to_value(&wear)?;
        super::say(format_args!("{}", serde_json::to_string_pretty(&json)?));
        return Ok(());
    }
    let eval = match &config.path {
        None if config.backend.backend == Backend::Graph => config
            .backend
            .evaluator(&config.reading)?
            .evaluate(&config.genome, config.task, config.seed, config.individual)?,
        None => evaluate_in_process(
            &config.genome,
            &Plan::new(config.task, config.seed, config.individual).under(&config.reading),
            &mut NullRecorder,
        )?,
        Some(path) => {
            let file = File::create(path)
                .with_context(|| format!("cannot create --path {}", path.display()))?;
            let mut recorder = CsvPathRecorder::new(BufWriter::new(file))?;
            let eval = evaluate_in_process(
                &config.genome,
                &Plan::new(config.task, config.seed, config.individual).under(&config.reading),
                &mut recorder,
            )
            .with_context(|| format!("while writing --path {}", path.display()))?;
            recorder
                .finish()
                .with_context(|| format!("cannot finish --path {}", path.display()))?;
            eval
        }
    };
    super::say(format_args!(
        "{}",
        serde_json::to_string_pretty(&report(&config, &eval))?
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{Cli, Command};
    use super::*;
    use clap::Parser;

    #[test]
    fn parses_trial_arguments() {
        let cli = Cli::try_parse_from([
            "evolver_node",
            "trial",
            "--task",
            "tmaze",
            "--genome",
            "g.json",
            "--seed",
            "7",
            "--path",
            "p.csv",
        ])
        .unwrap();
        let Command::Trial(args) = cli.command else {
            panic!("not trial")
        };
        assert_eq!(args.job.task, Task::TMaze);
        assert_eq!(args.job.seed, 7);
        assert_eq!(args.job.individual, 0);
        assert_eq!(args.path, Some(PathBuf::from("p.csv")));
    }

    #[test]
    fn rejects_bad_trial_arguments() {
        let bad_task = Cli::try_parse_from([
            "evolver_node",
            "trial",
            "--task",
            "maze",
            "--genome",
            "g",
            "--seed",
            "1",
        ]);
        assert!(bad_task.unwrap_err().to_string().contains("maze"));
        let no_seed =
            Cli::try_parse_from(["evolver_node", "trial", "--task", "tmaze", "--genome", "g"]);
        assert!(no_seed.is_err());
        let bad_seed = Cli::try_parse_from([
            "evolver_node",
            "trial",
            "--task",
            "tmaze",
            "--genome",
            "g",
            "--seed",
            "-1",
        ]);
        assert!(bad_seed.is_err());
    }
}
