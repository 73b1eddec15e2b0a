//! The QoS profiles INTERFACES.md asks for, in one place so both sides of a topic use the same:
//! sensor, command, status and clock topics reliable + volatile + keep-last 10 (INTERFACES.md
//! allows a best-effort clock; see `snn_msgs::topics::Qos::CLOCK`);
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

/// Request QoS of every service, and reply QoS of every client: reliable, volatile, keep-last
/// 10 (rclcpp's services default).
pub fn service() -> QosProfile {
    reliable(DEFAULT_DEPTH)
}

/// Reply QoS of every *server*: as [`service`] but transient-local (a late joiner gets the
/// last 10 samples).
///
/// A volatile writer never sends what it wrote before a reader matched (rustdds marks it as a
/// GAP), and a server can answer a client before it has matched that client's reply reader:
/// the client found the server first, sent, and the server's discovery of the client's reply
/// reader is still on its way. The answer would then be lost for good. A transient-local reply
/// writer sends its last 10 replies to a reader that matches late, so the answer arrives; the
/// client takes the one to its own request and drops the others (ros2-client matches replies by
/// request id). A transient-local writer matches volatile readers (rclpy's, ours), so this
/// changes nothing for them.
pub fn service_reply() -> QosProfile {
    reliable(DEFAULT_DEPTH).durability(Durability::TransientLocal)
}
