//! The worker's errors: why one attempt of a run failed ([`AttemptError`], which the
//! evaluation seam's retry policy asks [`AttemptError::retryable`]), and why a pair could not
//! be connected ([`ConnectError`]).

/// Why one attempt of a run failed.
#[derive(Debug, thiserror::Error)]
pub enum AttemptError {
    /// A service or the status topic did not answer in time.
    #[error("{what} timed out after {seconds} s")]
    Timeout {
        /// What was awaited.
        what: &'static str,
        /// The limit.
        seconds: f64,
    },
    /// A node refused a request (not retried: the same request would be refused again).
    #[error("{service} refused: {message}")]
    Refused {
        /// The service.
        service: &'static str,
        /// The node's reason.
        message: String,
    },
    /// A recorded run's messages were not all there (see `record`): made again.
    #[error("the recorded run is incomplete: {what}")]
    Incomplete {
        /// What is missing or wrong.
        what: String,
    },
    /// A whole run went by without a message on these topics (not retried: the pair does
    /// not publish them).
    #[error("nothing was published on {topics} during the run: record from a pair whose arena_sim and snn_controller run with --topics all")]
    Silent {
        /// The topics, comma separated.
        topics: String,
    },
    /// A topic a recording needs has no publisher in the pair's namespace.
    #[error("no publisher of {topic} in {seconds} s: record from a pair whose arena_sim and snn_controller run with --topics all")]
    NoPublisher {
        /// The topic's relative name.
        topic: &'static str,
        /// How long it was awaited.
        seconds: f64,
    },
    /// DDS reported an error.
    #[error("{what}: {reason}")]
    Dds {
        /// The operation.
        what: &'static str,
        /// ros2-client's error.
        reason: String,
    },
}

impl AttemptError {
    /// Whether trying the same run again can help.
    pub fn retryable(&self) -> bool {
        !matches!(
            self,
            AttemptError::Refused { .. }
                | AttemptError::Silent { .. }
                | AttemptError::NoPublisher { .. }
        )
    }
}

/// Why [`Worker::connect`](super::Worker::connect) failed.
#[derive(Debug, thiserror::Error)]
pub enum ConnectError {
    /// The evolver's side could not be made (participant, node, endpoints): a matter of
    /// this process's options or keystore, the same for every pair.
    #[error("worker {namespace}: {reason}")]
    Start {
        /// The pair's namespace.
        namespace: String,
        /// What failed.
        reason: String,
    },
    /// The pair's services or status publisher were not found in time.
    #[error("worker {namespace}: {source}")]
    Unreachable {
        /// The pair's namespace.
        namespace: String,
        /// What was awaited.
        source: AttemptError,
    },
}
