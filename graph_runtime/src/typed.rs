//! Endpoints from `snn_msgs`' typed topic table: the topic's name, ROS type and QoS come from one
//! declaration (`snn_msgs::topics::CMD_VEL` etc.), so publisher and subscriber cannot disagree.

use ros2_client::{Client, Message, Publisher, QosProfile, Subscription};
use snn_msgs::topics::{ServiceName, Topic};
use snn_msgs::{RosMessage, RosService};

use crate::{GraphError, GraphNode};

/// The topics a lock-step trial waits on (a frame and its answer every step, the status every
/// 64 steps and at the end): their writers heartbeat every [`crate::qos::REPAIR_HEARTBEAT`]
/// ([`crate::qos::writer`]), so that a lost sample costs milliseconds, not a re-send.
pub const LOCKSTEP_WAITS_ON: [&str; 3] = [
    snn_msgs::topics::SENSOR_FRAME.name(),
    snn_msgs::topics::WHEEL_CMD.name(),
    snn_msgs::topics::TRIAL_STATUS.name(),
];

impl GraphNode {
    /// A publisher on `topic` (name relative to this node's namespace, QoS from the table; the
    /// writer of a topic in [`LOCKSTEP_WAITS_ON`] with [`crate::qos::writer`]'s heartbeat).
    ///
    /// ```no_run
    /// use graph_runtime::{GraphNode, GraphOptions};
    /// use snn_msgs::{topics, Twist};
    /// let mut node = GraphNode::start(&GraphOptions::new("snn_controller")).unwrap();
    /// let cmd_vel = node.publish_to(&topics::CMD_VEL).unwrap();
    /// cmd_vel.publish(Twist::default()).unwrap();
    /// ```
    pub fn publish_to<T: RosMessage + Message>(
        &mut self,
        topic: &Topic<T>,
    ) -> Result<Publisher<T>, GraphError> {
        let qos = QosProfile::from(topic.qos());
        let qos = if LOCKSTEP_WAITS_ON.contains(&topic.name()) {
            crate::qos::writer(&qos)
        } else {
            qos
        };
        self.publisher(topic.name(), T::PACKAGE, T::NAME, &qos)
    }

    /// A subscription to `topic`.
    pub fn subscribe_to<T: RosMessage + Message + 'static>(
        &mut self,
        topic: &Topic<T>,
    ) -> Result<Subscription<T>, GraphError> {
        self.subscription(
            topic.name(),
            T::PACKAGE,
            T::NAME,
            &QosProfile::from(topic.qos()),
        )
    }

    /// A server for `service` with this node's service mapping.
    pub fn serve<S>(
        &mut self,
        service: &ServiceName<S>,
    ) -> Result<crate::ServiceServer<S::Request, S::Response>, GraphError>
    where
        S: RosService,
        S::Request: Message + 'static,
        S::Response: Message + 'static,
    {
        self.server(service.name(), S::PACKAGE, S::NAME)
    }

    /// A client of `service` with this node's service mapping.
    pub fn client_of<S>(
        &mut self,
        service: &ServiceName<S>,
    ) -> Result<Client<S::Request, S::Response>, GraphError>
    where
        S: RosService,
        S::Request: Message + 'static,
        S::Response: Message + 'static,
    {
        self.client(service.name(), S::PACKAGE, S::NAME)
    }
}
