//! Time-optimal references for piecewise-linear paths with rest at every waypoint, independent of
//! the SOCP and of any solver.
//!
//! On a straight segment with direction `u` the joint limits reduce to a path-speed limit
//! `V = min_j vmax_j / |u_j|` and a path-acceleration limit `A = min_j amax_j / |u_j|`. With rest
//! at both ends the optimal profile is bang–coast–bang: accelerate at `A`, coast at `V` if it is
//! reached, brake at `A`. For a segment of length `L` its duration is
//!
//! * `L / V + V / A` if `L ≥ V² / A` (the speed limit is reached), else
//! * `2 √(L / A)` (a triangle profile).
//!
//! [`numerical_duration`] computes the same optimum by forward–backward integration on a fine
//! grid (maximal acceleration forward from the start, maximal braking backward from the end,
//! capped by `V²`, taking the pointwise minimum of `ṡ²`), the classic numerical method.

use super::limits::TimingLimits;
use super::path::Polyline;
use crate::error::{PlannerError, Result};

/// Path-speed and path-acceleration limits `(V, A)` of a straight segment with unit direction
/// `dir` (as described in the module docs). Joints that do not move impose no limit.
pub fn segment_limits(dir: &[f64], limits: &TimingLimits) -> (f64, f64) {
    (
        joint_cap(dir, &limits.velocity),
        joint_cap(dir, &limits.acceleration),
    )
}

/// `min_j max_j / |coeff_j|` over the joints with a non-zero coefficient (infinite if none):
/// the largest path rate whose joint rates `coeff_j · rate` stay within `max`.
pub(crate) fn joint_cap(coeff: &[f64], max: &[f64]) -> f64 {
    coeff
        .iter()
        .zip(max)
        .filter(|(c, _)| **c != 0.0)
        .map(|(c, m)| m / c.abs())
        .fold(f64::INFINITY, f64::min)
}

/// Validates `path` against `limits` and returns its segments.
fn polyline(path: &[Vec<f64>], limits: &TimingLimits) -> Result<Polyline> {
    limits.validate(limits.dof())?;
    Polyline::new(path, limits.dof())
}

/// Closed-form time-optimal duration of `path` (rest at every waypoint), in seconds.
pub fn closed_form_duration(path: &[Vec<f64>], limits: &TimingLimits) -> Result<f64> {
    let poly = polyline(path, limits)?;
    Ok(poly
        .directions
        .iter()
        .zip(&poly.lengths)
        .map(|(dir, &length)| {
            let (v, a) = segment_limits(dir, limits);
            if length >= v * v / a {
                length / v + v / a
            } else {
                2.0 * (length / a).sqrt()
            }
        })
        .sum())
}

/// Time-optimal duration of `path` (rest at every waypoint) by forward–backward integration on
/// `points_per_segment` equal intervals per segment, in seconds.
pub fn numerical_duration(
    path: &[Vec<f64>],
    limits: &TimingLimits,
    points_per_segment: usize,
) -> Result<f64> {
    if points_per_segment < 2 {
        return Err(PlannerError::InvalidParameter {
            name: "points_per_segment",
            value: points_per_segment as f64,
            reason: "must be at least 2",
        });
    }
    let poly = polyline(path, limits)?;
    let n = points_per_segment;
    let mut total = 0.0;
    for (dir, &length) in poly.directions.iter().zip(&poly.lengths) {
        let (v, a) = segment_limits(dir, limits);
        let ds = length / n as f64;
        // b = ṡ²: forward (accelerate), then backward (brake), both capped by V².
        let mut b = vec![v * v; n + 1];
        b[0] = 0.0;
        for k in 0..n {
            b[k + 1] = b[k + 1].min(b[k] + 2.0 * a * ds);
        }
        b[n] = 0.0;
        for k in (0..n).rev() {
            b[k] = b[k].min(b[k + 1] + 2.0 * a * ds);
        }
        total += b
            .windows(2)
            .map(|w| 2.0 * ds / (w[0].sqrt() + w[1].sqrt()))
            .sum::<f64>();
    }
    Ok(total)
}
