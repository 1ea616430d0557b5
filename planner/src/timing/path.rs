//! Piecewise-linear joint-space paths and the path-parameter grid the time-optimal problem is
//! posed on.
//!
//! The path parameter `s` is arc length in joint space (unweighted Euclidean). On a straight
//! segment `q(s) = w_i + u_i (s - S_i)` with unit direction `u_i`, so `q'(s) = u_i` and
//! `q''(s) = 0`. The grid stores both derivatives per interval so the optimisation can be
//! written in the general form of Verscheure et al. (2009) that also covers curved paths.

use crate::error::{PlannerError, Result};

/// Segments shorter than this (in joint-space arc length) are treated as duplicate waypoints.
pub(crate) const DUPLICATE_TOLERANCE: f64 = 1e-12;

/// A validated polyline with consecutive duplicate waypoints removed.
#[derive(Debug, Clone)]
pub(crate) struct Polyline {
    /// Waypoints, no two consecutive ones closer than [`DUPLICATE_TOLERANCE`].
    pub waypoints: Vec<Vec<f64>>,
    /// Length of each segment `i` (from waypoint `i` to `i + 1`).
    pub lengths: Vec<f64>,
    /// Unit direction of each segment.
    pub directions: Vec<Vec<f64>>,
}

impl Polyline {
    /// Validates `path` (non-empty, `dof` finite entries per waypoint) and removes consecutive
    /// duplicates. The first and last waypoints are kept exactly.
    pub(super) fn new(path: &[Vec<f64>], dof: usize) -> Result<Self> {
        let last = path.last().ok_or(PlannerError::EmptyPath)?;
        for (waypoint, q) in path.iter().enumerate() {
            if q.len() != dof {
                return Err(PlannerError::WaypointDofMismatch {
                    waypoint,
                    input: q.len(),
                    required: dof,
                });
            }
            if let Some((joint, &value)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(PlannerError::NonFiniteWaypoint {
                    waypoint,
                    joint,
                    value,
                });
            }
        }
        let mut waypoints: Vec<Vec<f64>> = Vec::with_capacity(path.len());
        for q in path {
            match waypoints.last() {
                Some(prev) if distance(prev, q) <= DUPLICATE_TOLERANCE => {}
                _ => waypoints.push(q.clone()),
            }
        }
        // Keep the final waypoint exact: replace its near-duplicate stand-in, if any.
        let kept = waypoints.len();
        if kept > 1 {
            waypoints[kept - 1].clone_from(last);
        }
        let mut lengths = Vec::with_capacity(waypoints.len().saturating_sub(1));
        let mut directions = Vec::with_capacity(lengths.capacity());
        for pair in waypoints.windows(2) {
            let length = distance(&pair[0], &pair[1]);
            directions.push(
                pair[0]
                    .iter()
                    .zip(&pair[1])
                    .map(|(a, b)| (b - a) / length)
                    .collect(),
            );
            lengths.push(length);
        }
        Ok(Self {
            waypoints,
            lengths,
            directions,
        })
    }

    /// Number of straight segments (zero for a single-point path).
    pub(super) fn segments(&self) -> usize {
        self.lengths.len()
    }

    /// The point at fraction `frac ∈ [0, 1]` along segment `seg` (clamped), computed as
    /// `w_i + frac (w_{i+1} - w_i)` so that it lies on the segment up to rounding.
    pub(super) fn point(&self, seg: usize, frac: f64) -> Vec<f64> {
        let frac = frac.clamp(0.0, 1.0);
        let (a, b) = (&self.waypoints[seg], &self.waypoints[seg + 1]);
        a.iter().zip(b).map(|(a, b)| a + frac * (b - a)).collect()
    }
}

/// Euclidean distance between two joint vectors of equal length.
pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (b - a) * (b - a))
        .sum::<f64>()
        .sqrt()
}

/// Path geometry of one grid interval `[s_k, s_{k+1}]`.
#[derive(Debug, Clone)]
pub(crate) struct Interval {
    /// Segment the interval belongs to.
    pub segment: usize,
    /// Arc length at the interval start, measured from the start of its segment.
    pub s_start: f64,
    /// `s_{k+1} - s_k`, strictly positive.
    pub ds: f64,
    /// `q'(s_k)`, taken from inside the interval (one-sided at corners).
    pub dq_start: Vec<f64>,
    /// `q'(s_{k+1})`, taken from inside the interval (one-sided at corners).
    pub dq_end: Vec<f64>,
    /// `q'` at the interval midpoint.
    pub dq_mid: Vec<f64>,
    /// `q''` at the interval midpoint (zero on straight segments).
    pub ddq_mid: Vec<f64>,
}

/// The grid `s_0 < s_1 < … < s_K` over the whole path and the indices where the path speed
/// must vanish (both ends and every corner).
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    /// The `K` intervals between consecutive grid points; grid point `k` starts interval `k`.
    pub intervals: Vec<Interval>,
    /// Grid indices (in `0..=K`) with `ṡ = 0`: path ends and corners between segments.
    pub rest: Vec<usize>,
}

impl Grid {
    /// Lays `per_segment` intervals on each segment of `poly` (Chebyshev–Lobatto spacing);
    /// neighbouring segments share their corner grid point. `poly` must have at least one segment.
    pub(super) fn new(poly: &Polyline, per_segment: usize) -> Self {
        let mut intervals = Vec::with_capacity(poly.segments() * per_segment);
        let mut rest = vec![0];
        for (seg, &length) in poly.lengths.iter().enumerate() {
            let dir = &poly.directions[seg];
            let zero = vec![0.0; dir.len()];
            // Chebyshev–Lobatto spacing s_m = L sin²(π m / 2N): fine near the segment ends,
            // where the path speed starts from and returns to rest.
            let point = |m: usize| {
                let x = (std::f64::consts::FRAC_PI_2 * m as f64 / per_segment as f64).sin();
                if m == per_segment {
                    length
                } else {
                    length * x * x
                }
            };
            for m in 0..per_segment {
                let (s_start, s_end) = (point(m), point(m + 1));
                intervals.push(Interval {
                    segment: seg,
                    s_start,
                    ds: s_end - s_start,
                    dq_start: dir.clone(),
                    dq_end: dir.clone(),
                    dq_mid: dir.clone(),
                    ddq_mid: zero.clone(),
                });
            }
            rest.push(intervals.len());
        }
        Self { intervals, rest }
    }

    /// Number of grid points, `K + 1`.
    pub(super) fn points(&self) -> usize {
        self.intervals.len() + 1
    }
}
