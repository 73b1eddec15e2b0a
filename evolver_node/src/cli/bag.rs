//! `evolver_node bag reindex PATH`: the `ros2 bag reindex` of this project. Makes the bag a
//! killed recording left (`<name>.partial/`, no metadata.yaml, the MCAP file possibly cut
//! inside a record) or a bag whose `.mcap` file was cut readable again: every complete
//! chunk kept ([`snn_bag::recover`]), metadata.yaml written from what is there, and for a
//! trial bag the `trial`/`runs` records with `complete = false`
//! ([`evolver_record::bag_recovery`]). Prints what it kept, as JSON.

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, Subcommand};
use evolver_record::bag_recovery::{trial_records, TrialRecords};
use snn_bag::recover::{locate, salvage, write_recovered};

/// Arguments of `bag`.
#[derive(Debug, Args)]
pub struct BagArgs {
    /// What to do with the bag.
    #[command(subcommand)]
    pub command: BagCommand,
}

/// The `bag` subcommands.
#[derive(Debug, Subcommand)]
pub enum BagCommand {
    /// Recover a bag whose recording was killed (SIGKILL, power cut) or whose .mcap was cut.
    ///
    /// PATH is a bag folder (`<name>.partial/` or `<name>/`), the .mcap file inside one, or
    /// `<name>` when only `<name>.partial/` exists. Every complete chunk of the MCAP file is
    /// kept and written into a fresh MCAP file with its summary and indexes; the file as found
    /// stays beside it as `<file>.orig`. metadata.yaml is written from the messages kept
    /// (counts, time range, topics with types and QoS). A trial bag gets `trial` and `runs`
    /// records marked `complete = false`, so `replay --check` compares it with the re-run up
    /// to its last message. `<name>.partial/` is renamed to `<name>/` (refused if that
    /// exists): the recovered bag is a finished one. An intact bag only gets a fresh
    /// metadata.yaml.
    Reindex {
        /// The bag folder, its .mcap file, or the name of a bag left as `<name>.partial/`.
        path: PathBuf,
    },
}

/// Runs `bag reindex`.
pub fn run(args: BagArgs) -> anyhow::Result<()> {
    let BagCommand::Reindex { path } = args.command;
    let at = locate(&path)?;
    let found = salvage(&at.mcap_path)?;
    let (extra, kind) = match trial_records(&found) {
        TrialRecords::Present => (Vec::new(), "trial bag with its trial record"),
        TrialRecords::Unknown => (Vec::new(), "rosbag2 bag without trial metadata"),
        TrialRecords::Rebuilt(records) => (records, "trial bag, trial record rebuilt"),
    };
    let report = write_recovered(&at, &found, extra)
        .with_context(|| format!("cannot write the recovered bag {}", at.dir.display()))?;
    let topics: serde_json::Map<String, serde_json::Value> = report
        .topics
        .iter()
        .map(|t| (t.name.clone(), t.message_count.into()))
        .collect();
    let out = serde_json::json!({
        "bag": report.dir,
        "mcap": report.mcap_path,
        "original_kept_as": report.original,
        "kind": kind,
        "intact": found.intact(),
        "stopped": found.stopped,
        "chunks_kept": found.chunks,
        "bytes_kept": found.kept_bytes,
        "bytes_in_file": found.file_bytes,
        "message_count": report.message_count,
        "start_ns": report.start_ns,
        "duration_ns": report.duration_ns,
        "topics": topics,
    });
    super::say(serde_json::to_string_pretty(&out)?);
    Ok(())
}
