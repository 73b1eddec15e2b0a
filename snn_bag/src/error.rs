//! Errors of the bag writer and reader.

use std::path::PathBuf;

/// What went wrong writing or reading a bag.
#[derive(Debug, thiserror::Error)]
pub enum BagError {
    /// The MCAP file has no readable footer or summary: a recording killed mid-write, or a
    /// file cut off.
    #[error("{path} is damaged or cut off: it has no readable MCAP footer and summary (a recording killed mid-write?); `evolver_node bag reindex` recovers its complete chunks")]
    Damaged {
        /// The `.mcap` file.
        path: PathBuf,
        /// What the MCAP library found.
        #[source]
        source: mcap::McapError,
    },
    /// A file or folder could not be created, written, renamed or read.
    #[error("{action} {path}")]
    Io {
        /// What was being done, e.g. "cannot create".
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// The MCAP library refused a record or the file is not valid MCAP.
    #[error("MCAP file {path}")]
    Mcap {
        /// The `.mcap` file.
        path: PathBuf,
        /// The library's error.
        #[source]
        source: mcap::McapError,
    },
    /// A message could not be encoded or decoded.
    #[error("message on {topic}")]
    Msg {
        /// Topic of the message.
        topic: String,
        /// The CDR error.
        #[source]
        source: snn_msgs::MsgError,
    },
    /// The bag name is not usable as a folder name.
    #[error(
        "bag name {name:?} is invalid: expected a non-empty file name without '/' or leading '.'"
    )]
    BadBagName {
        /// The name given.
        name: String,
    },
    /// The topic name is not a valid ROS 2 name.
    #[error("topic name {name:?} is invalid: {reason}")]
    BadTopicName {
        /// The name given.
        name: String,
        /// What rule it breaks.
        reason: &'static str,
    },
    /// The topic already has a channel of another type.
    #[error("topic {topic} already carries {existing}; cannot add it again as {requested}")]
    TopicTypeConflict {
        /// Topic name.
        topic: String,
        /// Type of the existing channel.
        existing: String,
        /// Type asked for now.
        requested: &'static str,
    },
    /// The channel handle was made by another writer.
    #[error("channel for {topic} belongs to another bag writer")]
    ForeignChannel {
        /// Topic of the handle.
        topic: String,
    },
    /// The final bag folder exists already; a bag is never overwritten.
    #[error("bag {path} already exists; choose another name or remove it")]
    AlreadyExists {
        /// The folder.
        path: PathBuf,
    },
    /// A metadata record of this name was added before.
    #[error("metadata record {name:?} was already added (names must be unique; \"rosbag2\" is reserved)")]
    DuplicateMetadata {
        /// The record name.
        name: String,
    },
    /// A bag folder without any `.mcap` file.
    #[error("no .mcap file in bag folder {dir}")]
    NoMcapFile {
        /// The folder.
        dir: PathBuf,
    },
    /// The file is MCAP but lacks what a rosbag2 bag has.
    #[error("{path} is not a readable rosbag2 MCAP bag: {reason}")]
    NotABag {
        /// The file.
        path: PathBuf,
        /// What is missing.
        reason: String,
    },
    /// The message is of another type than the one asked for.
    #[error("message on {topic} is {stored}, not {requested}")]
    TypeMismatch {
        /// Topic of the message.
        topic: String,
        /// Type stored in the bag.
        stored: String,
        /// Type asked for.
        requested: &'static str,
    },
}
