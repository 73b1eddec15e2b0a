//! The binary's entry: logging, signals, command line (with `--ros-args`), then the node.
//! The one place that turns an outcome into an exit code.

use std::process::ExitCode;
use std::time::Duration;

use graph_runtime::cli::{parse_node_cli, NodeCliError};
use graph_runtime::{EnvSettings, Shutdown};

use super::SimSettings;
use crate::cli::Cli;

/// Runs the node; errors go to stderr with exit code 1.
pub fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("arena_sim_node: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> anyhow::Result<()> {
    let env = EnvSettings::from_process()?;
    let (cli, opts, ros) =
        match parse_node_cli::<Cli, _, _>(std::env::args(), "arena_sim", &env, |c| {
            &c.run_args().graph
        }) {
            Ok(parsed) => parsed,
            Err(NodeCliError::Clap(e)) => e.exit(),
            Err(e) => return Err(e.into()),
        };
    graph_runtime::init_logging(ros.log_level.as_deref());
    let shutdown = Shutdown::on_signals()?;
    let args = cli.run_args();
    let settings = SimSettings {
        default_mode: args.mode,
        resend: Duration::from_millis(args.resend_ms),
        period: Duration::from_millis(args.period_ms),
        topics: args.topics,
    };
    // Before the node, so that "foxglove: serving on" comes before the ready line.
    let fox = args.foxglove.start("arena_sim", 1.0)?;
    super::run(&opts, settings, fox.as_ref(), &shutdown)
}
