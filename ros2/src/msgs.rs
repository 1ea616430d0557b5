//! The ROS 2 messages argus reads and writes, laid out field for field as ROS 2 Jazzy defines
//! them (CDR serialises fields in declaration order, so the order here is the wire format):
//! `std_msgs`, `sensor_msgs`, `trajectory_msgs` and `diagnostic_msgs`. Time stamps are
//! `ros2_client`'s `builtin_interfaces::Time`; durations are [`Duration`] here, the same
//! two fields.
//!
//! Each type names its ROS type ([`RosMessage::TYPE`]) for creating topics.

use ros2_client::MessageTypeName;
pub use ros2_client::builtin_interfaces::Time;
use serde::{Deserialize, Serialize};

/// A message type with its ROS 2 package and type name.
pub trait RosMessage: Serialize + for<'de> Deserialize<'de> + Clone + 'static {
    /// `(package, type)`, as in `sensor_msgs/msg/Image`.
    const TYPE: (&'static str, &'static str);

    /// The type name for [`ros2_client`]'s topics.
    fn type_name() -> MessageTypeName {
        MessageTypeName::new(Self::TYPE.0, Self::TYPE.1)
    }
}

macro_rules! ros_type {
    ($t:ty, $pkg:literal, $name:literal) => {
        impl RosMessage for $t {
            const TYPE: (&'static str, &'static str) = ($pkg, $name);
        }
        impl ros2_client::Message for $t {}
    };
}

/// `builtin_interfaces/Duration`: seconds and nanoseconds (`0 ≤ nanosec < 10⁹`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Duration {
    /// Whole seconds (negative for negative durations).
    pub sec: i32,
    /// Nanoseconds added to `sec`.
    pub nanosec: u32,
}

impl Duration {
    /// The duration of `nanos` nanoseconds (saturating at the `i32` seconds range).
    pub fn from_nanos(nanos: i64) -> Self {
        let sec = nanos.div_euclid(1_000_000_000);
        let nanosec = nanos.rem_euclid(1_000_000_000) as u32;
        match i32::try_from(sec) {
            Ok(sec) => Duration { sec, nanosec },
            Err(_) if sec < 0 => Duration {
                sec: i32::MIN,
                nanosec: 0,
            },
            Err(_) => Duration {
                sec: i32::MAX,
                nanosec: 999_999_999,
            },
        }
    }

    /// Seconds.
    pub fn seconds(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }
}

/// `std_msgs/Header`: acquisition time and coordinate frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Acquisition time.
    pub stamp: Time,
    /// Coordinate frame.
    pub frame_id: String,
}

impl Header {
    /// A header stamped `stamp` in `frame_id`.
    pub fn new(stamp: Time, frame_id: &str) -> Self {
        Header {
            stamp,
            frame_id: frame_id.to_owned(),
        }
    }
}

/// `std_msgs/String`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StringMsg {
    /// The text.
    pub data: String,
}
ros_type!(StringMsg, "std_msgs", "String");

/// `std_msgs/Empty` (ROS gives empty messages one placeholder byte).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Empty {
    /// Always 0.
    pub structure_needs_at_least_one_member: u8,
}
ros_type!(Empty, "std_msgs", "Empty");

/// `sensor_msgs/Image`: an uncompressed image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Image {
    /// Acquisition time and optical frame.
    pub header: Header,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// Pixel encoding (`rgb8`, `bgr8`, `mono8`, `mono16`, ...).
    pub encoding: String,
    /// 1 when multi-byte channels are big-endian.
    pub is_bigendian: u8,
    /// Bytes per row.
    pub step: u32,
    /// `step · height` bytes.
    pub data: Vec<u8>,
}
ros_type!(Image, "sensor_msgs", "Image");

/// `sensor_msgs/CompressedImage` (Jazzy): a PNG or JPEG image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompressedImage {
    /// Acquisition time and optical frame.
    pub header: Header,
    /// `png` or `jpeg`, or image_transport's `"ORIG; CODEC compressed ..."` form.
    pub format: String,
    /// The encoded image.
    pub data: Vec<u8>,
}
ros_type!(CompressedImage, "sensor_msgs", "CompressedImage");

/// `sensor_msgs/RegionOfInterest`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RegionOfInterest {
    /// Leftmost pixel of the region.
    pub x_offset: u32,
    /// Topmost pixel of the region.
    pub y_offset: u32,
    /// Rows (0: full resolution).
    pub height: u32,
    /// Columns (0: full resolution).
    pub width: u32,
    /// Whether a rectified image of the region is wanted.
    pub do_rectify: bool,
}

/// `sensor_msgs/CameraInfo`: a camera's calibration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CameraInfo {
    /// Acquisition time and optical frame.
    pub header: Header,
    /// Calibrated rows.
    pub height: u32,
    /// Calibrated columns.
    pub width: u32,
    /// `plumb_bob`, `rational_polynomial`, `equidistant`, ...
    pub distortion_model: String,
    /// Distortion coefficients.
    pub d: Vec<f64>,
    /// Intrinsic matrix, row-major.
    pub k: [f64; 9],
    /// Rectification rotation, row-major.
    pub r: [f64; 9],
    /// Projection matrix of the rectified image, row-major 3 × 4.
    pub p: [f64; 12],
    /// Horizontal binning (0 or 1: none).
    pub binning_x: u32,
    /// Vertical binning (0 or 1: none).
    pub binning_y: u32,
    /// Region of interest.
    pub roi: RegionOfInterest,
}
ros_type!(CameraInfo, "sensor_msgs", "CameraInfo");

/// `sensor_msgs/JointState`: joint values by name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointState {
    /// Time of the state.
    pub header: Header,
    /// Joint names.
    pub name: Vec<String>,
    /// Positions (radians or metres), one per name.
    pub position: Vec<f64>,
    /// Velocities, one per name or empty.
    pub velocity: Vec<f64>,
    /// Efforts, one per name or empty.
    pub effort: Vec<f64>,
}
ros_type!(JointState, "sensor_msgs", "JointState");

/// `trajectory_msgs/JointTrajectoryPoint`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectoryPoint {
    /// Positions, in the trajectory's joint order.
    pub positions: Vec<f64>,
    /// Velocities.
    pub velocities: Vec<f64>,
    /// Accelerations.
    pub accelerations: Vec<f64>,
    /// Efforts (argus leaves them empty).
    pub effort: Vec<f64>,
    /// Time from the trajectory's start (its header stamp).
    pub time_from_start: Duration,
}

/// `trajectory_msgs/JointTrajectory`: what `joint_trajectory_controller` executes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectory {
    /// When the trajectory starts (zero: on receipt).
    pub header: Header,
    /// The joints, in the order of every point's values.
    pub joint_names: Vec<String>,
    /// The points, in time order.
    pub points: Vec<JointTrajectoryPoint>,
}
ros_type!(JointTrajectory, "trajectory_msgs", "JointTrajectory");

/// `diagnostic_msgs/KeyValue`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KeyValue {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// `diagnostic_msgs/DiagnosticStatus`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticStatus {
    /// [`DiagnosticStatus::OK`], `WARN`, `ERROR` or `STALE`.
    pub level: u8,
    /// What is reported on (`argus: camera cam0`).
    pub name: String,
    /// One line.
    pub message: String,
    /// The device.
    pub hardware_id: String,
    /// Figures.
    pub values: Vec<KeyValue>,
}

impl DiagnosticStatus {
    /// Level: all is well.
    pub const OK: u8 = 0;
    /// Level: a warning.
    pub const WARN: u8 = 1;
    /// Level: an error.
    pub const ERROR: u8 = 2;
    /// Level: no recent data.
    pub const STALE: u8 = 3;
}

/// `diagnostic_msgs/DiagnosticArray`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticArray {
    /// When.
    pub header: Header,
    /// One status per reported part.
    pub status: Vec<DiagnosticStatus>,
}
ros_type!(DiagnosticArray, "diagnostic_msgs", "DiagnosticArray");

/// `rosgraph_msgs/Clock`: simulated time on `/clock` (with `use_sim_time`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Clock {
    /// The time.
    pub clock: Time,
}
ros_type!(Clock, "rosgraph_msgs", "Clock");

/// `geometry_msgs/Vector3`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `geometry_msgs/Quaternion` (`w` last, as ROS orders it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// `geometry_msgs/Transform`: the child frame's origin and orientation in the parent frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// The child's origin, parent coordinates (metres).
    pub translation: Vector3,
    /// Rotates child-frame vectors into the parent frame.
    pub rotation: Quaternion,
}

/// `geometry_msgs/TransformStamped`: `header.frame_id` is the parent frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    /// Time and parent frame.
    pub header: Header,
    /// The child frame.
    pub child_frame_id: String,
    /// Child in parent.
    pub transform: Transform,
}

/// `tf2_msgs/TFMessage`: what `/tf` and `/tf_static` carry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TfMessage {
    /// The transforms.
    pub transforms: Vec<TransformStamped>,
}
ros_type!(TfMessage, "tf2_msgs", "TFMessage");
