//! Bags in tests: a recorded bag's messages as the bag-comparing tests see them
//! (`graph_record.rs`, `faults_bags.rs`): each message's topic relative to its namespace, log
//! time and CDR bytes; and the shipped bag's evaluation, the one argument list every test
//! that re-makes it uses (here and in `evolver_node`'s tests).

use std::path::Path;

/// `(relative topic, log time, CDR bytes)` of every message of the bag `bag`, in file order.
pub fn messages(bag: &Path) -> Vec<(String, u64, Vec<u8>)> {
    let reader = snn_bag::BagReader::open(bag).expect("open the bag");
    reader
        .messages()
        .expect("read the messages")
        .map(|m| {
            let m = m.expect("a message");
            let topic = m.topic.rsplit('/').next().unwrap_or("").to_string();
            (topic, m.log_time, m.data)
        })
        .collect()
}

/// The shipped bag's genome, relative to the workspace (bags/README.md).
pub const SHIPPED_GENOME: &str = "bags/tmaze_unipolar_genome.json";

/// The evaluation the shipped bag holds run 0 of (bags/regenerate.sh): the shipped genome on
/// the T-maze as individual 324 of experiment seed 1, whose run 0 reaches R1 and then R2, so
/// the evaluation has 6 runs (24 430 robot steps). The arguments after `evaluate` or `record`
/// (the genome relative to the workspace; [`shipped_evaluation`] makes it absolute).
pub const SHIPPED_EVALUATION: [&str; 8] = [
    "--task",
    "tmaze",
    "--genome",
    SHIPPED_GENOME,
    "--seed",
    "1",
    "--individual",
    "324",
];

/// `command` followed by [`SHIPPED_EVALUATION`], its genome an absolute path (for a binary
/// run from any folder).
pub fn shipped_evaluation(command: &str) -> Vec<String> {
    let genome = crate::graph::workspace().join(SHIPPED_GENOME);
    std::iter::once(command.to_string())
        .chain(SHIPPED_EVALUATION.iter().map(|arg| match *arg {
            SHIPPED_GENOME => genome.to_string_lossy().into_owned(),
            other => other.to_string(),
        }))
        .collect()
}
