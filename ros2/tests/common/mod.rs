//! What the node's tests share: a simulated `joint_trajectory_controller` and a cell.

#![allow(dead_code)]

pub mod cell;
pub mod messages;
pub mod peer;
pub mod sim_arm;
