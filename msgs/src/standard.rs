//! The standard ROS 2 messages the graph uses, field for field as ROS 2 (Jazzy, or Humble with
//! the `humble` feature) defines them: builtin_interfaces, std_msgs, geometry_msgs,
//! sensor_msgs, nav_msgs, rosgraph_msgs and std_srvs.

use serde::{Deserialize, Serialize};

use crate::message::{ros_message, ros_service};

/// `builtin_interfaces/msg/Time`: seconds and nanoseconds (simulation time in this project).
///
/// ```
/// use snn_msgs::Time;
/// let t = Time::from_nanos(1_064_000_000);
/// assert_eq!((t.sec, t.nanosec), (1, 64_000_000));
/// assert_eq!(t.to_nanos(), 1_064_000_000);
/// ```
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, Serialize, Deserialize,
)]
pub struct Time {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds within the second, `< 1e9`.
    pub nanosec: u32,
}

impl Time {
    /// Time from nanoseconds; saturates at `i32::MAX` seconds.
    pub fn from_nanos(nanos: u64) -> Time {
        let sec = (nanos / 1_000_000_000).min(i32::MAX as u64) as i32;
        let nanosec = (nanos % 1_000_000_000) as u32;
        Time { sec, nanosec }
    }

    /// Nanoseconds since zero; negative times count as zero.
    pub fn to_nanos(self) -> u64 {
        if self.sec < 0 {
            return 0;
        }
        self.sec as u64 * 1_000_000_000 + u64::from(self.nanosec)
    }
}
ros_message!(
    Time,
    "builtin_interfaces",
    "msg",
    "Time",
    "int32 sec\nuint32 nanosec\n",
    []
);

/// `std_msgs/msg/Header`: time stamp and coordinate frame.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Header {
    /// Time the data belongs to.
    pub stamp: Time,
    /// Coordinate frame id.
    pub frame_id: String,
}
ros_message!(
    Header,
    "std_msgs",
    "msg",
    "Header",
    "builtin_interfaces/Time stamp\nstring frame_id\n",
    [Time]
);

/// `geometry_msgs/msg/Vector3`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component.
    pub z: f64,
}
ros_message!(
    Vector3,
    "geometry_msgs",
    "msg",
    "Vector3",
    "float64 x\nfloat64 y\nfloat64 z\n",
    []
);

/// `geometry_msgs/msg/Point`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point {
    /// x coordinate, metres.
    pub x: f64,
    /// y coordinate, metres.
    pub y: f64,
    /// z coordinate, metres.
    pub z: f64,
}
ros_message!(
    Point,
    "geometry_msgs",
    "msg",
    "Point",
    "float64 x\nfloat64 y\nfloat64 z\n",
    []
);

/// `geometry_msgs/msg/Quaternion`; the default is the identity rotation (`w = 1`), as in ROS.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component.
    pub z: f64,
    /// w (scalar) component.
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

impl Quaternion {
    /// Rotation by `yaw` radians about +z.
    pub fn from_yaw(yaw: f64) -> Quaternion {
        let half = yaw / 2.0;
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: half.sin(),
            w: half.cos(),
        }
    }

    /// Yaw angle (rotation about +z) in radians, in (-π, π].
    pub fn yaw(&self) -> f64 {
        let siny = 2.0 * (self.w * self.z + self.x * self.y);
        let cosy = 1.0 - 2.0 * (self.y * self.y + self.z * self.z);
        siny.atan2(cosy)
    }
}
ros_message!(
    Quaternion,
    "geometry_msgs",
    "msg",
    "Quaternion",
    "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n",
    []
);

/// `geometry_msgs/msg/Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position, metres.
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}
ros_message!(
    Pose,
    "geometry_msgs",
    "msg",
    "Pose",
    "Point position\nQuaternion orientation\n",
    [Point, Quaternion]
);

/// `geometry_msgs/msg/Twist`: linear (m/s) and angular (rad/s) velocity.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity, m/s.
    pub linear: Vector3,
    /// Angular velocity, rad/s.
    pub angular: Vector3,
}
ros_message!(
    Twist,
    "geometry_msgs",
    "msg",
    "Twist",
    "Vector3 linear\nVector3 angular\n",
    [Vector3]
);

/// `geometry_msgs/msg/PoseWithCovariance`; covariance is row-major 6×6 (x, y, z, rotX, rotY, rotZ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// The pose.
    pub pose: Pose,
    /// Row-major 6×6 covariance.
    #[serde(with = "crate::fixed_array")]
    pub covariance: [f64; 36],
}

impl Default for PoseWithCovariance {
    fn default() -> Self {
        PoseWithCovariance {
            pose: Pose::default(),
            covariance: [0.0; 36],
        }
    }
}
ros_message!(
    PoseWithCovariance,
    "geometry_msgs",
    "msg",
    "PoseWithCovariance",
    "Pose pose\nfloat64[36] covariance\n",
    [Pose]
);

/// `geometry_msgs/msg/TwistWithCovariance`; covariance is row-major 6×6.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// The twist.
    pub twist: Twist,
    /// Row-major 6×6 covariance.
    #[serde(with = "crate::fixed_array")]
    pub covariance: [f64; 36],
}

impl Default for TwistWithCovariance {
    fn default() -> Self {
        TwistWithCovariance {
            twist: Twist::default(),
            covariance: [0.0; 36],
        }
    }
}
ros_message!(
    TwistWithCovariance,
    "geometry_msgs",
    "msg",
    "TwistWithCovariance",
    "Twist twist\nfloat64[36] covariance\n",
    [Twist]
);

/// `nav_msgs/msg/Odometry`: pose in `header.frame_id`, twist in `child_frame_id`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Odometry {
    /// Stamp and the pose's frame (`odom`).
    pub header: Header,
    /// The twist's frame (`base_link`).
    pub child_frame_id: String,
    /// Pose with covariance.
    pub pose: PoseWithCovariance,
    /// Twist with covariance.
    pub twist: TwistWithCovariance,
}
ros_message!(
    Odometry,
    "nav_msgs",
    "msg",
    "Odometry",
    "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n",
    [Header, PoseWithCovariance, TwistWithCovariance]
);

/// `rosgraph_msgs/msg/Clock`: the simulation time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Clock {
    /// Current simulation time.
    pub clock: Time,
}
ros_message!(
    Clock,
    "rosgraph_msgs",
    "msg",
    "Clock",
    "builtin_interfaces/Time clock\n",
    [Time]
);

/// `sensor_msgs/msg/Illuminance`: light in lux.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Illuminance {
    /// Stamp and sensor frame.
    pub header: Header,
    /// Illuminance, lux.
    pub illuminance: f64,
    /// Variance, 0 for unknown.
    pub variance: f64,
}
ros_message!(
    Illuminance,
    "sensor_msgs",
    "msg",
    "Illuminance",
    "std_msgs/Header header\nfloat64 illuminance\nfloat64 variance\n",
    [Header]
);

/// `sensor_msgs/msg/Range` as in ROS 2 Jazzy (with `variance`, after `range`).
#[cfg(not(feature = "humble"))]
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Range {
    /// Stamp and sensor frame.
    pub header: Header,
    /// [`Range::ULTRASOUND`] or [`Range::INFRARED`].
    pub radiation_type: u8,
    /// Arc of the sensor, rad.
    pub field_of_view: f32,
    /// Nearest measurable range, m.
    pub min_range: f32,
    /// Farthest measurable range, m.
    pub max_range: f32,
    /// Measured range, m.
    pub range: f32,
    /// Variance of `range`, 0 for unknown (Iron and later).
    pub variance: f32,
}

/// `sensor_msgs/msg/Range` as in ROS 2 Humble (no `variance`).
#[cfg(feature = "humble")]
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Range {
    /// Stamp and sensor frame.
    pub header: Header,
    /// [`Range::ULTRASOUND`] or [`Range::INFRARED`].
    pub radiation_type: u8,
    /// Arc of the sensor, rad.
    pub field_of_view: f32,
    /// Nearest measurable range, m.
    pub min_range: f32,
    /// Farthest measurable range, m.
    pub max_range: f32,
    /// Measured range, m.
    pub range: f32,
}

impl Range {
    /// `radiation_type` of an ultrasound sensor.
    pub const ULTRASOUND: u8 = 0;
    /// `radiation_type` of an infrared sensor (the e-puck's proximity sensors).
    pub const INFRARED: u8 = 1;
}

#[cfg(not(feature = "humble"))]
const RANGE_DEFINITION: &str = "uint8 ULTRASOUND=0\nuint8 INFRARED=1\nstd_msgs/Header header\nuint8 radiation_type\nfloat32 field_of_view\nfloat32 min_range\nfloat32 max_range\nfloat32 range\nfloat32 variance\n";
#[cfg(feature = "humble")]
const RANGE_DEFINITION: &str = "uint8 ULTRASOUND=0\nuint8 INFRARED=1\nstd_msgs/Header header\nuint8 radiation_type\nfloat32 field_of_view\nfloat32 min_range\nfloat32 max_range\nfloat32 range\n";
ros_message!(
    Range,
    "sensor_msgs",
    "msg",
    "Range",
    RANGE_DEFINITION,
    [Header]
);

/// `std_srvs/srv/Trigger` request. ROS gives an empty request one `uint8` member on the wire.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct TriggerRequest {
    /// Placeholder byte that an empty IDL struct carries; always 0.
    pub structure_needs_at_least_one_member: u8,
}
ros_message!(TriggerRequest, "std_srvs", "srv", "Trigger_Request", "", []);

/// `std_srvs/srv/Trigger` response.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct TriggerResponse {
    /// Whether the trigger worked.
    pub success: bool,
    /// Informational text, e.g. an error message.
    pub message: String,
}
ros_message!(
    TriggerResponse,
    "std_srvs",
    "srv",
    "Trigger_Response",
    "bool success\nstring message\n",
    []
);

/// Marker for the `std_srvs/srv/Trigger` service.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Trigger;
ros_service!(
    Trigger,
    "std_srvs",
    "Trigger",
    TriggerRequest,
    TriggerResponse
);

/// The ROS 2 distribution whose layouts this build uses (`"jazzy"`, or `"humble"` with the
/// `humble` feature); bags name it in `metadata.yaml`.
#[cfg(not(feature = "humble"))]
pub const ROS_DISTRO: &str = "jazzy";
/// The ROS 2 distribution whose layouts this build uses (`"jazzy"`, or `"humble"` with the
/// `humble` feature); bags name it in `metadata.yaml`.
#[cfg(feature = "humble")]
pub const ROS_DISTRO: &str = "humble";
