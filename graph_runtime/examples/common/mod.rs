//! What the spike examples share: the messages (from `snn_msgs`) and two spike-only endpoints,
//! and the command-line handling every node binary will repeat: program options from clap,
//! `--ros-args` from `graph_runtime`, merged into one `GraphOptions`.

#![allow(dead_code, unused_imports)] // each example uses part of this module

use graph_runtime::{split_ros_args, DiscoveryRange, GraphOptions, ServiceMappingKind};

pub use graph_runtime::snn_msgs::{Trigger, TriggerRequest, TriggerResponse, Twist, Vector3};
use graph_runtime::snn_msgs::{Qos, ServiceName, Topic};

/// Spike-only topic: pong sends every `cmd_vel` Twist back here.
pub const CMD_VEL_ECHO: Topic<Twist> = Topic::new("cmd_vel_echo", Qos::RELIABLE_10);
/// Spike-only service: pong answers "pong <n>".
pub const PONG_TRIGGER: ServiceName<Trigger> = ServiceName::new("pong/trigger");

/// The graph options every node accepts besides `--ros-args`.
#[derive(Debug, Clone, clap::Args)]
pub struct GraphArgs {
    /// ROS domain id (overrides ROS_DOMAIN_ID).
    #[arg(long)]
    pub domain_id: Option<u16>,
    /// Discovery range OFF | LOCALHOST | SUBNET (overrides ROS_AUTOMATIC_DISCOVERY_RANGE).
    #[arg(long)]
    pub discovery: Option<DiscoveryRange>,
    /// Service mapping: enhanced (default) | cyclone.
    #[arg(long)]
    pub service_mapping: Option<ServiceMappingKind>,
}

/// Parses the process' arguments: `--ros-args` sections by graph_runtime, the rest by clap.
pub fn parse_cli<C: clap::Parser>(default_node_name: &str, graph: impl Fn(&C) -> &GraphArgs) -> anyhow::Result<(C, GraphOptions)> {
    let mut argv = std::env::args();
    let program = argv.next().unwrap_or_else(|| default_node_name.to_owned());
    let (app_args, ros) = split_ros_args(argv)?;
    let cli = C::try_parse_from(std::iter::once(program).chain(app_args)).unwrap_or_else(|e| e.exit());
    let g = graph(&cli);
    if let Some(id) = g.domain_id {
        graph_runtime::parse_domain_id(&id.to_string(), "--domain-id")?;
    }
    let opts = GraphOptions::from_process(default_node_name, &ros)?
        .with_domain_id(g.domain_id)
        .with_discovery(g.discovery)
        .with_service_mapping(g.service_mapping);
    Ok((cli, opts))
}

/// Logs to stderr (stdout carries the examples' JSON lines), filtered by RUST_LOG (default `graph_runtime::DEFAULT_LOG_FILTER`).
pub fn init_logging() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| graph_runtime::DEFAULT_LOG_FILTER.into());
    tracing_subscriber::fmt().with_env_filter(filter).with_writer(std::io::stderr).init();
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
