//! `[ros2]`: how a cell file's node sits in a ROS 2 graph — its domain and name, the topics
//! of the joint states and of the arm's trajectory controller, the frame-set window, and per
//! camera (`[[ros2.camera]]`) the image and calibration topics and whether the stream is raw
//! or rectified. Every key but the cameras has a documented default.

use serde::{Deserialize, Serialize};

use super::camera::{CameraSection, Intrinsics, Stream};
use super::rules::Rules;
use crate::error::Result;

/// `[ros2]` (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Ros2Section {
    /// DDS domain (`domain`, 0–232; default: `ROS_DOMAIN_ID` when the node starts, else 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub domain: Option<u16>,
    /// Node name (`node`, default `"argus"`).
    pub node: String,
    /// Node namespace (`namespace`, default `"/"`).
    pub namespace: String,
    /// `sensor_msgs/JointState` topic (`joint_states`, default `"/joint_states"`).
    pub joint_states: String,
    /// The controller's `trajectory_msgs/JointTrajectory` topic (`trajectory`, default
    /// `"/joint_trajectory_controller/joint_trajectory"`).
    pub trajectory: String,
    /// A frame set is each camera's latest frame captured within this many seconds of the
    /// newest (`window`, default 0.05, > 0).
    pub window: f64,
    /// Largest time between the joint states around a frame's stamp, seconds
    /// (`max_joint_gap`, default 0.02, > 0); a frame with a wider gap is not used.
    pub max_joint_gap: f64,
    /// How much later than the frame period a frame set may come, seconds (`frame_jitter`,
    /// default 0.01, >= 0): each trajectory runs to `frame period + frame_jitter + latency`
    /// after its frame set before it stops, and the reach covers that long.
    pub frame_jitter: f64,
    /// How far (joint-space norm, radians or metres) the measured joint state may be from the
    /// published motion, beyond the controller's interpolation bound, before argus holds the
    /// arm where it is (`tracking_tolerance`, default 0.005, > 0). The motion is certified for
    /// the published path: keep this within what the robot margin absorbs.
    pub tracking_tolerance: f64,
    /// Largest time between published trajectory points, seconds (`trajectory_period`,
    /// default 0.02, > 0).
    pub trajectory_period: f64,
    /// Reliability of the readers of images, calibrations and joint states
    /// (`sensor_reliability`, `"best_effort"` (default: matches every writer) or
    /// `"reliable"` (matches reliable writers only)).
    pub sensor_reliability: Reliability,
    /// History depth of every reader and writer (`history_depth`, default 4, 1–1000).
    pub history_depth: u32,
    /// Publish each camera's overlay as `sensor_msgs/Image` (`overlays`, default false).
    pub overlays: bool,
    /// Take time from `/clock` (`use_sim_time`, default false).
    pub use_sim_time: bool,
    /// The tf frame of the cell's world, in which `/tf_static` camera poses are composed
    /// (`world_frame`, default `"world"`).
    pub world_frame: String,
    /// How long the node waits at start for the `/tf_static` transforms of the cameras with a
    /// `tf_frame`, seconds (`tf_timeout`, default 10, > 0, at most 3600).
    pub tf_timeout: f64,
    /// One entry per `[[camera]]` (`[[ros2.camera]]`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub camera: Vec<Ros2Camera>,
}

impl Default for Ros2Section {
    fn default() -> Self {
        Ros2Section {
            domain: None,
            node: "argus".into(),
            namespace: "/".into(),
            joint_states: "/joint_states".into(),
            trajectory: "/joint_trajectory_controller/joint_trajectory".into(),
            window: 0.05,
            max_joint_gap: 0.02,
            frame_jitter: 0.01,
            tracking_tolerance: 0.005,
            trajectory_period: 0.02,
            sensor_reliability: Reliability::BestEffort,
            history_depth: 4,
            overlays: false,
            use_sim_time: false,
            world_frame: "world".into(),
            tf_timeout: 10.0,
            camera: Vec::new(),
        }
    }
}

/// DDS reliability of the node's sensor readers.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reliability {
    /// `"best_effort"`: matches best-effort and reliable writers.
    #[default]
    BestEffort,
    /// `"reliable"`: matches reliable writers only; lost samples are resent.
    Reliable,
}

/// `[[ros2.camera]]`: one camera's topics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ros2Camera {
    /// The `[[camera]]` it feeds (`name`).
    pub name: String,
    /// Its image topic (`image`): `sensor_msgs/Image`, or `CompressedImage` with
    /// `compressed = true`.
    pub image: String,
    /// Whether `image` carries `sensor_msgs/CompressedImage` (`compressed`, default false).
    #[serde(default)]
    pub compressed: bool,
    /// Its `sensor_msgs/CameraInfo` topic (`camera_info`; default none: the cell's
    /// calibration alone). A published calibration that disagrees with the cell's makes the
    /// camera untrusted until they agree.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub camera_info: Option<String>,
    /// Whether the images are the camera's raw ones (`"raw"`, `image_raw`) or the ROS
    /// pipeline's rectified ones (`"rect"`, `image_rect`) (`stream`; default: the
    /// `[[camera]]`'s own `stream` for a `camera_info` file, else `"raw"`). It must agree
    /// with the `[[camera]]`'s, so that nothing is rectified twice or not at all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stream: Option<Stream>,
    /// The camera's optical frame on `/tf_static` (`tf_frame`, e.g. `"cam0_optical_frame"`;
    /// x right, y down, z forward): its pose in `world_frame` replaces the `[[camera]]`'s,
    /// which may then be left out. Default none: the cell's pose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tf_frame: Option<String>,
}

impl Ros2Camera {
    /// The stream of this camera's images, given its `[[camera]]`.
    pub fn stream_of(&self, camera: &CameraSection) -> Stream {
        match (&self.stream, &camera.intrinsics) {
            (Some(s), _) => *s,
            (None, Intrinsics::CameraInfo { stream, .. }) => *stream,
            (None, Intrinsics::Inline(_)) => Stream::Raw,
        }
    }
}

/// A ROS topic or node name as argus accepts it: not empty, no whitespace, and made of
/// `/`, `~`, letters, digits and `_`.
fn ros_name(r: &Rules<'_>, field: &str, name: &str) -> Result<()> {
    r.non_empty(field, name)?;
    let ok = name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '/' | '~' | '_'));
    r.ensure(ok, field, || {
        format!("'{name}' is not a ROS name (letters, digits, '_', '/', '~')")
    })
}

/// A tf frame name: not empty, no whitespace.
fn frame_name(r: &Rules<'_>, field: &str, name: &str) -> Result<()> {
    r.non_empty(field, name)?;
    r.ensure(!name.chars().any(char::is_whitespace), field, || {
        format!("'{name}' is not a tf frame name (it has whitespace)")
    })
}

impl Ros2Section {
    /// Checks names, topics and times; every `[[camera]]` has exactly one
    /// `[[ros2.camera]]`, and every stream agrees with its camera's.
    pub(crate) fn validate(&self, cameras: &[CameraSection], r: &Rules<'_>) -> Result<()> {
        if let Some(d) = self.domain {
            r.ensure(d <= 232, "ros2.domain", || format!("{d} is over 232"))?;
        }
        ros_name(r, "ros2.node", &self.node)?;
        r.ensure(!self.node.contains('/'), "ros2.node", || {
            "a node name has no '/' (put it in ros2.namespace)".into()
        })?;
        ros_name(r, "ros2.namespace", &self.namespace)?;
        ros_name(r, "ros2.joint_states", &self.joint_states)?;
        ros_name(r, "ros2.trajectory", &self.trajectory)?;
        r.positive("ros2.window", self.window)?;
        r.positive("ros2.max_joint_gap", self.max_joint_gap)?;
        r.non_negative("ros2.frame_jitter", self.frame_jitter)?;
        r.ensure(
            (1..=1000).contains(&self.history_depth),
            "ros2.history_depth",
            || format!("{} is not within 1-1000", self.history_depth),
        )?;
        r.positive("ros2.tracking_tolerance", self.tracking_tolerance)?;
        r.positive("ros2.trajectory_period", self.trajectory_period)?;
        frame_name(r, "ros2.world_frame", &self.world_frame)?;
        r.positive("ros2.tf_timeout", self.tf_timeout)?;
        r.ensure(self.tf_timeout <= 3600.0, "ros2.tf_timeout", || {
            format!("{} s is over an hour", self.tf_timeout)
        })?;
        r.unique(
            self.camera.iter().map(|c| c.name.as_str()).enumerate(),
            |i| format!("ros2.camera[{i}].name"),
        )?;
        for (i, c) in self.camera.iter().enumerate() {
            let field = |k: &str| format!("ros2.camera[{i}].{k}");
            let Some(cam) = cameras.iter().find(|cam| cam.name == c.name) else {
                return Err(r.fail(
                    field("name"),
                    format!("no [[camera]] is named '{}'", c.name),
                ));
            };
            ros_name(r, &field("image"), &c.image)?;
            if let Some(info) = &c.camera_info {
                ros_name(r, &field("camera_info"), info)?;
            }
            if let Some(frame) = &c.tf_frame {
                frame_name(r, &field("tf_frame"), frame)?;
            }
            if let (Some(s), Intrinsics::CameraInfo { stream, .. }) = (&c.stream, &cam.intrinsics) {
                r.ensure(s == stream, &field("stream"), || {
                    format!("{s:?} here, {stream:?} in camera '{}'", cam.name)
                })?;
            }
        }
        for cam in cameras {
            r.ensure(
                self.camera.iter().any(|c| c.name == cam.name),
                "ros2.camera",
                || format!("camera '{}' has no [[ros2.camera]] entry", cam.name),
            )?;
        }
        Ok(())
    }
}
