//! Command line of the `snn_controller_node` binary (clap derive). Each subcommand is
//! one variant of [`Command`]; the ROS node is `run`.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// The spiking-network controller of the memristive SNN reproduction (MODEL.md §1–§4).
#[derive(Debug, Parser)]
#[command(name = "snn_controller_node", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a genome's network offline over a table of scaled sensor inputs.
    ///
    /// Reads INPUTS as CSV with the header `s0,s1,s2,s3,s4,s5` and one robot step per
    /// row (scaled inputs in [0, 1], MODEL.md §1 order: light 0, 2, 5, IR 0, 2, 5).
    /// Each row runs 21 processing steps (MODEL.md §3–§4) on one network that starts in
    /// its trial-start state. Prints CSV to stdout:
    /// `step,out0_spikes,out1_spikes,action,mean_weight,weight_changes`
    /// (mean weight after the step, 12 decimals).
    Simulate(SimulateArgs),
    /// Run the `snn_controller` ROS 2 node (frame or standard input mode) until
    /// SIGINT/SIGTERM; accepts `--ros-args` (namespace, node name, parameters).
    Run(crate::node::app::RunArgs),
}

/// Arguments of `simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Genome JSON file (format version 1, see the genome module).
    #[arg(long, value_name = "G.json")]
    pub genome: PathBuf,
    /// Inputs CSV file: header s0..s5, one robot step per row.
    #[arg(long, value_name = "IN.csv")]
    pub inputs: PathBuf,
    /// The network's reading of MODEL.md §1, §3.1 and §3.5: `spec`, or key=value changes
    /// with keys `input` (sum, mean-in, mean-arrived), `coincidence` (any, consecutive) and
    /// `sites` (no-io, io: the genome may then hold input→output connections), e.g.
    /// `input=mean-in,coincidence=consecutive` (docs/model-notes/readings.md).
    #[arg(long, default_value = "spec")]
    pub reading: snn_network::reading::NetworkReading,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simulate_parses_both_paths() {
        let cli = Cli::try_parse_from([
            "snn_controller_node",
            "simulate",
            "--genome",
            "g.json",
            "--inputs",
            "in.csv",
        ])
        .unwrap();
        let Command::Simulate(args) = cli.command else {
            panic!("not simulate")
        };
        assert_eq!(args.genome, PathBuf::from("g.json"));
        assert_eq!(args.inputs, PathBuf::from("in.csv"));
    }

    #[test]
    fn simulate_requires_inputs() {
        let err = Cli::try_parse_from(["snn_controller_node", "simulate", "--genome", "g.json"])
            .unwrap_err();
        assert!(err.to_string().contains("--inputs"), "{err}");
    }

    #[test]
    fn period_zero_is_refused_with_the_range() {
        let e = Cli::try_parse_from(["snn_controller_node", "run", "--period-ms", "0"])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--period-ms") && e.contains("expected 1 ms or more"),
            "{e}"
        );
        assert!(Cli::try_parse_from(["snn_controller_node", "run", "--period-ms", "1"]).is_ok());
    }

    #[test]
    fn a_subcommand_is_required() {
        assert!(Cli::try_parse_from(["snn_controller_node"]).is_err());
    }
}
