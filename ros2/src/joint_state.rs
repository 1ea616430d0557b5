//! `sensor_msgs/JointState` to the robot's configuration, by joint name: joints the robot
//! does not have are ignored, every configuration joint must be named, a mimic joint's value
//! must agree with its driver, and values must be finite and within the limits
//! (`RobotModel::config_from_names`). The message's stamp goes with it.

use std::collections::BTreeMap;

use argus_checker::RobotModel;

use crate::error::MessageError;
use crate::msgs::{Header, JointState, Time};

/// Seconds since the epoch of a ROS time stamp.
pub fn seconds(t: &Time) -> f64 {
    t.to_nanos() as f64 * 1e-9
}

/// The ROS time stamp of `s` seconds since the epoch (rounded to the nanosecond).
pub fn stamp(s: f64) -> Time {
    Time::from_nanos((s * 1e9).round() as i64)
}

/// The configuration of `robot` in `msg` (in `RobotModel::joint_names` order), with the time
/// of the message's stamp in seconds.
///
/// # Errors
///
/// Lists of different lengths, a name given twice, or what `config_from_names` refuses.
pub fn configuration(
    robot: &RobotModel,
    msg: &JointState,
) -> Result<(f64, Vec<f64>), MessageError> {
    if msg.name.len() != msg.position.len() {
        return Err(MessageError::JointLists {
            names: msg.name.len(),
            positions: msg.position.len(),
        });
    }
    let mut values = BTreeMap::new();
    for (name, &v) in msg.name.iter().zip(&msg.position) {
        if values.insert(name.clone(), v).is_some() {
            return Err(MessageError::DuplicateJoint { name: name.clone() });
        }
    }
    let named = robot
        .config_from_names(&values)
        .map_err(MessageError::Joints)?;
    Ok((seconds(&msg.header.stamp), named.q))
}

/// A joint state message of configuration `q` of `robot` at `t` seconds (for test
/// publishers and recordings): positions only, in the robot's joint order.
pub fn joint_state(robot: &RobotModel, t: f64, q: &[f64]) -> JointState {
    JointState {
        header: Header::new(stamp(t), ""),
        name: robot.joint_names().iter().map(|s| s.to_string()).collect(),
        position: q.to_vec(),
        velocity: Vec::new(),
        effort: Vec::new(),
    }
}
