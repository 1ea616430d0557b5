//! Corner blends: the quadratic Bézier curves that round a polyline's corners, so a trajectory
//! can pass a former waypoint without stopping.
//!
//! A [`Blend`] at corner `w` between the segments `prev → w` and `w → next` starts at
//! `p0 = w − d·u_in` on the incoming segment and ends at `p2 = w + d·u_out` on the outgoing one
//! (`u_in`, `u_out` the unit directions in the Euclidean joint metric):
//!
//! ```text
//! q(u) = (1 − u)²·p0 + 2u(1 − u)·w + u²·p2,   u ∈ [0, 1]
//! ```
//!
//! Measured by `σ = 2d·u` (σ ∈ [0, 2d], [`Blend::length`]), the tangent `dq/dσ` equals `u_in` at
//! the start and `u_out` at the end, so the path's direction is continuous where a blend meets
//! its segments, and `d²q/dσ² = (p2 − 2w + p0)/(2d²)` is constant. Every joint is a quadratic in
//! `u`, so its **total variation** over any sub-interval — how far it travels, out and back
//! included, not only its net change — is exact ([`Blend::variation`]): motion checks bound
//! each sub-interval of a curve by it, never by the chord between its end points. The curve
//! lies in the triangle `(p0, w, p2)`; within a joint box that holds the three points, it holds
//! the whole curve.

use crate::space::euclidean;

/// A quadratic Bézier corner blend (see the module docs). Built by [`Blend::corner`], which
/// keeps `p0` and `p2` on the two segments at the same distance `d` from the corner.
#[derive(Debug, Clone, PartialEq)]
pub struct Blend {
    p0: Vec<f64>,
    w: Vec<f64>,
    p2: Vec<f64>,
    d: f64,
}

/// Turns smaller than this (radians) are straight: nothing to round.
pub const MIN_TURN: f64 = 1e-9;

/// Relative rounding slack added to each joint's variation (the curve's values are computed
/// with a few roundings of numbers up to the control points' size).
const SLACK: f64 = 1e-12;

impl Blend {
    /// The blend of the corner at `w` between `prev → w` and `w → next`, leaving each segment
    /// `d` from the corner. `None` when the lengths differ, a value is not finite, `d` is not
    /// positive or exceeds either segment's length, `d` is so small that the curvature is not
    /// representable, or the corner turns by less than 1e-9 rad
    /// (the segments are collinear: there is no corner to round; see [`MIN_TURN`]).
    pub fn corner(prev: &[f64], w: &[f64], next: &[f64], d: f64) -> Option<Self> {
        if prev.len() != w.len() || next.len() != w.len() || w.is_empty() {
            return None;
        }
        let finite = prev.iter().chain(w).chain(next).all(|x| x.is_finite());
        if !(d.is_finite() && d > 0.0 && finite) {
            return None;
        }
        let l_in = euclidean(w, prev);
        let l_out = euclidean(next, w);
        if !(d <= l_in && d <= l_out) {
            return None;
        }
        if turn(prev, w, next, l_in, l_out) < MIN_TURN {
            return None;
        }
        let p0 = prev
            .iter()
            .zip(w)
            .map(|(p, w)| w - d * (w - p) / l_in)
            .collect();
        let p2 = next
            .iter()
            .zip(w)
            .map(|(n, w)| w + d * (n - w) / l_out)
            .collect();
        let blend = Self {
            p0,
            w: w.to_vec(),
            p2,
            d,
        };
        // So small a cut that the curvature is not representable: nothing to round with.
        let mut h = vec![0.0; blend.dof()];
        blend.curvature(&mut h);
        h.iter().all(|x| x.is_finite()).then_some(blend)
    }

    /// `self` with its start moved to `p0`, which must be the end of the previous piece and
    /// equal the current start up to rounding (two blends that meet half way along a
    /// segment compute that point twice): so consecutive pieces join exactly.
    pub(crate) fn starting_at(mut self, p0: &[f64]) -> Self {
        debug_assert!(euclidean(p0, &self.p0) <= 1e-9 * (1.0 + self.d));
        self.p0.copy_from_slice(p0);
        self
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.w.len()
    }

    /// Where the blend leaves the incoming segment (`u = 0`).
    pub fn start(&self) -> &[f64] {
        &self.p0
    }

    /// The corner it rounds (the middle control point; not on the curve).
    pub fn corner_point(&self) -> &[f64] {
        &self.w
    }

    /// Where the blend joins the outgoing segment (`u = 1`).
    pub fn end(&self) -> &[f64] {
        &self.p2
    }

    /// Distance from the corner to where the blend starts and ends along each segment.
    pub fn cut(&self) -> f64 {
        self.d
    }

    /// Length of the path parameter over the blend: `σ = 2d·u`.
    pub fn length(&self) -> f64 {
        2.0 * self.d
    }

    /// The configuration at `u ∈ [0, 1]`, into `out` (the blend's length). Each joint stays
    /// within its three control values (exactly the corner's where they are equal), as the
    /// curve itself does, whatever the rounding.
    pub fn point(&self, u: f64, out: &mut [f64]) {
        let (a, b, c) = ((1.0 - u) * (1.0 - u), 2.0 * u * (1.0 - u), u * u);
        for (((o, p0), w), p2) in out.iter_mut().zip(&self.p0).zip(&self.w).zip(&self.p2) {
            let (lo, hi) = (p0.min(*w).min(*p2), p0.max(*w).max(*p2));
            *o = (a * p0 + b * w + c * p2).clamp(lo, hi);
        }
    }

    /// `dq/dσ` at `u ∈ [0, 1]`, into `out`: the incoming direction at 0, the outgoing at 1.
    pub fn tangent(&self, u: f64, out: &mut [f64]) {
        for (((o, p0), w), p2) in out.iter_mut().zip(&self.p0).zip(&self.w).zip(&self.p2) {
            *o = ((1.0 - u) * (w - p0) + u * (p2 - w)) / self.d;
        }
    }

    /// `d²q/dσ²`, constant along the blend, into `out`.
    pub fn curvature(&self, out: &mut [f64]) {
        let s = 1.0 / (2.0 * self.d * self.d);
        for (((o, p0), w), p2) in out.iter_mut().zip(&self.p0).zip(&self.w).zip(&self.p2) {
            *o = (p2 - 2.0 * w + p0) * s;
        }
    }

    /// Largest distance of the curve from the corner (at `u = 1/2`): `|p0 − 2w + p2| / 4`.
    pub fn deviation(&self) -> f64 {
        self.p0
            .iter()
            .zip(&self.w)
            .zip(&self.p2)
            .map(|((p0, w), p2)| (p0 - 2.0 * w + p2).powi(2))
            .sum::<f64>()
            .sqrt()
            / 4.0
    }

    /// Per joint, the total variation of `q_k(u)` over `[u0, u1]` (`0 ≤ u0 ≤ u1 ≤ 1`), into
    /// `out`: the net change where the joint is monotone there, the way out plus the way back
    /// where it turns inside the interval, plus a relative rounding slack. Never below the
    /// exact variation; exactly 0 for a joint whose three control values are equal.
    pub fn variation(&self, u0: f64, u1: f64, out: &mut [f64]) {
        let controls = self.p0.iter().zip(&self.w).zip(&self.p2);
        for (o, ((&p0, &w), &p2)) in out.iter_mut().zip(controls) {
            // A joint that does not move travels nothing, exactly.
            if p0 == w && w == p2 {
                *o = 0.0;
                continue;
            }
            let q = |u: f64| (1.0 - u) * (1.0 - u) * p0 + 2.0 * u * (1.0 - u) * w + u * u * p2;
            let (alpha, beta) = (w - p0, p2 - w);
            let (q0, q1) = (q(u0), q(u1));
            let mut tv = (q1 - q0).abs();
            // dq/du = 2(α + u(β − α)) vanishes inside (0, 1) iff α and β have opposite signs.
            if alpha * beta < 0.0 {
                let turn = alpha / (alpha - beta);
                if u0 < turn && turn < u1 {
                    let qt = q(turn);
                    tv = (qt - q0).abs() + (q1 - qt).abs();
                }
            }
            *o = tv + SLACK * (1.0 + p0.abs() + w.abs() + p2.abs());
        }
    }
}

/// The turn angle at `w` between `prev → w` and `w → next` (segment lengths `l_in`, `l_out`),
/// as `2·asin(|u_out − u_in| / 2)`: accurate for small turns, unlike `acos(u_in·u_out)`, which
/// cannot resolve turns below about 1e-8 rad.
pub(crate) fn turn(prev: &[f64], w: &[f64], next: &[f64], l_in: f64, l_out: f64) -> f64 {
    let chord = prev
        .iter()
        .zip(w)
        .zip(next)
        .map(|((p, w), n)| ((n - w) / l_out - (w - p) / l_in).powi(2))
        .sum::<f64>()
        .sqrt();
    2.0 * (0.5 * chord).min(1.0).asin()
}

#[cfg(test)]
#[path = "curve_tests.rs"]
mod tests;
