//! # argus-checker
//!
//! The multi-camera image-space collision predicate of "Multi-Camera Collision Detection
//! allowing for Object Occlusions", generalised to C cameras and an occlusion threshold θ.
//!
//! The crate takes a robot description (URDF), calibrated cameras, and camera frames in
//! memory; it builds per-camera scene images (obstacle and pseudo-obstacle pixels) and answers
//! whether a future configuration or a motion is free. It knows no scenario file format.
#![warn(missing_docs)]

pub mod camera;
mod checker;
mod config;
pub mod coverage;
mod error;
pub mod frames;
pub mod geometry;
pub mod mask;
mod motion;
pub mod predicate;
pub mod raster;
pub mod reconstruct;
mod reference;
pub mod robot;
pub mod scene;
pub mod silhouette;

pub use camera::Camera;
pub use checker::{Checker, CollisionReport, QueryScratch, Warning};
pub use config::CheckerConfig;
pub use coverage::Coverage;
pub use error::{CheckerError, Result};
pub use motion::MotionCheck;
pub use predicate::{CameraHit, Case, Reason, Verdict};
pub use reference::BuiltReference;
pub use robot::{GeometrySource, RobotModel};
pub use scene::{Scene, SceneCamera};
