//! The QoS profiles INTERFACES.md asks for, in one place so both sides of a topic use the same:
//! sensor, command, status and clock topics reliable + volatile + keep-last 10 (INTERFACES.md
//! allows a best-effort clock; see `snn_msgs::topics::Qos::CLOCK`); best-effort for peers that need it;
//! services reliable + volatile + keep-last 10 for request and reply.
//!
//! (The per-topic choice lives in `snn_msgs`' topic table; these are the building blocks.)

use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::QosProfile;

/// Depth of the keep-last history on every reliable topic (INTERFACES.md).
pub const DEFAULT_DEPTH: usize = 10;

/// Reliable, volatile, keep-last `depth`: matched a Python Cyclone DDS peer both ways.
///
/// ```
/// use ros2_client::qos::{Durability, History, Reliability};
/// let qos = graph_runtime::qos::reliable(10);
/// assert!(matches!(qos.reliability, Reliability::Reliable { .. }));
/// assert_eq!(qos.durability, Durability::Volatile);
/// assert_eq!(qos.history, History::KeepLast { depth: 10 });
/// ```
pub fn reliable(depth: usize) -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth })
}

/// Reliable like [`reliable`] but transient-local: a late joiner gets the last `depth` samples.
pub fn latched(depth: usize) -> QosProfile {
    reliable(depth).durability(Durability::TransientLocal)
}

/// Best-effort, volatile, keep-last `depth` (e.g. rclcpp's `ClockQoS`). A best-effort *writer* does not
/// match a reliable *reader*: subscribe to such a topic with this profile too.
pub fn best_effort(depth: usize) -> QosProfile {
    QosProfile::subscription_default()
        .reliability_best_effort()
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth })
}

/// Request and reply QoS of every service (reliable, volatile, keep-last 10).
pub fn service() -> QosProfile {
    reliable(DEFAULT_DEPTH)
}
