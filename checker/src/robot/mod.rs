//! The robot model: a URDF loaded into links, joints and shapes, with forward kinematics.
//!
//! [`RobotModel::from_urdf_file`] reads the URDF (via `urdf-rs`), checks its structure (one
//! root, no cycles, every joint between existing links), loads meshes (STL binary/ASCII, OBJ and
//! COLLADA; `package://`, `file://` and relative paths) and fixes the configuration: the joints
//! named in [`LoadOptions::joints`], or every movable non-mimic joint in document order.
//! Movable joints outside the configuration are held at 0 clamped into their limits; mimic
//! joints follow their drivers. [`RobotModel::link_poses`] computes world-from-link poses and
//! [`RobotModel::motion_bounds`] bounds how fast any point of the geometry can move.
//!
//! Geometry is never silently dropped: an element the loader cannot represent is an error.
//! Configurations may also be given by joint name ([`RobotModel::config_from_names`]), and an
//! SRDF ([`Srdf`]) supplies disabled collision pairs and named states.

mod collada;
mod deviation;
#[cfg(test)]
pub(crate) mod fixtures;
mod kinematics;
mod mesh_load;
mod model;
mod named;
mod package_path;
mod srdf;
mod urdf_load;

pub use deviation::LinkDeviation;
pub use model::{
    GeometrySource, Joint, JointKind, JointLimits, LIMIT_SLACK, Link, LoadOptions, Mimic,
    RobotModel,
};
pub use named::{NAMED_TOLERANCE, NamedConfig};
pub use srdf::{DisabledCollision, GroupState, Srdf};
