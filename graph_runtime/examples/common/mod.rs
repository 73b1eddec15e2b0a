//! What the spike examples share: the messages (from `snn_msgs`) and two spike-only endpoints,
//! and the command-line handling every node binary will repeat (`graph_runtime::cli`).

#![allow(dead_code, unused_imports)] // each example uses part of this module

use graph_runtime::GraphOptions;

use graph_runtime::snn_msgs::{Qos, ServiceName, Topic};
pub use graph_runtime::snn_msgs::{Trigger, TriggerRequest, TriggerResponse, Twist, Vector3};

/// Spike-only topic: pong sends every `cmd_vel` Twist back here.
pub const CMD_VEL_ECHO: Topic<Twist> = Topic::new("cmd_vel_echo", Qos::RELIABLE_10);
/// Spike-only service: pong answers "pong <n>".
pub const PONG_TRIGGER: ServiceName<Trigger> = ServiceName::new("pong/trigger");

pub use graph_runtime::cli::GraphArgs;

/// Parses the process' arguments the way every node binary will: `graph_runtime::cli`.
pub fn parse_cli<C: clap::Parser>(
    default_node_name: &str,
    graph: impl Fn(&C) -> &GraphArgs,
) -> anyhow::Result<(C, GraphOptions)> {
    let env = graph_runtime::EnvSettings::from_process()?;
    match graph_runtime::cli::parse_node_cli::<C, _, _>(
        std::env::args(),
        default_node_name,
        &env,
        graph,
    ) {
        Ok((cli, opts, _ros)) => Ok((cli, opts)),
        Err(graph_runtime::cli::NodeCliError::Clap(e)) => e.exit(),
        Err(e) => Err(e.into()),
    }
}

/// Logs to stderr (stdout carries the examples' JSON lines), filtered by RUST_LOG (default `graph_runtime::DEFAULT_LOG_FILTER`).
pub fn init_logging() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| graph_runtime::DEFAULT_LOG_FILTER.into());
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .init();
}

/// Nearest-rank percentile of sorted samples.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// This process' resident set size in KiB (VmRSS of /proc/self/status), if readable.
pub fn rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
