//! What every node binary does the same way around its DDS endpoints: the log subscriber
//! ([`init_logging`]) and a publish that a stalled reader cannot turn into an error
//! ([`publish_or_drop`]).

use ros2_client::Publisher;

use crate::{GraphError, DEFAULT_LOG_FILTER};

/// Logs to stderr with `RUST_LOG` if set, else `--ros-args --log-level LEVEL` (our code at
/// `LEVEL`, rustdds silent, ros2-client errors), else [`DEFAULT_LOG_FILTER`]. A second call
/// keeps the first subscriber.
pub fn init_logging(ros_level: Option<&str>) {
    let filter = std::env::var("RUST_LOG")
        .ok()
        .unwrap_or_else(|| match ros_level {
            Some(level) => format!("{level},rustdds=off,ros2_client=error"),
            None => DEFAULT_LOG_FILTER.to_owned(),
        });
    let _ = tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::new(filter))
        .with_writer(std::io::stderr)
        .try_init();
}

/// Publishes `m` on `topic`; a write that would block is dropped with a warning, not an
/// error: a reliable writer blocks when a reader it still counts as matched stopped
/// acknowledging (a killed peer, until its lease ends), and a node must outlive that (the
/// simulator re-sends lock-step frames; the evolver re-makes a stalled run).
pub fn publish_or_drop<M: serde::Serialize>(
    p: &Publisher<M>,
    m: M,
    topic: &str,
) -> Result<(), GraphError> {
    match p.publish(m) {
        Ok(()) => Ok(()),
        Err(ros2_client::WriteError::WouldBlock { .. }) => {
            tracing::warn!(
                topic,
                "publish would block (a matched reader stopped acknowledging): message dropped"
            );
            Ok(())
        }
        Err(e) => Err(GraphError::Publish {
            topic: topic.to_owned(),
            reason: e.to_string(),
        }),
    }
}
