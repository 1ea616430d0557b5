//! What the node sends: trajectories for the controller, diagnostics, log lines.

use crate::joint_state::stamp;
use crate::msgs::{
    DiagnosticArray, DiagnosticStatus, Duration, Header, JointTrajectory, JointTrajectoryPoint,
    KeyValue,
};
use crate::trajectory::Commanded;

/// One thing the node sends.
#[derive(Clone, Debug, PartialEq)]
pub enum Output {
    /// A trajectory for the controller's topic.
    Trajectory(Commanded),
    /// A status report for `/diagnostics`.
    Diagnostics(DiagnosticArray),
    /// One line for the log (a bad message, a late decision, a stop).
    Log(String),
    /// Camera `camera`'s overlay of the frame set at `stamp` (`[ros2] overlays`): the scene
    /// as argus sees it and the path ahead.
    Overlay {
        /// The camera, in the cell's order.
        camera: usize,
        /// Capture time of the frame set, seconds.
        stamp: f64,
        /// The picture (the camera's size).
        image: image::RgbImage,
    },
}

/// A trajectory that holds the arm at `q`: one point at rest, `settle` seconds after `t0`
/// (the controller brings the arm there from wherever it is; used when the arm is off its
/// certified motion and nothing better is known).
pub fn hold_trajectory(
    q: &[f64],
    t0: f64,
    settle: f64,
    joint_names: &[String],
    frame_id: &str,
) -> Commanded {
    let point = JointTrajectoryPoint {
        positions: q.to_vec(),
        velocities: vec![0.0; q.len()],
        accelerations: vec![0.0; q.len()],
        effort: Vec::new(),
        time_from_start: Duration::from_nanos((settle.max(0.0) * 1e9).round() as i64),
    };
    Commanded {
        message: JointTrajectory {
            header: Header::new(stamp(t0), frame_id),
            joint_names: joint_names.to_vec(),
            points: vec![point],
        },
        deviation: vec![0.0; q.len()],
        rest_at: t0 + settle.max(0.0),
    }
}

/// A status line of the diagnostics array.
pub(crate) fn status(
    level: u8,
    name: String,
    message: String,
    values: Vec<(&str, String)>,
) -> DiagnosticStatus {
    DiagnosticStatus {
        level,
        hardware_id: name.clone(),
        name,
        message,
        values: values
            .into_iter()
            .map(|(k, v)| KeyValue {
                key: k.to_string(),
                value: v,
            })
            .collect(),
    }
}

/// The diagnostics array at `t`.
pub(crate) fn diagnostics(t: f64, status: Vec<DiagnosticStatus>) -> DiagnosticArray {
    DiagnosticArray {
        header: Header::new(stamp(t), ""),
        status,
    }
}
