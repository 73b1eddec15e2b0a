//! `evolver_record`: trials as rosbag2 bags, and what is done with a bag afterwards
//! (MODEL.md §10's recordings).
//!
//! - [`bag_recorder`]: a [`evolver::observer::Observer`] that writes the nodes' exact
//!   messages to a bag, from the runner's observations, under any reading;
//! - [`bag_recovery`]: the `trial`/`runs` records `bag reindex` rebuilds for a recovered bag;
//! - [`replay`]: `--check` and `--drive` against a bag, under the reading it was recorded
//!   under;
//! - [`plot`]: the arena and the recorded paths (Figure 9 style);
//! - [`rerun`]: re-running an evaluation into a bag (`record`, `evolve --record`),
//!   in process or on a [`rerun::Rerun`] backend, stopped cleanly by a [`rerun::RecordingStop`];
//! - [`run_status`]: a run's result read back from its `trial_status` messages (the graph's
//!   live ones, a bag's recorded ones).
//!
//! What this crate does NOT know: DDS and the ROS 2 graph (`snn_msgs` without its `dds`
//! feature; `replay --publish` is `evolver_graph::play`), the GA's loop, the report,
//! command lines, progress bars and clocks. It depends on `evolver` for the runner and the
//! record types, never the other way.

pub mod bag_recorder;
pub mod bag_recovery;
pub mod plot;
pub mod replay;
pub mod rerun;
pub mod run_status;
