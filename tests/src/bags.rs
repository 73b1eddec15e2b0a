//! A recorded bag's messages as the bag-comparing tests see them (`graph_record.rs`,
//! `faults_bags.rs`): each message's topic relative to its namespace, log time and CDR bytes.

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
