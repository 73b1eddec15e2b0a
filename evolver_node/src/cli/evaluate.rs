//! `evolver_node evaluate` (alias `trial`): evaluate one genome as the GA would (§6, §7
//! retests) and print JSON. An evaluation is one or more trials (runs in the arena); a bag of
//! one is written by `record`.

use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use evolver::evaluation::{Evaluation, Plan};
use evolver::observer::{NullObserver, PathCsvWriter};
use evolver::reading::Reading;
use evolver::runner::evaluate_in_process;
use snn_arena::Task;
use snn_network::genome::Genome;

use super::backend::{Backend, BackendArgs};
use super::files::load_genome;
use super::job::{evaluation_json, JobArgs};
use super::ReadingArgs;

/// Arguments of `evaluate`.
#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// The evaluation.
    #[command(flatten)]
    pub job: JobArgs,
    /// Write the path as CSV (step,run,phase,x,y,heading,action) to this file.
    #[arg(long)]
    pub path: Option<PathBuf>,
    /// Moved: a bag of one evaluation is written by `evolver_node record … DIR` (the same
    /// options); kept only to say so.
    #[arg(long, value_name = "DIR", hide = true)]
    pub record: Option<PathBuf>,
    /// Evaluation backend (graph: over the ROS 2 graph; same JSON).
    #[command(flatten)]
    pub backend: BackendArgs,
    /// The reading of the paper's open choices.
    #[command(flatten)]
    pub reading: ReadingArgs,
    /// Wear counting.
    #[command(flatten)]
    pub wear: WearArgs,
}

/// `--wear [--endurance E]`, shared by `evaluate` (the wear in its JSON) and `record` (also in
/// the bag, as its `wear` metadata record).
#[derive(Debug, Args)]
pub struct WearArgs {
    /// Also count each synapse's weight changes (its wear: switches or steps), with their
    /// total, maximum, Gini coefficient, the busiest 10 %'s share and a projected life,
    /// evaluated in process on the device kernel (the same evaluation): `evaluate` adds them
    /// to its JSON as `wear` (not with --path or --backend graph); `record` also writes them
    /// into the bag as its `wear` record (from the graph too), which `replay --check` counts
    /// again.
    #[arg(long)]
    pub wear: bool,
    /// The device endurance (switching cycles) `--wear`'s projected life is for.
    #[arg(long, default_value_t = 1_000_000, value_parser = clap::value_parser!(u64).range(1..), requires = "wear")]
    pub endurance: u64,
}

impl WearArgs {
    /// The endurance when wear is counted.
    pub fn endurance(&self) -> Option<u64> {
        self.wear.then_some(self.endurance)
    }
}

/// A validated `evaluate`: the genome is loaded and valid.
#[derive(Debug)]
pub struct EvaluateConfig {
    task: Task,
    genome: Genome,
    seed: u64,
    individual: u64,
    path: Option<PathBuf>,
    backend: BackendArgs,
    reading: Reading,
    /// `--wear`'s endurance, when wear is counted.
    wear: Option<u64>,
}

impl EvaluateArgs {
    /// Loads and validates the genome.
    pub fn validate(self) -> anyhow::Result<EvaluateConfig> {
        if let Some(dir) = &self.record {
            anyhow::bail!(
                "--record moved: a bag of one evaluation is written by `evolver_node record` with the same options and the bag folder last (`record … {}`)",
                dir.display()
            );
        }
        let reading = self.reading.reading;
        let genome = load_genome(&self.job.genome, reading.network.sites)?;
        if self.wear.wear && (self.path.is_some() || self.backend.backend == Backend::Graph) {
            anyhow::bail!(
                "--wear counts in process on the device kernel: drop --path and --backend graph"
            );
        }
        if self.backend.backend == Backend::Graph && self.path.is_some() {
            anyhow::bail!("--path writes in process only: drop it with --backend graph (`evolver_node record --backend graph` writes the graph's messages as a bag)");
        }
        Ok(EvaluateConfig {
            task: self.job.task,
            genome,
            seed: self.job.seed,
            individual: self.job.individual,
            path: self.path,
            backend: self.backend,
            reading,
            wear: self.wear.endurance(),
        })
    }
}

/// The JSON printed by `evaluate`.
pub fn report(config: &EvaluateConfig, eval: &Evaluation) -> serde_json::Value {
    evaluation_json(
        config.task,
        &config.genome,
        config.seed,
        config.individual,
        &config.reading,
        eval,
    )
}

/// Makes the evaluation and prints its JSON on stdout.
pub fn run(config: EvaluateConfig) -> anyhow::Result<()> {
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
            &mut NullObserver,
        )?,
        Some(path) => {
            let file = File::create(path)
                .with_context(|| format!("cannot create --path {}", path.display()))?;
            let mut recorder = PathCsvWriter::new(BufWriter::new(file))?;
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
    fn parses_evaluate_arguments_under_both_names() {
        for name in ["evaluate", "trial"] {
            let cli = Cli::try_parse_from([
                "evolver_node",
                name,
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
            let Command::Evaluate(args) = cli.command else {
                panic!("{name}: not evaluate")
            };
            assert_eq!(args.job.task, Task::TMaze);
            assert_eq!(args.job.seed, 7);
            assert_eq!(args.job.individual, 0);
            assert_eq!(args.path, Some(PathBuf::from("p.csv")));
        }
    }

    /// `--record` moved to `record`: still parsed, refused with a message that names it.
    #[test]
    fn record_on_evaluate_points_to_record() {
        let cli = Cli::try_parse_from([
            "evolver_node",
            "trial",
            "--task",
            "tmaze",
            "--genome",
            "g.json",
            "--seed",
            "1",
            "--record",
            "bag",
        ])
        .unwrap();
        let Command::Evaluate(args) = cli.command else {
            panic!("not evaluate")
        };
        let error = args.validate().unwrap_err().to_string();
        assert!(error.contains("evolver_node record"), "{error}");
    }

    #[test]
    fn rejects_bad_evaluate_arguments() {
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
