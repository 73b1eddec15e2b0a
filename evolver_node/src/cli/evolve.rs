//! `evolver_node evolve`: one steady-state GA experiment (§9) with a progress bar on stderr;
//! writes `generations.csv`, `best_genome.json`, `population.json` and `summary.json`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;
use evolver::evaluator::Evaluator;
use evolver::ga::{default_generations, Ga, GaConfig};
use evolver::generations_csv;
use evolver::mutation::NodeRule;
use evolver::run_folder::{RunFolder, RunSummary, RunTiming};
use evolver::stats::GenerationStats;
use indicatif::ProgressBar;
use snn_arena::Task;
use snn_network::genome::SynapseType;

use super::backend::{Backend, BackendArgs};
use super::files::{prepare_out_dir, write_atomic};
use super::live::{LiveArgs, LiveConfig, LiveView};
use super::record::{record_mode_parser, SignalStop};
use super::ReadingArgs;
use evolver_record::rerun::evolve::{EvolveRecording, RecordMode};
use evolver_record::rerun::{InProcessRerun, RecordingStop, Rerun};

/// `generations.csv` is also rewritten (atomically) every this many generations, so a long
/// run that is stopped keeps its curve.
const CHECKPOINT_EVERY: u64 = 50;

/// Arguments of `evolve`.
#[derive(Debug, Args)]
pub struct EvolveArgs {
    /// The task: phototaxis or tmaze.
    #[arg(long)]
    pub task: Task,
    /// The synapse type: unipolar, bipolar or constant.
    #[arg(long)]
    pub synapse: SynapseType,
    /// Generations after generation 0 (default §9: 1000 phototaxis, 500 tmaze).
    #[arg(long)]
    pub generations: Option<u64>,
    /// Population size.
    #[arg(long, default_value_t = 100)]
    pub population: usize,
    /// Experiment seed (§10).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Node event rule (§8a): text (equiprobable add/remove) or tables (ω = P(add)).
    #[arg(long, default_value_t = NodeRule::Text)]
    pub node_rule: NodeRule,
    /// Output directory (must be empty or new).
    #[arg(long)]
    pub out: PathBuf,
    /// Write into a non-empty --out, replacing its files.
    #[arg(long)]
    pub force: bool,
    /// Evaluation backend.
    #[command(flatten)]
    pub backend: BackendArgs,
    /// Record evaluations as bags under OUT/bags/ (re-run in process): none, best (the final
    /// best), improvements (each new best-so-far), all (every evaluation: big).
    #[arg(long, value_parser = record_mode_parser(), default_value_t = RecordMode::None)]
    pub record: RecordMode,
    /// Evaluate every child to its end. By default a child's evaluation stops as soon as it
    /// can no longer reach the population's worst fitness, since it would be deleted
    /// whatever it scored: the run and its files are the same, in fewer robot steps.
    #[arg(long)]
    pub full_evaluations: bool,
    /// The reading of the paper's open choices.
    #[command(flatten)]
    pub reading: ReadingArgs,
    /// The live view of the best so far (Foxglove).
    #[command(flatten)]
    pub live: LiveArgs,
}

/// A validated `evolve`.
#[derive(Debug)]
pub struct EvolveConfig {
    ga: GaConfig,
    out: PathBuf,
    backend: BackendArgs,
    record: RecordMode,
    full_evaluations: bool,
    live: Option<LiveConfig>,
}

impl EvolveArgs {
    /// Checks the GA settings and the output directory (created if missing).
    pub fn validate(self) -> anyhow::Result<EvolveConfig> {
        let ga = GaConfig {
            task: self.task,
            synapse: self.synapse,
            population: self.population,
            generations: self
                .generations
                .unwrap_or_else(|| default_generations(self.task)),
            seed: self.seed,
            node_rule: self.node_rule,
            reading: self.reading.reading,
        };
        ga.validate()?;
        // a bad --live address is refused before anything is written
        let live = self.live.config()?;
        prepare_out_dir(&self.out, self.force)?;
        Ok(EvolveConfig {
            ga,
            out: self.out,
            backend: self.backend,
            record: self.record,
            full_evaluations: self.full_evaluations,
            live,
        })
    }
}

fn progress(total: u64) -> ProgressBar {
    super::progress_bar(total, "{elapsed_precise} [{bar:30}] gen {pos}/{len} {msg}")
}

fn message(s: &GenerationStats) -> String {
    let first = s
        .first_solved
        .map(|g| g.to_string())
        .unwrap_or_else(|| "-".into());
    format!("best {:.1} mean {:.1} first solved {first}", s.best, s.mean)
}

/// Runs the experiment with the chosen evaluator.
pub fn run(config: EvolveConfig) -> anyhow::Result<()> {
    let evaluator = config.backend.evaluator(&config.ga.reading)?;
    run_with(config, evaluator)
}

fn run_with<E: Evaluator>(config: EvolveConfig, evaluator: E) -> anyhow::Result<()> {
    let out = &config.out;
    let bar = progress(config.ga.generations);
    bar.set_message("evaluating generation 0");
    let rerun: Box<dyn Rerun> =
        if config.backend.backend == Backend::Graph && config.record != RecordMode::None {
            Box::new(config.backend.recording_worker("evolver_recorder")?)
        } else {
            Box::new(InProcessRerun)
        };
    let bags = RunFolder::new(out).bags();
    let stop: Option<Arc<dyn RecordingStop>> = if config.record == RecordMode::None {
        None
    } else {
        Some(Arc::new(SignalStop::install()?))
    };
    if config.record == RecordMode::All {
        eprintln!("warning: --record all writes one bag per evaluation into {} (several GB for a full run)", bags.display());
    }
    let mut recording = EvolveRecording::new(config.record, bags, &config.ga, rerun, stop)?;
    // before generation 0, so that --live-wait lets a viewer see it
    let mut live = match config.live {
        Some(live) => Some(LiveView::start(live, &config.ga)?),
        None => None,
    };
    let mut ga = Ga::new(config.ga.clone(), recording.evaluator(evaluator))?;
    ga.set_cutoff(!config.full_evaluations);
    recording.after_generation(&ga)?;
    if let Some(live) = &mut live {
        live.offer(&ga);
    }
    let mut rows = vec![ga.stats()];
    bar.set_message(message(&ga.stats()));
    while ga.generation() < config.ga.generations {
        let stats = ga.step()?;
        rows.push(stats.clone());
        bar.set_position(stats.generation);
        bar.set_message(message(&stats));
        recording.after_generation(&ga)?;
        if let Some(live) = &mut live {
            live.offer(&ga);
        }
        if stats.generation % CHECKPOINT_EVERY == 0 {
            write_atomic(
                &RunFolder::new(out).generations(),
                generations_csv::text(&rows).as_bytes(),
            )?;
        }
    }
    bar.finish();
    eprintln!(
        "{} evaluations, {} of them stopped at the population's worst fitness; {} robot steps",
        ga.evaluations(),
        ga.cut_short(),
        ga.robot_steps()
    );
    write_results(out, &ga, &rows, None)?;
    recording.finish(&ga)?;
    match live {
        Some(live) => live.finish(),
        None => Ok(()),
    }
}

/// Writes what a finished run leaves in the run folder `out` (`run_folder`):
/// `generations.csv` (`rows` under the header), `best_genome.json`, `population.json`, then
/// `timing` if given, and `summary.json` last, so that its presence marks the run complete
/// (`replicate` resumes by it). Every file is written atomically.
pub fn write_results<E: Evaluator>(
    out: &Path,
    ga: &Ga<E>,
    rows: &[GenerationStats],
    timing: Option<&RunTiming>,
) -> anyhow::Result<()> {
    let folder = RunFolder::new(out);
    write_atomic(
        &folder.generations(),
        generations_csv::text(rows).as_bytes(),
    )?;
    write_atomic(
        &folder.best_genome(),
        (ga.best().genome.to_json() + "\n").as_bytes(),
    )?;
    write_atomic(
        &folder.population(),
        (serde_json::to_string_pretty(ga.population())? + "\n").as_bytes(),
    )?;
    if let Some(timing) = timing {
        write_atomic(&folder.timing(), timing.to_json().as_bytes())?;
    }
    write_atomic(&folder.summary(), RunSummary::of(ga).to_json().as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{Cli, Command};
    use super::*;
    use clap::Parser;

    fn parse(args: &[&str]) -> Result<EvolveArgs, clap::Error> {
        let mut all = vec!["evolver_node", "evolve"];
        all.extend_from_slice(args);
        Cli::try_parse_from(all).map(|cli| match cli.command {
            Command::Evolve(a) => a,
            other => panic!("not evolve: {other:?}"),
        })
    }

    /// §9 defaults: population 100, seed 0, node rule text, 1000 / 500 generations.
    #[test]
    fn evolve_defaults_follow_section_9() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("o").to_string_lossy().into_owned();
        let a = parse(&[
            "--task",
            "phototaxis",
            "--synapse",
            "unipolar",
            "--out",
            &out,
        ])
        .unwrap();
        assert_eq!(
            (a.population, a.seed, a.node_rule, a.force),
            (100, 0, NodeRule::Text, false)
        );
        let c = a.validate().unwrap();
        assert_eq!(c.ga.generations, 1000);
        let c = parse(&[
            "--task",
            "tmaze",
            "--synapse",
            "constant",
            "--out",
            &out,
            "--node-rule",
            "tables",
        ])
        .unwrap()
        .validate()
        .unwrap();
        assert_eq!(
            (c.ga.generations, c.ga.node_rule, c.ga.synapse),
            (500, NodeRule::Tables, SynapseType::Constant)
        );
    }

    #[test]
    fn evolve_rejects_bad_settings() {
        assert!(parse(&[
            "--task",
            "phototaxis",
            "--synapse",
            "memristor",
            "--out",
            "x"
        ])
        .is_err());
        assert!(parse(&[
            "--task",
            "phototaxis",
            "--synapse",
            "bipolar",
            "--out",
            "x",
            "--node-rule",
            "both"
        ])
        .is_err());
        assert!(parse(&["--task", "phototaxis", "--synapse", "bipolar"]).is_err());
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().to_string_lossy().into_owned();
        let small = parse(&[
            "--task",
            "tmaze",
            "--synapse",
            "bipolar",
            "--out",
            &out,
            "--population",
            "1",
        ])
        .unwrap();
        assert!(small
            .validate()
            .unwrap_err()
            .to_string()
            .contains("population"));
        std::fs::write(dir.path().join("keep.txt"), "x").unwrap();
        let full = parse(&["--task", "tmaze", "--synapse", "bipolar", "--out", &out]).unwrap();
        assert!(full.validate().unwrap_err().to_string().contains("--force"));
        let forced = parse(&[
            "--task",
            "tmaze",
            "--synapse",
            "bipolar",
            "--out",
            &out,
            "--force",
        ])
        .unwrap();
        assert!(forced.validate().is_ok());
    }
}
