//! # argus-checker
//!
//! Multi-camera collision checking with object occlusions: the robot, its cameras and their
//! difference images decide whether a future configuration or motion is free, with at most θ
//! of C cameras allowed to miss an obstacle. Two methods ([`Method`]): the **θ-hull**
//! (default, [`hull`]), the 3-D set of points the cameras cannot vouch are free, which the
//! robot's configuration must not meet; and the image-space predicate of "Multi-Camera
//! Collision Detection allowing for Object Occlusions" with its pseudo-obstacles and the cases
//! of its Table 1, generalised to C cameras ([`predicate`]).
//!
//! The crate takes a robot description (URDF), calibrated cameras, and camera frames in
//! memory; it builds per-camera scene images (obstacle and pseudo-obstacle pixels) and answers
//! whether a future configuration or a motion is free. It knows no scenario file format.
//!
//! A box sliding along x, two cameras, and one small object seen by both: the configuration
//! that puts the box onto the object is a collision seen in every camera (Table 1 case d),
//! one far from it is free (case a); the θ-hull agrees. Real frames go through [`Checker::set_reference`] and
//! [`Checker::scene`]; here the foreground masks are drawn directly.
//!
//! ```
//! use std::path::Path;
//! use argus_checker::camera::{Camera, Intrinsics};
//! use argus_checker::geometry::WorkspaceBox;
//! use argus_checker::mask::Mask;
//! use argus_checker::robot::LoadOptions;
//! use argus_checker::{Case, Checker, CheckerConfig, Method, RobotModel};
//! use nalgebra::Point3;
//!
//! let urdf = r#"<robot name="slider">
//!   <link name="base"/>
//!   <link name="body"><visual><geometry><box size="0.2 0.2 0.4"/></geometry></visual></link>
//!   <joint name="x" type="prismatic">
//!     <parent link="base"/><child link="body"/><origin xyz="0 0 0.2"/><axis xyz="1 0 0"/>
//!     <limit lower="-0.8" upper="0.8" velocity="1" effort="1"/>
//!   </joint>
//! </robot>"#;
//! let robot = RobotModel::from_urdf_str(urdf, Path::new("."), &LoadOptions::default())?;
//! let k = Intrinsics { fx: 300.0, fy: 300.0, cx: 159.5, cy: 119.5, width: 320, height: 240 };
//! let camera = |name: &str, position: [f64; 3]| {
//!     let pose = Camera::pose_look_at(position, [0.0, 0.0, 0.3], [0.0, 0.0, 1.0])?;
//!     Camera::new(name, k, None, pose)
//! };
//! let cameras = vec![camera("front", [0.0, -3.0, 1.5])?, camera("left", [-1.5, -2.6, 1.5])?];
//! let workspace = WorkspaceBox::new(Point3::new(-1.0, -1.0, 0.0), Point3::new(1.0, 1.0, 1.0), 0.02)?;
//! let (checker, warnings) = Checker::new(robot, cameras, workspace, CheckerConfig::default())?;
//! assert!(warnings.is_empty());
//!
//! // Foreground: the robot where it stands (x = 0) and a 7x7-pixel object at (0.6, 0, 0.2).
//! let current = [0.0];
//! let object = Point3::new(0.6, 0.0, 0.2);
//! let mut foreground = Vec::new();
//! for cam in 0..2 {
//!     let mut f: Mask = checker.robot_image(cam, &current)?;
//!     let p = checker.cameras()[cam].project(&object).expect("in front of the camera");
//!     let (u, v) = (p.x.round() as u32, p.y.round() as u32);
//!     for y in v - 3..=v + 3 {
//!         f.set_span(y, u - 3, u + 3);
//!     }
//!     f.update_bbox();
//!     foreground.push(f);
//! }
//! let scene = checker.scene_from_foreground(foreground.clone(), &current)?;
//!
//! // The θ-hull (the default method).
//! let mut scratch = checker.scratch(); // one per thread, reused across queries
//! let onto = checker.check(&scene, &[0.6], &mut scratch)?;
//! assert!(onto.collision && onto.hull.is_some());
//! assert!(checker.is_free(&scene, &[-0.6], &mut scratch)?);
//!
//! // The paper's predicate, with its cases.
//! let paper = checker.with_method(Method::Paper);
//! let scene = paper.scene_from_foreground(foreground, &current)?;
//! let onto = paper.check(&scene, &[0.6], &mut scratch)?;
//! assert_eq!((onto.collision, onto.case), (true, Some(Case::D)));
//! let away = paper.check(&scene, &[-0.6], &mut scratch)?;
//! assert_eq!((away.collision, away.case), (false, Some(Case::A)));
//! # Ok::<(), argus_checker::CheckerError>(())
//! ```
#![warn(unreachable_pub, clippy::unwrap_used)]
#![cfg_attr(test, allow(clippy::unwrap_used))]

pub mod camera;
mod checker;
mod config;
pub mod coverage;
pub mod difference;
mod error;
pub mod geometry;
pub mod hull;
pub mod hull_raster;
#[cfg(test)]
mod lcg;
pub mod live;
pub mod mask;
pub mod memory;
mod motion;
pub mod motion_path;
pub mod occlusion;
pub mod predicate;
pub mod raster;
pub mod reconstruct;
pub mod robot;
mod robot_free_reference;
pub mod scene;
mod shorter_window;
pub mod silhouette;
mod static_hits;
pub mod testing;

pub use camera::Camera;
pub use checker::{
    Background, CameraRig, Checker, CollisionReport, GEOMETRY_DEVIATION_WARNING, QueryScratch,
    Warning,
};
pub use config::{CheckerConfig, Method};
pub use coverage::Coverage;
pub use error::{CheckerError, Result};
pub use hull::ThetaHull;
pub use live::health::{CameraHealth, HealthConfig, HealthMonitor, LiveFrame};
pub use live::{LiveScene, PeopleMotion};
pub use motion::MotionCheck;
pub use motion_path::{MotionPath, Segment};
pub use occlusion::{HiddenBlocks, HiddenDepth, StaticGeometry};
pub use predicate::{CameraHit, Case, Reason, Verdict};
pub use robot::{GeometrySource, RobotModel};
pub use robot_free_reference::BuiltReference;
pub use scene::{Scene, SceneCamera};
pub use static_hits::STATIC_VIEW_WARNING;
