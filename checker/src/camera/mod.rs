//! Calibrated cameras: pinhole model, lens distortion (`plumb_bob`, `rational_polynomial`,
//! `equidistant`), ROS `camera_info` files (raw or rectified streams), image
//! rectification and two-view epipolar geometry.
//!
//! Conventions (fixed for the whole crate): SI units; world right-handed with z up; pixels as
//! in OpenCV (origin top-left, u right, v down, pixel centres at integers). A camera's pose is
//! `world_from_optical`; the optical frame has z forward, x right, y down. Everything after
//! [`Rectifier`] works with the rectified pinhole camera (same `K`, no distortion).

mod camera_info;
mod distortion;
mod epipolar;
mod pinhole;
mod rectify;
#[cfg(test)]
mod test_lenses;
mod view;

pub use camera_info::{CameraInfo, ImageStream, Roi};
pub use distortion::Distortion;
pub use epipolar::{epipole, fundamental_matrix};
pub use pinhole::{Camera, Intrinsics, NEAR_PLANE, RawSource};
pub use rectify::Rectifier;
pub use view::WorkspaceView;
