//! The commanded motion as a `trajectory_msgs/JointTrajectory` for `joint_trajectory_controller`.
//!
//! Points are the motion's [knots](argus_planner::replan::TimedMotion::knots) from the start
//! time on: at most `period` apart and at every instant where a piece or its path
//! acceleration changes, each with the exact positions, velocities and accelerations. The
//! controller's spline through them reproduces straight pieces exactly (they are quadratic
//! in time between knots) and stays within
//! [`knot_deviation`](argus_planner::replan::TimedMotion::knot_deviation) of a corner blend,
//! so the arm runs the certified motion up to that bound ([`Commanded::deviation`]). The
//! header stamp is when the first point is due; the last point is at rest.

use argus_planner::replan::TimedMotion;

use crate::joint_state::stamp;
use crate::msgs::{Duration, Header, JointTrajectory, JointTrajectoryPoint};

/// A trajectory message with what it commits the arm to.
#[derive(Clone, Debug, PartialEq)]
pub struct Commanded {
    /// The message.
    pub message: JointTrajectory,
    /// Per joint, how far the controller's cubic interpolation may leave the motion between
    /// points (radians or metres).
    pub deviation: Vec<f64>,
    /// When the arm comes to rest, seconds.
    pub rest_at: f64,
}

/// The trajectory of `motion` from `t0` (seconds, on the clock of the header stamps) with
/// points at most `period` apart, for the joints `joint_names` (in the configuration's
/// order).
pub fn joint_trajectory(
    motion: &TimedMotion,
    t0: f64,
    period: f64,
    joint_names: &[String],
    frame_id: &str,
) -> Commanded {
    let knots = motion.knots(t0, period);
    let points = knots
        .iter()
        .map(|&t| {
            let (positions, velocities) = motion.state(t);
            JointTrajectoryPoint {
                positions,
                velocities,
                accelerations: motion.acceleration(t),
                effort: Vec::new(),
                time_from_start: Duration::from_nanos(((t - t0) * 1e9).round() as i64),
            }
        })
        .collect();
    Commanded {
        message: JointTrajectory {
            header: Header::new(stamp(t0), frame_id),
            joint_names: joint_names.to_vec(),
            points,
        },
        deviation: motion.knot_deviation(&knots),
        rest_at: motion.t_end().max(t0),
    }
}
