//! The binary's entry: logging, signals, command line (with `--ros-args`), then the node.
//! The one place that turns an outcome into an exit code.

use std::process::ExitCode;
use std::time::Duration;

use graph_runtime::cli::{parse_node_cli, NodeCliError};
use graph_runtime::{EnvSettings, Shutdown, DEFAULT_LOG_FILTER};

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
    init_logging(ros.log_level.as_deref());
    let shutdown = Shutdown::on_signals()?;
    let args = cli.run_args();
    let settings = SimSettings {
        default_mode: args.mode,
        resend: Duration::from_millis(args.resend_ms),
        period: Duration::from_millis(args.period_ms),
        topics: args.topics,
    };
    super::run(&opts, settings, &shutdown)
}

/// `RUST_LOG` if set, else `--ros-args --log-level`, else the graph default filter.
pub fn init_logging(ros_level: Option<&str>) {
    let filter = std::env::var("RUST_LOG")
        .ok()
        .unwrap_or_else(|| match ros_level {
            Some(level) => format!("{level},rustdds=off,ros2_client=error"),
            None => DEFAULT_LOG_FILTER.to_owned(),
        });
    let _ = tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::new(filter))
        .with_writer(std::io::stderr)
        .try_init();
}
