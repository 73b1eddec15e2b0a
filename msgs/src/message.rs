//! The [`RosMessage`] and [`RosService`] traits: what every interface type knows about itself
//! (ROS type name, DDS type name, `.msg` text) and the rosbag2 schema text built from it.

use std::fmt::Debug;

use serde::{de::DeserializeOwned, Serialize};

/// Separator line between the blocks of a `ros2msg` schema text (80 `=`).
pub const SCHEMA_SEPARATOR: &str =
    "================================================================================";

/// Static description of one interface type: its names, `.msg` text and direct dependencies.
///
/// Built at compile time for every type of this crate; [`TypeInfo::schema_text`] turns it
/// into the full definition text a rosbag2 MCAP schema holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TypeInfo {
    /// ROS package, e.g. `"sensor_msgs"`.
    pub package: &'static str,
    /// `"msg"` for messages, `"srv"` for the request/response halves of a service.
    pub kind: &'static str,
    /// Type name inside the package, e.g. `"Range"` or `"Trigger_Request"`.
    pub name: &'static str,
    /// The type's own `.msg` text (field declarations, one a line).
    pub definition: &'static str,
    /// Types named in the definition's fields (not recursively).
    pub dependencies: &'static [&'static TypeInfo],
}

impl TypeInfo {
    /// Full ROS name, e.g. `"sensor_msgs/msg/Range"`.
    pub fn ros_type(&self) -> String {
        format!("{}/{}/{}", self.package, self.kind, self.name)
    }

    /// Name used on `MSG:` lines of a schema text: `"sensor_msgs/Range"`.
    pub fn short_name(&self) -> String {
        format!("{}/{}", self.package, self.name)
    }

    /// Every dependency, recursively, each once, in depth-first pre-order.
    pub fn all_dependencies(&self) -> Vec<&'static TypeInfo> {
        fn visit(info: &TypeInfo, out: &mut Vec<&'static TypeInfo>) {
            for dep in info.dependencies {
                if !out
                    .iter()
                    .any(|seen| seen.package == dep.package && seen.name == dep.name)
                {
                    out.push(dep);
                    visit(dep, out);
                }
            }
        }
        let mut out = Vec::new();
        visit(self, &mut out);
        out
    }

    /// The `ros2msg` schema text of rosbag2: this type's `.msg` text, then for each
    /// dependency a separator line, `MSG: pkg/Type` and that type's `.msg` text.
    pub fn schema_text(&self) -> String {
        let mut out = String::from(self.definition.trim_end());
        out.push('\n');
        for dep in self.all_dependencies() {
            out.push_str(SCHEMA_SEPARATOR);
            out.push('\n');
            out.push_str("MSG: ");
            out.push_str(&dep.short_name());
            out.push('\n');
            out.push_str(dep.definition.trim_end());
            out.push('\n');
        }
        out
    }
}

/// A ROS 2 message type whose Rust field order and types are exactly ROS 2's, so its serde
/// serialisation through CDR is the wire format.
///
/// ```
/// use snn_msgs::{RosMessage, Twist};
/// assert_eq!(Twist::ROS_TYPE, "geometry_msgs/msg/Twist");
/// assert_eq!(Twist::DDS_TYPE, "geometry_msgs::msg::dds_::Twist_");
/// assert!(Twist::schema_text().contains("MSG: geometry_msgs/Vector3"));
/// ```
pub trait RosMessage: Serialize + DeserializeOwned + Clone + Debug + PartialEq + Default {
    /// ROS package, e.g. `"geometry_msgs"`.
    const PACKAGE: &'static str;
    /// Type name inside the package, e.g. `"Twist"`.
    const NAME: &'static str;
    /// Full ROS name, e.g. `"geometry_msgs/msg/Twist"`.
    const ROS_TYPE: &'static str;
    /// DDS topic type name, e.g. `"geometry_msgs::msg::dds_::Twist_"`.
    const DDS_TYPE: &'static str;
    /// The type's own `.msg` text.
    const DEFINITION: &'static str;
    /// Names, definition and dependencies in one value.
    const INFO: TypeInfo;

    /// Full `ros2msg` schema text (definition plus dependency blocks) for bags.
    fn schema_text() -> String {
        Self::INFO.schema_text()
    }
}

/// A ROS 2 service type: a request and a response message.
///
/// ```
/// use snn_msgs::{RosService, RosMessage, Trigger};
/// assert_eq!(Trigger::ROS_TYPE, "std_srvs/srv/Trigger");
/// assert_eq!(<Trigger as RosService>::Request::DDS_TYPE, "std_srvs::srv::dds_::Trigger_Request_");
/// ```
pub trait RosService {
    /// Request message.
    type Request: RosMessage;
    /// Response message.
    type Response: RosMessage;
    /// ROS package, e.g. `"std_srvs"`.
    const PACKAGE: &'static str;
    /// Service name inside the package, e.g. `"Trigger"`.
    const NAME: &'static str;
    /// Full ROS name, e.g. `"std_srvs/srv/Trigger"`.
    const ROS_TYPE: &'static str;
}

/// Implements [`RosMessage`] for a struct: `ros_message!(Type, "pkg", "msg", "Name", DEF, [Dep, ..])`.
macro_rules! ros_message {
    ($ty:ty, $pkg:literal, $kind:literal, $name:literal, $def:expr, [$($dep:ty),* $(,)?]) => {
        impl $crate::message::RosMessage for $ty {
            const PACKAGE: &'static str = $pkg;
            const NAME: &'static str = $name;
            const ROS_TYPE: &'static str = concat!($pkg, "/", $kind, "/", $name);
            const DDS_TYPE: &'static str = concat!($pkg, "::", $kind, "::dds_::", $name, "_");
            const DEFINITION: &'static str = $def;
            const INFO: $crate::message::TypeInfo = $crate::message::TypeInfo {
                package: $pkg,
                kind: $kind,
                name: $name,
                definition: $def,
                dependencies: &[$(&<$dep as $crate::message::RosMessage>::INFO),*],
            };
        }
    };
}

/// Implements [`RosService`] for a marker type: `ros_service!(Marker, "pkg", "Name", Req, Resp)`.
macro_rules! ros_service {
    ($ty:ty, $pkg:literal, $name:literal, $req:ty, $resp:ty) => {
        impl $crate::message::RosService for $ty {
            type Request = $req;
            type Response = $resp;
            const PACKAGE: &'static str = $pkg;
            const NAME: &'static str = $name;
            const ROS_TYPE: &'static str = concat!($pkg, "/srv/", $name);
        }
    };
}

pub(crate) use ros_message;
pub(crate) use ros_service;
