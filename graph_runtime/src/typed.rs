//! Endpoints from `snn_msgs`' typed topic table: the topic's name, ROS type and QoS come from one
//! declaration (`snn_msgs::topics::CMD_VEL` etc.), so publisher and subscriber cannot disagree.

use ros2_client::{Client, Message, Publisher, QosProfile, Server, Subscription};
use snn_msgs::topics::{ServiceName, Topic};
use snn_msgs::{RosMessage, RosService};

use crate::{GraphError, GraphNode};

impl GraphNode {
    /// A publisher on `topic` (name relative to this node's namespace, QoS from the table).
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
        self.publisher(
            topic.name(),
            T::PACKAGE,
            T::NAME,
            &QosProfile::from(topic.qos()),
        )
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
    ) -> Result<Server<S::Request, S::Response>, GraphError>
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
