//! Joint-space paths — polylines and [`BlendedPath`]s — and the path-parameter grid the
//! time-optimal problem is posed on.
//!
//! The path parameter `s` runs piece by piece. On a straight segment it is arc length in joint
//! space (unweighted Euclidean): `q(s) = w_i + u_i (s - S_i)` with unit direction `u_i`, so
//! `q'(s) = u_i` and `q''(s) = 0`. On a corner blend it is `σ = 2d·u`, so `q'` is affine in
//! `s` (unit at both ends, equal to the neighbouring segments' directions) and `q''` is a
//! constant vector. The grid stores, per interval, the exact `q'` at both ends and the constant
//! `q''`, the general form of Verscheure et al. (2009).

use crate::blend::{BlendedPath, PathPiece};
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
    pub(crate) fn new(path: &[Vec<f64>], dof: usize) -> Result<Self> {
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

/// Euclidean distance between two joint vectors of equal length (`(b - a)²` is `(a - b)²`
/// to the bit, so the shared function gives the same lengths).
pub(crate) use crate::space::euclidean as distance;

/// Path geometry of one grid interval `[s_k, s_{k+1}]`.
#[derive(Debug, Clone)]
pub(crate) struct Interval {
    /// Piece (polyline segment, or piece of a blended path) the interval belongs to.
    pub piece: usize,
    /// Path parameter at the interval start, measured from the start of its piece.
    pub s_start: f64,
    /// `s_{k+1} - s_k`, strictly positive.
    pub ds: f64,
    /// `q'(s_k)`, taken from inside the interval (one-sided at corners).
    pub dq_start: Vec<f64>,
    /// `q'(s_{k+1})`, taken from inside the interval (one-sided at corners).
    pub dq_end: Vec<f64>,
    /// `q''`, constant on the interval (zero on straight pieces).
    pub ddq: Vec<f64>,
    /// Whether the interval lies on a blend (else `q'` is constant and `q'' = 0`).
    pub curved: bool,
}

impl Interval {
    /// `max(|q'_j(s_k)|, |q'_j(s_{k+1})|)`, which bounds `|q'_j|` on the whole interval
    /// (`q'` is affine in `s`).
    pub(crate) fn dq_bound(&self, joint: usize) -> f64 {
        self.dq_start[joint].abs().max(self.dq_end[joint].abs())
    }
}

/// The grid `s_0 < s_1 < … < s_K` over the whole path and the indices where the path speed
/// must vanish (both ends and every corner that is not blended).
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    /// The `K` intervals between consecutive grid points; grid point `k` starts interval `k`.
    pub intervals: Vec<Interval>,
    /// Grid indices (in `0..=K`) with `ṡ = 0`: path ends and corners that are not blended.
    pub rest: Vec<usize>,
}

/// Chebyshev–Lobatto spacing `s_m = L sin²(π m / 2N)` of `n` intervals on `[0, length]`: fine
/// near both ends, where the path speed starts from and returns to rest.
fn chebyshev(length: f64, n: usize, m: usize) -> f64 {
    let x = (std::f64::consts::FRAC_PI_2 * m as f64 / n as f64).sin();
    if m == n { length } else { length * x * x }
}

/// A spacing rule: the `m`-th of `n + 1` grid points on `[0, length]`.
type Spacing = fn(f64, usize, usize) -> f64;

/// Uniform spacing of `n` intervals on `[0, length]`, the last point exact.
fn uniform(length: f64, n: usize, m: usize) -> f64 {
    if m == n {
        length
    } else {
        length * (m as f64 / n as f64)
    }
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
            for m in 0..per_segment {
                let (s_start, s_end) = (
                    chebyshev(length, per_segment, m),
                    chebyshev(length, per_segment, m + 1),
                );
                intervals.push(Interval {
                    piece: seg,
                    s_start,
                    ds: s_end - s_start,
                    dq_start: dir.clone(),
                    dq_end: dir.clone(),
                    ddq: zero.clone(),
                    curved: false,
                });
            }
            rest.push(intervals.len());
        }
        Self { intervals, rest }
    }

    /// Lays intervals on each piece of `path`: `per_segment` on every line (Chebyshev–Lobatto
    /// spacing on a line that starts or ends at rest, as [`Grid::new`], uniform on a line
    /// between two blends) and `max(per_segment / 4, 2)` uniform ones on every blend. Rest
    /// points are the path's rests. `path` must have at least one piece.
    pub(super) fn blended(path: &BlendedPath, per_segment: usize) -> Self {
        let per_blend = (per_segment / 4).max(2);
        let dof = path.dof();
        let mut intervals = Vec::new();
        let mut rest = vec![0];
        for (p, piece) in path.pieces().iter().enumerate() {
            let length = piece.length();
            let mut ddq = vec![0.0; dof];
            piece.curvature(&mut ddq);
            let (n, curved, spacing): (usize, bool, Spacing) = match piece {
                PathPiece::Line(_) if path.rests_at(p) || path.rests_at(p + 1) => {
                    (per_segment, false, chebyshev)
                }
                PathPiece::Line(_) => (per_segment, false, uniform),
                PathPiece::Blend(_) => (per_blend, true, uniform),
            };
            let tangent = |s: f64| {
                let mut t = vec![0.0; dof];
                piece.tangent(s, &mut t);
                t
            };
            for m in 0..n {
                let (s_start, s_end) = (spacing(length, n, m), spacing(length, n, m + 1));
                intervals.push(Interval {
                    piece: p,
                    s_start,
                    ds: s_end - s_start,
                    dq_start: tangent(s_start),
                    dq_end: tangent(s_end),
                    ddq: ddq.clone(),
                    curved,
                });
            }
            if path.rests_at(p + 1) {
                rest.push(intervals.len());
            }
        }
        Self { intervals, rest }
    }

    /// Number of grid points, `K + 1`.
    pub(super) fn points(&self) -> usize {
        self.intervals.len() + 1
    }
}

/// Where a path is and how it moves, piece by piece, for sampling a profile along it.
pub(crate) trait Geometry {
    /// The configuration at parameter `s` of piece `piece`.
    fn point(&self, piece: usize, s: f64) -> Vec<f64>;
    /// The joint velocity `q'(s) ṡ` at parameter `s` of piece `piece` and path speed `sd`.
    fn velocity(&self, piece: usize, s: f64, sd: f64) -> Vec<f64>;
    /// The path's last configuration.
    fn end(&self) -> Vec<f64>;
}

impl Geometry for Polyline {
    fn point(&self, piece: usize, s: f64) -> Vec<f64> {
        Polyline::point(self, piece, s / self.lengths[piece])
    }

    fn velocity(&self, piece: usize, _: f64, sd: f64) -> Vec<f64> {
        self.directions[piece].iter().map(|u| u * sd).collect()
    }

    fn end(&self) -> Vec<f64> {
        self.waypoints.last().cloned().unwrap_or_default()
    }
}

impl Geometry for BlendedPath {
    fn point(&self, piece: usize, s: f64) -> Vec<f64> {
        let mut q = vec![0.0; self.dof()];
        self.pieces()[piece].point(s, &mut q);
        q
    }

    fn velocity(&self, piece: usize, s: f64, sd: f64) -> Vec<f64> {
        let mut v = vec![0.0; self.dof()];
        self.pieces()[piece].tangent(s, &mut v);
        v.iter_mut().for_each(|v| *v *= sd);
        v
    }

    fn end(&self) -> Vec<f64> {
        BlendedPath::end(self).to_vec()
    }
}
