//! `evolver_node replay BAG`: check a recorded trial by re-running it (`--check`), drive a
//! fresh controller with its recorded sensor frames (`--drive`), or draw its paths
//! (`--plot OUT.png|svg`). Without an action, `--check` is done.
//!
//! `--publish` (playing the bag onto a ROS 2 graph) is not offered: use `ros2 bag play BAG`
//! on a machine with ROS 2 (the bag is a standard rosbag2 folder).

use std::path::PathBuf;

use anyhow::bail;
use clap::Args;
use evolver_node::plot::plot_trial;
use evolver_node::replay::{check, drive, Outcome, RecordedTrial};

/// Arguments of `replay`.
#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// The bag folder (or its .mcap file).
    pub bag: PathBuf,
    /// Re-run the recorded genome and seeds in process and compare every message.
    #[arg(long)]
    pub check: bool,
    /// Feed the recorded sensor frames to a fresh controller and compare its commands.
    #[arg(long)]
    pub drive: bool,
    /// Draw the arena and the path of each run and phase to this .png or .svg file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Runs the requested actions; fails (exit code 1) when a comparison differs.
pub fn run(args: ReplayArgs) -> anyhow::Result<()> {
    let bag = RecordedTrial::load(&args.bag)?;
    let check_it = args.check || (!args.drive && args.plot.is_none());
    let mut failed = false;
    let mut show = |what: &str, outcome: Outcome| {
        failed |= !matches!(outcome, Outcome::Identical { .. });
        println!("{what}: {outcome}");
    };
    if check_it {
        show("check", check(&bag)?);
    }
    if args.drive {
        show("drive", drive(&bag)?);
    }
    if let Some(out) = &args.plot {
        plot_trial(&bag, out)?;
        println!("plot: wrote {}", out.display());
    }
    if failed {
        bail!("the bag differs from its replay");
    }
    Ok(())
}
