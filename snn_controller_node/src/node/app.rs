//! `snn_controller_node run`: its options, the `--ros-args` split, logging, signals, the
//! optional start genome, then the node.

use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context as _;
use graph_runtime::cli::GraphArgs;
use graph_runtime::{EnvSettings, GraphOptions, Parameters, RosArgs, Shutdown};
use snn_msgs::SetGenomeRequest;
use snn_network::genome::Genome;

use super::state::NodeState;
use super::{InputMode, OutputSet};
use snn_network::genome::SiteRule;

/// Options of `run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Graph options.
    #[command(flatten)]
    pub graph: GraphArgs,
    /// Input mode: frame (sensor_frame from the simulator) or standard (ps*/ls* of a robot).
    #[arg(long, value_enum, default_value_t = InputMode::Frame)]
    pub input: InputMode,
    /// A genome to load at start (else the node waits for set_genome).
    #[arg(long, value_name = "G.json")]
    pub genome: Option<PathBuf>,
    /// Standard mode: robot step period in ms (64 on the e-puck).
    #[arg(long, default_value_t = 64, value_parser = graph_runtime::cli::millis_at_least::<1>)]
    pub period_ms: u64,
    /// Topics each answer is published on: all (INTERFACES.md) or frame (wheel_cmd only in
    /// frame mode, cmd_vel only in standard mode).
    #[arg(long, value_enum, default_value_t = OutputSet::All)]
    pub topics: OutputSet,
}

/// Runs the node until SIGINT/SIGTERM.
/// `declared`: the parameters the node declares, each option of `run` with its value.
pub fn run(args: &RunArgs, ros: &RosArgs, declared: Parameters) -> anyhow::Result<()> {
    graph_runtime::init_logging(ros.log_level.as_deref());
    let env = EnvSettings::from_process()?;
    let opts = args.graph.apply(
        GraphOptions::new("snn_controller")
            .with_env(&env)
            .with_ros_args(ros)
            .with_declared(declared),
    );
    let shutdown = Shutdown::on_signals()?;
    let mut controller = NodeState::default();
    if let Some(path) = &args.genome {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("reading genome {}", path.display()))?;
        let genome = Genome::from_json(&text, SiteRule::NoIo)
            .with_context(|| format!("genome {}", path.display()))?;
        let req = SetGenomeRequest {
            genome_json: text,
            synapse_type: genome.synapse.as_str().to_owned(),
            low_low: String::new(),
            reading: String::new(),
            for_trial: false,
            trial_id: 0,
        };
        let resp = controller.set_genome(&req);
        anyhow::ensure!(resp.accepted, "genome {}: {}", path.display(), resp.message);
    }
    super::run(
        &opts,
        args.input,
        args.topics,
        Duration::from_millis(args.period_ms),
        controller,
        &shutdown,
    )
}
