//! argus in a ROS 2 cell, over the pure-Rust `ros2-client` (no ROS installation).
//!
//! This crate holds what is ROS about the node and nothing else: the message types
//! ([`msgs`], laid out as ROS 2 Jazzy defines them) and their conversions to and from the
//! library's values — camera frames ([`image_msg`]), calibrations ([`camera_info`]), joint states ([`joint_state`]),
//! trajectories ([`trajectory`]) and static transforms ([`tf`]). Everything the node decides with stays in the library
//! (`argus_cell`'s re-planning loop), usable without ROS.

#![warn(unreachable_pub, clippy::unwrap_used)]
#![cfg_attr(test, allow(clippy::unwrap_used))]

pub mod camera_info;
pub mod error;
pub mod image_msg;
pub mod joint_state;
pub mod msgs;
pub mod node;
pub mod tf;
pub mod trajectory;

pub use error::MessageError;
