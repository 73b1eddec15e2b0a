//! ROS 2 interfaces of the graph (INTERFACES.md): the project's package `snn_msgs` (`msg/*.msg`,
//! `srv/*.srv` and their Rust twins), the standard messages the graph uses, the topic table with
//! typed topics and QoS, and CDR encoding as rosbag2 stores it.
//!
//! The default build is pure (serde + CDR, no DDS): libraries and the bag crate use it. Node
//! binaries enable feature `dds` for `ros2_client::Message` impls and QoS conversion. Feature
//! `humble` switches `sensor_msgs/msg/Range` to Humble's layout (no `variance`) and
//! [`ROS_DISTRO`] to `"humble"`.
//!
//! ```
//! use snn_msgs::{cdr, topics, RosMessage, Twist, Vector3};
//! let cmd = Twist { linear: Vector3 { x: 0.1, ..Default::default() }, ..Default::default() };
//! let bytes = cdr::to_cdr(&cmd).unwrap();
//! assert_eq!(bytes.len(), 4 + 6 * 8);
//! assert_eq!(cdr::from_cdr::<Twist>(&bytes).unwrap(), cmd);
//! assert_eq!(topics::CMD_VEL.ros_type(), Twist::ROS_TYPE);
//! ```

pub mod any;
pub mod cdr;
#[cfg(feature = "dds")]
pub mod dds;
pub mod error;
pub mod fixed_array;
pub mod message;
pub mod project;
pub mod reading;
pub mod scene;
pub mod standard;
pub mod topics;
pub mod type_hash;
pub mod units;

pub use any::{AnyMessage, KNOWN_TYPES};
pub use error::MsgError;
pub use message::{RosMessage, RosService, TypeInfo, SCHEMA_SEPARATOR};
pub use project::{
    Bumper, NetworkActivity, SensorFrame, SetGenome, SetGenomeRequest, SetGenomeResponse,
    StartTrial, StartTrialRequest, StartTrialResponse, TrialStatus, WheelCommand, TRIAL_CUT_FRAME,
};
pub use scene::{
    ColorRGBA, CompressedImage, Duration, Marker, MarkerArray, MeshFile, Path, PoseStamped,
    TFMessage, Transform, TransformStamped, UVCoordinate,
};
pub use standard::{
    Clock, Header, Illuminance, Odometry, Point, Pose, PoseWithCovariance, Quaternion, Range, Time,
    Trigger, TriggerRequest, TriggerResponse, Twist, TwistWithCovariance, Vector3, ROS_DISTRO,
};
pub use topics::{Qos, ServiceName, Topic};
