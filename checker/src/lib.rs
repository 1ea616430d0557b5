//! # argus-checker
//!
//! The multi-camera image-space collision predicate of "Multi-Camera Collision Detection
//! allowing for Object Occlusions", generalised to C cameras and an occlusion threshold θ.
//!
//! The crate takes a robot description (URDF), calibrated cameras, and camera frames in
//! memory; it builds per-camera scene images (obstacle and pseudo-obstacle pixels) and answers
//! whether a future configuration or a motion is free. It knows no scenario file format.
#![warn(missing_docs)]

mod error;
pub mod geometry;
pub mod mask;
pub mod robot;

pub use error::{CheckerError, Result};
pub use robot::RobotModel;
