//! Shared ROS 2 plumbing for the project's three nodes (`arena_sim`, `snn_controller`,
//! `evolver`), so that none of them repeats the DDS set-up:
//!
//! - [`GraphOptions`]: domain id, discovery range, service mapping, namespace and node name,
//!   resolved from defaults, the standard ROS 2 environment ([`EnvSettings`]), `--ros-args`
//!   ([`split_ros_args`]) and explicit options;
//! - [`GraphNode`]: a node on its own DDS participant bound to 127.0.0.1 by default, with its
//!   spinner running, and helpers that create publishers, subscriptions, servers and clients
//!   with names relative to the node's namespace, remapped by `-r from:=to` ([`Remap`]);
//! - [`qos`]: the profiles of INTERFACES.md;
//! - [`service`]: idempotent calls sent again until answered, and replies that never stop a
//!   node;
//! - [`GraphNode::lost`]: whether the node's DDS participant has stopped (a frozen and
//!   continued process; the node then builds a new one);
//! - [`Shutdown`]: a flag and future raised by SIGINT or SIGTERM;
//! - [`SecurityOptions`]: SROS2-style DDS Security from `ROS_SECURITY_*` and `--enclave`
//!   (the DDS side with the cargo feature `security`);
//! - [`foxglove`] (feature `foxglove`): the Foxglove live sink, a WebSocket server serving
//!   the messages as the bags hold them (cdr, ros2msg schemas), old clients' subprotocol name
//!   bridged;
//! - `cli` (feature `cli`, default): the clap options every node accepts, and one call that
//!   turns argv + environment into `GraphOptions`.
//!
//! This crate is an adapter layer: it knows DDS and threads, and nothing of the model.

#[cfg(feature = "cli")]
pub mod cli;
mod discovery;
mod error;
#[cfg(feature = "foxglove")]
pub mod foxglove;
mod liveness;
mod logging;
mod node;
mod options;
#[cfg(feature = "cli")]
mod parameters;
mod params_file;
pub mod permissions;
pub mod qos;
mod remap;
mod ros_args;
mod security;
pub mod service;
mod service_server;
mod shutdown;
mod typed;

pub use discovery::{
    parse_domain_id, DiscoveryRange, EnvSettings, ServiceMappingKind, MAX_DOMAIN_ID,
};
pub use error::GraphError;
pub use logging::{init_logging, publish_or_drop};
pub use node::{context, participant, resolve_name, GraphNode, WATCH_PERIOD};
pub use options::GraphOptions;
pub use params_file::params_file_parameters;
/// Parameters as (name, value) pairs, in the order given or declared.
pub type Parameters = Vec<(String, ros2_client::ParameterValue)>;

/// ros2-client's built-in parameter (every node has it; settable at run time).
pub const USE_SIM_TIME: &str = "use_sim_time";
pub use remap::{expand_name, remapped, Remap};
pub use ros_args::{parse_parameter_value, split_ros_args, RosArgs};
pub use security::{
    enclave_files, FileKind, SecurityOptions, SecurityPlan, SecurityStrategy, ENCLAVE_FILES,
    SECURITY_BUILT,
};
pub use service_server::{ServiceServer, FIRST_REPLY_SETTLE, REPLY_MATCH_WAIT};
pub use shutdown::Shutdown;

/// A `tracing` filter for node binaries when `RUST_LOG` is unset: warnings of our own code, and
/// only errors from ros2-client. rustdds is silenced: inside a loopback-only namespace it logs
/// harmless multicast and locator complaints (and errors while tearing down) on every run.
pub const DEFAULT_LOG_FILTER: &str = "warn,rustdds=off,ros2_client=error";

// Re-exported so the node binaries name one version of each.
pub use ros2_client;
pub use rustdds;
pub use smol;
pub use snn_msgs;
