//! Command-line parsing (clap derive) and dispatch. Each subcommand lives in its own file
//! under `src/cli/`: its arguments, their validation into a typed config, and its run.

mod backend;
mod bag;
mod evaluate;
mod evolve;
mod files;
mod job;
mod live;
mod readings;
mod record;
mod replay;
mod replicate;
mod report;
mod robustness;
mod scorer;
mod screen;
mod search;

use clap::{Parser, Subcommand};
use evolver::reading::Reading;

/// `--reading`: the paper's open choices (docs/model-notes/readings.md).
#[derive(Debug, Clone, clap::Args)]
pub struct ReadingArgs {
    /// The reading of the paper's open choices: `spec` (MODEL.md) or comma-separated
    /// key=value changes from it, e.g. `lowlow=stop,light=unoccluded`. Keys: lowlow, input,
    /// coincidence, light, noise, ir, bump, bulb, crossbar, r1-in-phase2, retests, solved,
    /// gens-to-solve, light-map, reverse, zones, roulette, tmaze-fitness, sites
    /// (docs/model-notes/readings.md); and the device models d2d, c2c, stuck-lrs,
    /// stuck-hrs, levels, sn, device-seed (docs/model-notes/devices.md).
    #[arg(long, default_value = "spec")]
    pub reading: Reading,
}

/// Evolve spiking controllers for the e-puck tasks, or make one evaluation.
#[derive(Debug, Parser)]
#[command(name = "evolver_node", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Evaluate one genome as the GA does (its trials: one run, or a T-maze run with its
    /// retests) and print JSON.
    #[command(visible_alias = "trial")]
    Evaluate(evaluate::EvaluateArgs),
    /// Run a steady-state GA experiment and write its results to a directory.
    Evolve(evolve::EvolveArgs),
    /// Replay a recorded trial bag: --check (re-run and compare), --drive, --plot OUT.
    Replay(replay::ReplayArgs),
    /// Record one evaluation as a rosbag2 bag (all runs, or --runs first), in process or from
    /// the graph: the one way to write a bag of one evaluation.
    Record(record::RecordArgs),
    /// Run the paper's study (tasks × synapse types × repeats) in parallel, resumably.
    Replicate(replicate::ReplicateArgs),
    /// Write REPORT.md, CSVs and Figures 5–10 of a replication directory.
    Report(report::ReportArgs),
    /// Re-create generation 0 under readings and score it against what the paper's tables fix.
    Screen(screen::ScreenArgs),
    /// Search the readings' space (steepest ascent from `spec`) by the screen's share score.
    Search(search::SearchArgs),
    /// Write READINGS.md: each reading's study beside `spec`'s: generation 0 and evolvability
    /// against what the paper's tables fix, Figure 10's plasticity of every final best, the
    /// paper's claims.
    Readings(readings::ReadingsArgs),
    /// Bag tools: `bag reindex` recovers a bag whose recording was killed.
    Bag(bag::BagArgs),
    /// Re-evaluate a genome on fresh seeds under increasing device-model levels (variation,
    /// faults) and print CSV: the robustness study's instrument.
    Robustness(robustness::RobustnessArgs),
}

/// Validates the arguments of the chosen subcommand and runs it.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Evaluate(args) => evaluate::run(args.validate()?),
        Command::Evolve(args) => evolve::run(args.validate()?),
        Command::Replay(args) => replay::run(args),
        Command::Record(args) => record::run(args),
        Command::Replicate(args) => replicate::run(args.validate()?),
        Command::Report(args) => report::run(args),
        Command::Screen(args) => screen::run(args.validate()?),
        Command::Search(args) => search::run(args),
        Command::Robustness(args) => robustness::run(args),
        Command::Readings(args) => readings::run(args),
        Command::Bag(args) => bag::run(args),
    }
}

/// Prints `text` and a newline on stdout. A closed stdout (`evolver_node evaluate … | head -1`)
/// ends the process quietly with status 0, as Unix tools do, instead of panicking as
/// `println!` does; any other write error ends it with status 1.
pub fn say(text: impl std::fmt::Display) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = writeln!(out, "{text}").and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("evolver_node: error: cannot write to stdout: {e}");
        std::process::exit(1);
    }
}

/// A progress bar of `len` steps drawn with the indicatif `template` (the commands' one
/// look: a 30-column bar of `=>`).
pub fn progress_bar(len: u64, template: &str) -> indicatif::ProgressBar {
    let style = indicatif::ProgressStyle::with_template(template)
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> ");
    indicatif::ProgressBar::new(len).with_style(style)
}
