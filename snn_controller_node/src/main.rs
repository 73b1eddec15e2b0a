//! The `snn_controller_node` binary, the whole of this crate (the network is `snn_network`):
//! parses the command line and runs a subcommand.
//! The only place that turns an outcome into an exit code.

mod cli;
mod node;

use std::io::Write as _;
use std::process::ExitCode;

use anyhow::Context as _;
use snn_network::genome::Genome;
use snn_network::simulate::{format_reports, parse_inputs, simulate};

use cli::{Cli, Command, SimulateArgs};
use graph_runtime::cli::{parse_with_parameters, NodeCliError};
use graph_runtime::{Parameters, RosArgs};

fn main() -> ExitCode {
    let outcome = parse_args().and_then(|(cli, ros, declared)| match cli.command {
        Command::Simulate(args) => run_simulate(&args),
        Command::Run(args) => node::app::run(&args, &ros, declared),
    });
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("snn_controller_node: {err:#}");
            ExitCode::FAILURE
        }
    }
}

/// The process arguments: `--ros-args …` split off, each `-p name:=value` taken as the option
/// it names (an undeclared one refused), the rest parsed by clap (whose own errors, `--help`
/// included, exit here as clap does); with the parameters `run` declares.
fn parse_args() -> anyhow::Result<(Cli, RosArgs, Parameters)> {
    match parse_with_parameters(std::env::args(), "snn_controller") {
        Ok(parsed) => Ok(parsed),
        Err(NodeCliError::Clap(e)) => e.exit(),
        Err(e) => Err(e.into()),
    }
}

fn run_simulate(args: &SimulateArgs) -> anyhow::Result<()> {
    let genome_text = std::fs::read_to_string(&args.genome)
        .with_context(|| format!("reading genome {}", args.genome.display()))?;
    let genome = Genome::from_json(&genome_text, args.reading.sites)
        .with_context(|| format!("genome {}", args.genome.display()))?;
    let inputs_text = std::fs::read_to_string(&args.inputs)
        .with_context(|| format!("reading inputs {}", args.inputs.display()))?;
    let inputs =
        parse_inputs(&inputs_text).with_context(|| format!("inputs {}", args.inputs.display()))?;
    let reports = simulate(&genome, args.reading, &inputs)?;
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(format_reports(&reports).as_bytes())
        .and_then(|()| stdout.flush())
        .context("writing to stdout")?;
    Ok(())
}
