//! Blended paths: a planner's polyline with its corners rounded by [`Blend`]s where the
//! validity allows it, so a trajectory need not stop at every waypoint.
//!
//! [`blend_path`] turns waypoints into a [`BlendedPath`]: straight [`Line`] pieces joined by
//! corner [`Blend`]s. At each interior corner `w`, turning by `θ` between segments of lengths
//! `L_in` and `L_out`, the blend leaves each segment
//!
//! ```text
//! d = min(2·tolerance / sin(θ/2), L_in / 2, L_out / 2)
//! ```
//!
//! from the corner. The curve then passes `(d/2)·sin(θ/2) ≤ tolerance` from the corner, so the
//! whole blended path lies within `tolerance` of the polyline (and the polyline within
//! `tolerance` of it), and two neighbouring blends never overlap. A corner is not blended but
//! **rests** (the trajectory stops there, as on a plain polyline) when
//!
//! * `tolerance` is 0: the blended path is then exactly the polyline, with a rest at every
//!   interior waypoint;
//! * it turns by more than [`MAX_BLEND_TURN`] (near a reversal `|dq/dσ|` on the blend drops to
//!   `cos(θ/2)`, and a blend buys little);
//! * the validity refuses the curve: [`MotionValidity::is_curve_valid`] is asked about the
//!   whole blend; on a refusal `d` is halved and the check repeated, at most twice, and then
//!   the corner rests.
//!
//! Corners that turn by less than [`MIN_TURN`] are **merged** (when `tolerance > 0`): the
//! waypoint is dropped and its two segments become one line, provided every dropped waypoint
//! stays within `tolerance` of that line. (A blend at the end of a merged line is within
//! `tolerance` of that line, so near merged waypoints the blended path may be up to twice the
//! tolerance from the polyline in principle; in practice a merged line is about `1e-9·L` from
//! it, for a segment length `L`.)
//!
//! **What is certified.** Every blend was accepted by `is_curve_valid` exactly as it is stored
//! (and executed). The lines are sub-segments of the polyline's segments, which the planner
//! already certified with `is_motion_valid`, so they need no new check — except a merged line,
//! which replaces segments that meet at an angle below [`MIN_TURN`] and is not one of them: it
//! is checked with `is_motion_valid` itself, and where refused its waypoints are kept (rests).
//!
//! Consecutive pieces join exactly (bit for bit): a line starts and ends where its neighbours
//! do, and a blend that meets the previous blend half way along a segment starts exactly where
//! that one ends. The tangent `dq/dσ` is continuous along the path up to rounding.
//!
//! ```
//! use argus_planner::blend::{Corner, blend_path};
//! use argus_planner::{DiscreteMotion, FnValidity, JointSpace};
//!
//! let space = JointSpace::uniform(2, -5.0, 5.0)?;
//! let validity = DiscreteMotion::new(space, FnValidity(|_: &[f64]| true), 0.01)?;
//! let path = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]];
//! let blended = blend_path(&path, 0.05, &validity)?;
//! assert!(matches!(blended.corners()[0], Corner::Blended { .. }));
//! assert_eq!(blended.pieces().len(), 3); // line, blend, line
//! assert!(blended.rests_at(0) && blended.rests_at(3) && !blended.rests_at(1));
//! # Ok::<(), argus_planner::PlannerError>(())
//! ```

use crate::curve::{Blend, MIN_TURN, turn};
use crate::error::{PlannerError, Result};
use crate::timing::path::{Polyline, distance};
use crate::validity::MotionValidity;

/// Corners turning by more than this (radians, 150°) are not blended: the robot rests there.
pub const MAX_BLEND_TURN: f64 = 150.0 * std::f64::consts::PI / 180.0;

/// Halvings of `d` tried after the validity refuses a corner's first blend.
const RETRIES: u32 = 2;

/// A straight piece of a [`BlendedPath`], parameterised by arc length `σ ∈ [0, length]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    from: Vec<f64>,
    to: Vec<f64>,
    direction: Vec<f64>,
    length: f64,
}

impl Line {
    /// Where the line starts.
    pub fn start(&self) -> &[f64] {
        &self.from
    }

    /// Where the line ends.
    pub fn end(&self) -> &[f64] {
        &self.to
    }

    /// Unit direction `dq/dσ`: that of the polyline segment the line lies on.
    pub fn direction(&self) -> &[f64] {
        &self.direction
    }

    /// Length (Euclidean, joint space).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The configuration at `σ` (clamped to `[0, length]`), into `out`: interpolated between
    /// the ends, so it lies on the segment up to rounding and the ends are exact.
    pub fn point(&self, sigma: f64, out: &mut [f64]) {
        let frac = (sigma / self.length).clamp(0.0, 1.0);
        for ((o, a), b) in out.iter_mut().zip(&self.from).zip(&self.to) {
            *o = a + frac * (b - a);
        }
    }
}

/// One piece of a [`BlendedPath`]: a straight line or a corner blend, each parameterised by
/// its own `σ ∈ [0, length]` (arc length on lines, `σ = 2d·u` on blends).
#[derive(Debug, Clone, PartialEq)]
pub enum PathPiece {
    /// A straight piece of a polyline segment.
    Line(Line),
    /// A corner blend.
    Blend(Blend),
}

impl PathPiece {
    /// Where the piece starts.
    pub fn start(&self) -> &[f64] {
        match self {
            Self::Line(line) => line.start(),
            Self::Blend(blend) => blend.start(),
        }
    }

    /// Where the piece ends.
    pub fn end(&self) -> &[f64] {
        match self {
            Self::Line(line) => line.end(),
            Self::Blend(blend) => blend.end(),
        }
    }

    /// Length of the piece's parameter `σ`.
    pub fn length(&self) -> f64 {
        match self {
            Self::Line(line) => line.length(),
            Self::Blend(blend) => blend.length(),
        }
    }

    /// The configuration at `σ` (clamped to `[0, length]`), into `out`.
    pub fn point(&self, sigma: f64, out: &mut [f64]) {
        match self {
            Self::Line(line) => line.point(sigma, out),
            Self::Blend(blend) => blend.point(blend_u(blend, sigma), out),
        }
    }

    /// `dq/dσ` at `σ` (clamped to `[0, length]`), into `out`: affine in `σ`, and unit at both
    /// ends of every piece.
    pub fn tangent(&self, sigma: f64, out: &mut [f64]) {
        match self {
            Self::Line(line) => out.copy_from_slice(line.direction()),
            Self::Blend(blend) => blend.tangent(blend_u(blend, sigma), out),
        }
    }

    /// `d²q/dσ²`, constant along the piece (zero on lines), into `out`.
    pub fn curvature(&self, out: &mut [f64]) {
        match self {
            Self::Line(_) => out.fill(0.0),
            Self::Blend(blend) => blend.curvature(out),
        }
    }
}

/// The blend parameter `u = σ / 2d`, clamped to `[0, 1]`.
fn blend_u(blend: &Blend, sigma: f64) -> f64 {
    (sigma / blend.length()).clamp(0.0, 1.0)
}

/// Why the robot rests at a corner rather than blending it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RestReason {
    /// The tolerance is zero.
    NoTolerance,
    /// The corner turns by more than [`MAX_BLEND_TURN`].
    Reversal,
    /// The validity refused the blend and both smaller ones.
    Refused,
    /// No blend can be built: the corner is too straight to round yet could not be merged
    /// (beyond the tolerance, or the validity refused the merged line).
    Degenerate,
}

/// What [`blend_path`] did at one interior waypoint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Corner {
    /// Collinear with its neighbours: dropped, its segments joined into one line.
    Merged,
    /// Rounded by a blend that leaves each segment `cut` from the corner, accepted at the
    /// `attempt`-th try (0: the full size; each further try halves `cut`).
    Blended {
        /// The blend's distance from the corner along each segment ([`Blend::cut`]).
        cut: f64,
        /// Number of refusals before it was accepted (0, 1 or 2).
        attempt: u32,
    },
    /// Not blended: the trajectory rests there.
    Rest(RestReason),
}

/// A polyline with some corners rounded (see the module docs): pieces that join exactly, and
/// the junctions where the trajectory must rest (both ends and every corner left unblended).
///
/// Junction `i` is where piece `i` starts; junction `pieces().len()` is the end of the path.
#[derive(Debug, Clone, PartialEq)]
pub struct BlendedPath {
    start: Vec<f64>,
    pieces: Vec<PathPiece>,
    rest: Vec<bool>,
    corners: Vec<Corner>,
    tolerance: f64,
}

impl BlendedPath {
    /// The polyline `path` itself, with a rest at every interior waypoint: [`blend_path`] with
    /// tolerance 0, which asks the validity nothing.
    ///
    /// # Errors
    ///
    /// As [`blend_path`].
    pub fn polyline(path: &[Vec<f64>]) -> Result<Self> {
        build(path, 0.0, |_| false, |_, _| false)
    }

    /// The pieces, in path order.
    pub fn pieces(&self) -> &[PathPiece] {
        &self.pieces
    }

    /// Whether the trajectory rests at junction `junction` (`0..=pieces().len()`; false
    /// outside that range).
    pub fn rests_at(&self, junction: usize) -> bool {
        self.rest.get(junction).copied().unwrap_or(false)
    }

    /// What was done at each interior waypoint of the path (after removing consecutive
    /// duplicates closer than `1e-12`), in path order.
    pub fn corners(&self) -> &[Corner] {
        &self.corners
    }

    /// Number of blended corners.
    pub fn blends(&self) -> usize {
        self.pieces
            .iter()
            .filter(|p| matches!(p, PathPiece::Blend(_)))
            .count()
    }

    /// The tolerance the path was blended with.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.start.len()
    }

    /// The first configuration (the path's first waypoint, exactly).
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// The last configuration (the path's last waypoint, exactly).
    pub fn end(&self) -> &[f64] {
        self.pieces.last().map_or(&self.start, PathPiece::end)
    }

    /// Total length of the path parameter, summed over the pieces.
    pub fn length(&self) -> f64 {
        self.pieces.iter().map(PathPiece::length).sum()
    }
}

/// Rounds the corners of `path` within `tolerance` where `validity` accepts the curve (see the
/// module docs). Consecutive duplicate waypoints (closer than `1e-12`) are removed first.
///
/// # Errors
///
/// [`EmptyPath`](PlannerError::EmptyPath), [`EmptySpace`](PlannerError::EmptySpace) for
/// waypoints with no joints, [`WaypointDofMismatch`](PlannerError::WaypointDofMismatch) when a
/// waypoint's length differs from the first one's,
/// [`NonFiniteWaypoint`](PlannerError::NonFiniteWaypoint), and
/// [`InvalidParameter`](PlannerError::InvalidParameter) for a negative or non-finite
/// `tolerance`.
pub fn blend_path<V: MotionValidity + ?Sized>(
    path: &[Vec<f64>],
    tolerance: f64,
    validity: &V,
) -> Result<BlendedPath> {
    build(
        path,
        tolerance,
        |blend| validity.is_curve_valid(blend, 0.0, 1.0),
        |a, b| validity.is_motion_valid(a, b),
    )
}

/// [`blend_path`] with the validity as predicates on whole blends and on merged lines.
fn build(
    path: &[Vec<f64>],
    tolerance: f64,
    accept: impl Fn(&Blend) -> bool,
    accept_line: impl Fn(&[f64], &[f64]) -> bool,
) -> Result<BlendedPath> {
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(PlannerError::InvalidParameter {
            name: "tolerance",
            value: tolerance,
            reason: "must be finite and non-negative",
        });
    }
    let first = path.first().ok_or(PlannerError::EmptyPath)?;
    if first.is_empty() {
        return Err(PlannerError::EmptySpace);
    }
    let poly = Polyline::new(path, first.len())?;
    let points = poly.waypoints.len();
    let mut corners = vec![Corner::Rest(RestReason::NoTolerance); points.saturating_sub(2)];
    let merged = if tolerance > 0.0 {
        merge_collinear(&poly, tolerance, &mut corners)
    } else {
        (0..points).collect()
    };
    // A merged line replaces segments the planner certified, not itself: it is certified
    // here, and where it is refused its waypoints stay (as rests: too straight to round).
    let mut kept = Vec::with_capacity(merged.len());
    for pair in merged.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        kept.push(a);
        if b > a + 1 && !accept_line(&poly.waypoints[a], &poly.waypoints[b]) {
            for m in a + 1..b {
                kept.push(m);
                corners[m - 1] = Corner::Rest(RestReason::Degenerate);
            }
        }
    }
    kept.extend(merged.last());
    // Segments between kept waypoints: the polyline's own where nothing was merged.
    let segment = |i: usize| -> (Vec<f64>, f64) {
        let (a, b) = (kept[i], kept[i + 1]);
        if b == a + 1 {
            (poly.directions[a].clone(), poly.lengths[a])
        } else {
            let (p, q) = (&poly.waypoints[a], &poly.waypoints[b]);
            let length = distance(p, q);
            (
                p.iter().zip(q).map(|(p, q)| (q - p) / length).collect(),
                length,
            )
        }
    };
    let segments: Vec<(Vec<f64>, f64)> = (0..kept.len().saturating_sub(1)).map(segment).collect();

    // One optional blend per kept interior waypoint.
    let mut blends: Vec<Option<Blend>> = Vec::with_capacity(kept.len());
    blends.push(None);
    for c in 1..kept.len().saturating_sub(1) {
        let (prev, w, next) = (
            &poly.waypoints[kept[c - 1]],
            &poly.waypoints[kept[c]],
            &poly.waypoints[kept[c + 1]],
        );
        let (l_in, l_out) = (segments[c - 1].1, segments[c].1);
        let (outcome, blend) = if tolerance == 0.0 {
            (Corner::Rest(RestReason::NoTolerance), None)
        } else {
            let previous = blends[c - 1].as_ref();
            round_corner(prev, w, next, l_in, l_out, tolerance, previous, &accept)
        };
        corners[kept[c] - 1] = outcome;
        blends.push(blend);
    }
    blends.push(None);

    // Pieces: the line of each segment between its ends' blends, then the next blend.
    let mut pieces = Vec::new();
    let mut rest = vec![true];
    for (i, (direction, _)) in segments.into_iter().enumerate() {
        let from = match &blends[i] {
            Some(b) => b.end().to_vec(),
            None => poly.waypoints[kept[i]].clone(),
        };
        let to = match &blends[i + 1] {
            Some(b) => b.start().to_vec(),
            None => poly.waypoints[kept[i + 1]].clone(),
        };
        if from != to {
            let length = distance(&from, &to);
            pieces.push(PathPiece::Line(Line {
                from,
                to,
                direction,
                length,
            }));
            rest.push(blends[i + 1].is_none());
        }
        if let Some(b) = &blends[i + 1] {
            pieces.push(PathPiece::Blend(b.clone()));
            rest.push(false);
        }
    }
    if let Some(last) = rest.last_mut() {
        *last = true;
    }
    Ok(BlendedPath {
        start: poly.waypoints[0].clone(),
        pieces,
        rest,
        corners,
        tolerance,
    })
}

/// Indices of the waypoints of `poly` kept after merging collinear corners, marking the
/// merged ones in `corners`. A waypoint is merged when its turn (between the last kept
/// waypoint and the next one) is below [`MIN_TURN`] and every waypoint merged since the last
/// kept one, itself included, lies within `tolerance` of the line that replaces them.
fn merge_collinear(poly: &Polyline, tolerance: f64, corners: &mut [Corner]) -> Vec<usize> {
    let points = poly.waypoints.len();
    let mut kept = vec![0];
    for i in 1..points.saturating_sub(1) {
        let a = kept[kept.len() - 1];
        let (p, w, n) = (
            &poly.waypoints[a],
            &poly.waypoints[i],
            &poly.waypoints[i + 1],
        );
        let straight = turn(p, w, n, distance(p, w), poly.lengths[i]) < MIN_TURN;
        if straight && (a + 1..=i).all(|m| off_segment(&poly.waypoints[m], p, n) <= tolerance) {
            corners[i - 1] = Corner::Merged;
        } else {
            kept.push(i);
        }
    }
    if points > 1 {
        kept.push(points - 1);
    }
    kept
}

/// Distance from `q` to the segment `a → b` (`a ≠ b`).
fn off_segment(q: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let (mut dot, mut len2) = (0.0, 0.0);
    for ((q, a), b) in q.iter().zip(a).zip(b) {
        dot += (q - a) * (b - a);
        len2 += (b - a) * (b - a);
    }
    let t = (dot / len2).clamp(0.0, 1.0);
    q.iter()
        .zip(a)
        .zip(b)
        .map(|((q, a), b)| (q - a - t * (b - a)).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The blend of the corner `prev → w → next`, if any, and what was done there. `previous` is
/// the blend of the corner before, which a blend taking the whole second half of the shared
/// segment must start exactly at.
#[allow(clippy::too_many_arguments)]
fn round_corner(
    prev: &[f64],
    w: &[f64],
    next: &[f64],
    l_in: f64,
    l_out: f64,
    tolerance: f64,
    previous: Option<&Blend>,
    accept: &impl Fn(&Blend) -> bool,
) -> (Corner, Option<Blend>) {
    let theta = turn(prev, w, next, l_in, l_out);
    if theta > MAX_BLEND_TURN {
        return (Corner::Rest(RestReason::Reversal), None);
    }
    let half_in = 0.5 * l_in;
    let mut cut = (2.0 * tolerance / (0.5 * theta).sin())
        .min(half_in)
        .min(0.5 * l_out);
    for attempt in 0..=RETRIES {
        let Some(mut blend) = Blend::corner(prev, w, next, cut) else {
            return (Corner::Rest(RestReason::Degenerate), None);
        };
        // Both blends take half of the segment between them: meet exactly.
        if let Some(before) = previous.filter(|b| cut == half_in && b.cut() == half_in) {
            blend = blend.starting_at(before.end());
        }
        if accept(&blend) {
            return (Corner::Blended { cut, attempt }, Some(blend));
        }
        cut *= 0.5;
    }
    (Corner::Rest(RestReason::Refused), None)
}

#[cfg(test)]
#[path = "blend_tests.rs"]
mod tests;
