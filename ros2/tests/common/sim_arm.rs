//! A simulated arm under `joint_trajectory_controller`: it executes the newest trajectory it
//! received, from that trajectory's start (its header stamp), `lag` seconds after it was
//! sent, interpolating between points as the controller does (quintic where accelerations are
//! given, cubic where only velocities are), and holds the last point after the end. Before
//! the first trajectory it stands still where it started.

use argus_ros2::joint_state::seconds;
use argus_ros2::msgs::JointTrajectory;

pub struct SimArm {
    start: Vec<f64>,
    /// (time it takes effect, trajectory), in the order received.
    received: Vec<(f64, JointTrajectory)>,
    lag: f64,
}

impl SimArm {
    pub fn new(start: &[f64], lag: f64) -> Self {
        SimArm {
            start: start.to_vec(),
            received: Vec::new(),
            lag,
        }
    }

    /// A trajectory sent at `t`.
    pub fn receive(&mut self, msg: JointTrajectory, t: f64) {
        self.received.push((t + self.lag, msg));
    }

    /// Position and velocity at `t`.
    pub fn state(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let Some((_, msg)) = self.received.iter().rev().find(|(at, _)| *at <= t) else {
            return (self.start.clone(), vec![0.0; self.start.len()]);
        };
        sample(msg, t)
    }
}

/// The controller's interpolation of `msg` at `t`.
pub fn sample(msg: &JointTrajectory, t: f64) -> (Vec<f64>, Vec<f64>) {
    let t0 = seconds(&msg.header.stamp);
    let times: Vec<f64> = msg
        .points
        .iter()
        .map(|p| t0 + p.time_from_start.seconds())
        .collect();
    let n = msg.points.len();
    let first = &msg.points[0];
    if t <= times[0] {
        return (first.positions.clone(), vec![0.0; first.positions.len()]);
    }
    if t >= times[n - 1] {
        let last = &msg.points[n - 1];
        return (last.positions.clone(), vec![0.0; last.positions.len()]);
    }
    let k = times.partition_point(|&s| s <= t) - 1;
    let (a, b) = (&msg.points[k], &msg.points[k + 1]);
    let h = times[k + 1] - times[k];
    let s = (t - times[k]) / h;
    let quintic = !a.accelerations.is_empty() && !b.accelerations.is_empty();
    let mut q = Vec::with_capacity(a.positions.len());
    let mut v = Vec::with_capacity(a.positions.len());
    for j in 0..a.positions.len() {
        let (p0, p1) = (a.positions[j], b.positions[j]);
        let (v0, v1) = (a.velocities[j] * h, b.velocities[j] * h);
        let (x, dx) = if quintic {
            let (a0, a1) = (a.accelerations[j] * h * h, b.accelerations[j] * h * h);
            hermite5(p0, v0, a0, p1, v1, a1, s)
        } else {
            hermite3(p0, v0, p1, v1, s)
        };
        q.push(x);
        v.push(dx / h);
    }
    (q, v)
}

/// Cubic Hermite on [0, 1] (velocities scaled to the unit interval): value and derivative.
fn hermite3(p0: f64, v0: f64, p1: f64, v1: f64, s: f64) -> (f64, f64) {
    let (s2, s3) = (s * s, s * s * s);
    let x = (2.0 * s3 - 3.0 * s2 + 1.0) * p0
        + (s3 - 2.0 * s2 + s) * v0
        + (-2.0 * s3 + 3.0 * s2) * p1
        + (s3 - s2) * v1;
    let dx = (6.0 * s2 - 6.0 * s) * p0
        + (3.0 * s2 - 4.0 * s + 1.0) * v0
        + (-6.0 * s2 + 6.0 * s) * p1
        + (3.0 * s2 - 2.0 * s) * v1;
    (x, dx)
}

/// Quintic Hermite on [0, 1] (derivatives scaled to the unit interval): value and derivative.
fn hermite5(p0: f64, v0: f64, a0: f64, p1: f64, v1: f64, a1: f64, s: f64) -> (f64, f64) {
    let (s2, s3, s4, s5) = (s * s, s.powi(3), s.powi(4), s.powi(5));
    let h0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;
    let h1 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
    let h2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5;
    let h3 = 0.5 * s3 - s4 + 0.5 * s5;
    let h4 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
    let h5 = 10.0 * s3 - 15.0 * s4 + 6.0 * s5;
    let d0 = -30.0 * s2 + 60.0 * s3 - 30.0 * s4;
    let d1 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4;
    let d2 = s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4;
    let d3 = 1.5 * s2 - 4.0 * s3 + 2.5 * s4;
    let d4 = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
    let d5 = 30.0 * s2 - 60.0 * s3 + 30.0 * s4;
    (
        h0 * p0 + h1 * v0 + h2 * a0 + h3 * a1 + h4 * v1 + h5 * p1,
        d0 * p0 + d1 * v0 + d2 * a0 + d3 * a1 + d4 * v1 + d5 * p1,
    )
}
