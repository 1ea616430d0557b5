//! The checker's one error type: structured values naming the file, element or joint at fault.

use std::path::PathBuf;

/// Everything that can go wrong while loading a robot or cameras, or answering a query.
///
/// Variants carry the offending names and numbers so a caller can print one clear line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CheckerError {
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
    },
    /// A URDF document did not parse.
    #[error("URDF {path} does not parse: {message}")]
    UrdfParse {
        /// The URDF file (or `<string>`).
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A URDF is structurally invalid (no root, cycle, joint naming an unknown link, ...).
    #[error("URDF {path}: {what}")]
    UrdfStructure {
        /// The URDF file.
        path: PathBuf,
        /// What is wrong, naming the element.
        what: String,
    },
    /// Geometry the loader cannot represent (it is never skipped: a skipped link is a false "free").
    #[error("link '{link}', {element}: {reason}")]
    UnsupportedGeometry {
        /// The link that owns the element.
        link: String,
        /// Which element, e.g. `visual[1]` or `attached[0]`.
        element: String,
        /// Why it cannot be represented.
        reason: String,
    },
    /// A scene without a θ-hull given to a checker whose method is the hull (a scene built by
    /// a checker with the paper's method, or assembled by hand: see `Checker::rebuild_hull`).
    #[error("the scene has no θ-hull but the checker's method is the hull")]
    SceneWithoutHull,
    /// A scene built for the θ-hull given to a checker using the paper's predicate: it has no
    /// pseudo-obstacles and, from live frames, no pixel growth.
    #[error("the scene was built for the θ-hull but the checker's method is the paper's predicate")]
    SceneForHull,
    /// The θ-hull's voxel grid would be too large for the workspace box.
    #[error(
        "θ-hull of {leaves:.3e} voxels of {voxel_m} m is too large (at most {max:.3e}): raise checker.hull_voxel_m"
    )]
    HullTooLarge {
        /// Voxels the box needs.
        leaves: f64,
        /// The leaf edge.
        voxel_m: f64,
        /// The cap.
        max: f64,
    },
    /// A link has geometry of the other kind but none of the selected kind.
    #[error(
        "link '{link}' has <{present}> geometry but no <{selected}> geometry (the checker uses {selected} geometry)"
    )]
    MissingGeometry {
        /// The link.
        link: String,
        /// The selected kind (`visual` or `collision`).
        selected: &'static str,
        /// The kind the link has.
        present: &'static str,
    },
    /// The robot has no geometry of the selected kind at all: nothing could ever be in collision.
    #[error("robot '{robot}' has no <{selected}> geometry at all")]
    NoGeometry {
        /// The robot's name.
        robot: String,
        /// The selected kind.
        selected: &'static str,
    },
    /// A mesh file is missing or unreadable.
    #[error("link '{link}', {element}: mesh {path}: {reason}")]
    Mesh {
        /// The link that references the mesh.
        link: String,
        /// The referencing element (`visual[i]` or `collision[i]`).
        element: String,
        /// The mesh file (resolved path, or the URI when it could not be resolved).
        path: PathBuf,
        /// What went wrong.
        reason: String,
    },
    /// A joint name given by the user is not a movable joint of the robot.
    #[error("unknown joint '{name}' (movable joints: {known})")]
    UnknownJoint {
        /// The name given.
        name: String,
        /// The movable joints of the robot, comma-separated.
        known: String,
    },
    /// A configuration given by joint name lacks a configuration joint.
    #[error("joint '{name}' is missing from the named configuration (given: {given})")]
    MissingJoint {
        /// The configuration joint not given.
        name: String,
        /// The names given, comma-separated.
        given: String,
    },
    /// A named configuration gives a mimic or held joint a value its configuration does not.
    #[error(
        "joint '{joint}': {value} given, but the configuration makes it {expected} (it follows '{driver}')"
    )]
    JointDisagrees {
        /// The mimic or held joint.
        joint: String,
        /// The value given.
        value: f64,
        /// The value the configuration gives it.
        expected: f64,
        /// The joint it follows (itself for a held joint).
        driver: String,
    },
    /// An SRDF file is unreadable or malformed.
    #[error("{path}: {reason}")]
    Srdf {
        /// The SRDF file.
        path: std::path::PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A link name given by the user is not a link of the robot.
    #[error("unknown link '{name}'")]
    UnknownLink {
        /// The name given.
        name: String,
    },
    /// A configuration has the wrong number of values.
    #[error("configuration has {input} values, the robot has {required} joints")]
    DofMismatch {
        /// Values given.
        input: usize,
        /// Values required.
        required: usize,
    },
    /// A configuration value is NaN or infinite.
    #[error("joint '{joint}' value {value:?} is not finite")]
    NotFinite {
        /// The joint.
        joint: String,
        /// The value.
        value: f64,
    },
    /// A configuration value is outside the joint's limits.
    #[error("joint '{joint}' value {value:?} is outside its limits [{min:?}, {max:?}]")]
    OutOfLimit {
        /// The joint.
        joint: String,
        /// The value.
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// A numeric parameter is invalid (negative size, zero focal length, ...).
    #[error("{what} = {value}: {reason}")]
    InvalidParameter {
        /// Which parameter, e.g. `camera 'cam0' fx` or `attached[0] size`.
        what: String,
        /// Its value, formatted.
        value: String,
        /// The rule it breaks.
        reason: String,
    },
    /// Fewer than two cameras.
    #[error("{count} camera(s) given; at least 2 are needed")]
    TooFewCameras {
        /// Cameras given.
        count: usize,
    },
    /// θ must be smaller than the number of cameras.
    #[error("theta = {theta} must be smaller than the number of cameras ({cameras})")]
    ThetaTooLarge {
        /// The θ given.
        theta: usize,
        /// Number of cameras.
        cameras: usize,
    },
    /// The cameras' images would need more memory than argus may use.
    #[error(
        "{cameras} cameras of {megapixels:.1} MP in all need about {needed_gib:.1} GiB under the {} method, more than the {limit_gib:.1} GiB argus may use here; use fewer or smaller cameras{}",
        method.as_str(),
        if *method == crate::Method::Paper { " or the theta-hull" } else { "" }
    )]
    TooMuchMemory {
        /// Number of cameras.
        cameras: usize,
        /// Their pixels in all, millions.
        megapixels: f64,
        /// The collision method.
        method: crate::Method,
        /// The estimate, GiB.
        needed_gib: f64,
        /// The limit, GiB.
        limit_gib: f64,
    },
    /// A camera sees none of the workspace box.
    #[error(
        "camera '{camera}' sees none of the workspace box (in its image, where the rectified image has a raw pixel)"
    )]
    CameraSeesNoWorkspace {
        /// The camera.
        camera: String,
    },
    /// An image does not have its camera's size.
    #[error(
        "{what}: image is {width}x{height}, camera '{camera}' is {expected_width}x{expected_height}"
    )]
    ImageSize {
        /// Which image (file name or role).
        what: String,
        /// The camera.
        camera: String,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
        /// Camera width.
        expected_width: u32,
        /// Camera height.
        expected_height: u32,
    },
    /// An image could not be decoded or encoded.
    #[error("image {path}: {message}")]
    Image {
        /// The image file.
        path: PathBuf,
        /// The codec's message.
        message: String,
    },
    /// A ROS camera_info file is malformed.
    #[error("camera_info {path}: {message}")]
    CameraInfo {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The number of per-camera inputs does not match the number of cameras.
    #[error("{what}: {given} given for {cameras} cameras")]
    CameraCountMismatch {
        /// Which input (e.g. `current frames`).
        what: String,
        /// How many were given.
        given: usize,
        /// How many cameras there are.
        cameras: usize,
    },
    /// A reference band built for another camera.
    #[error("reference band of camera '{band}' given for camera '{camera}'")]
    ReferenceCamera {
        /// The camera the band was built for.
        band: String,
        /// The camera it was given for.
        camera: String,
    },
    /// Under the paper's predicate, a healthy camera of a live frame set captured at another
    /// instant than the frame-set time (its reconstruction combines cameras at one instant).
    #[error(
        "camera '{camera}' captured {offset_s} s from the frame-set time; the paper's predicate needs every camera at one instant (use method = \"hull\")"
    )]
    CaptureOffset {
        /// The camera.
        camera: String,
        /// Frame-set time minus capture time, seconds.
        offset_s: f64,
    },
    /// A camera has no reference frame yet.
    #[error("camera '{camera}' has no reference frame")]
    MissingReference {
        /// The camera.
        camera: String,
    },
    /// A URDF joint type the robot model cannot represent (floating, planar, spherical).
    ///
    /// Such joints are never treated as fixed: that would place links where they are not.
    #[error("URDF {path}: joint '{joint}' has unsupported type '{kind}'")]
    UnsupportedJoint {
        /// The URDF file (or `<string>`).
        path: PathBuf,
        /// The joint.
        joint: String,
        /// Its URDF type, e.g. `floating`.
        kind: String,
    },
}

impl CheckerError {
    /// [`CheckerError::ImageSize`]: `what` of camera `camera` is `got` (width, height) where
    /// `expected` was needed.
    pub fn image_size(
        what: impl Into<String>,
        camera: impl Into<String>,
        got: (u32, u32),
        expected: (u32, u32),
    ) -> Self {
        CheckerError::ImageSize {
            what: what.into(),
            camera: camera.into(),
            width: got.0,
            height: got.1,
            expected_width: expected.0,
            expected_height: expected.1,
        }
    }
}

/// Result with [`CheckerError`].
pub type Result<T, E = CheckerError> = std::result::Result<T, E>;
