//! One piece of a [`TimedMotion`](super::TimedMotion): a straight joint-space piece or part of
//! a corner blend, followed with piecewise-constant path acceleration.

use std::sync::Arc;

use crate::curve::Blend;

/// Where a piece runs.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Geometry {
    /// `from + dir·s`.
    Line {
        /// Start configuration.
        from: Vec<f64>,
        /// Unit direction in joint space.
        dir: Vec<f64>,
    },
    /// The blend from its parameter `σ = s0 + s` on (`σ = 2d·u`).
    Curve {
        /// The blend (shared with the pieces cut from it).
        blend: Arc<Blend>,
        /// Where on the blend the piece starts, in `σ`.
        s0: f64,
    },
}

/// One piece of a motion (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Piece {
    /// Start time, seconds.
    pub(super) t0: f64,
    /// Where it runs.
    pub(super) geometry: Geometry,
    /// Path length (joint-space norm on lines, `σ` on blends).
    pub(super) length: f64,
    /// Path speed at `t0`.
    pub(super) v0: f64,
    /// Path deceleration a safe stop may use on this piece at any speed the motion reaches
    /// on it.
    pub(super) brake: f64,
    /// Phases `(duration, path acceleration)`.
    pub(super) phases: Vec<(f64, f64)>,
}

impl Piece {
    pub(super) fn duration(&self) -> f64 {
        self.phases.iter().map(|p| p.0).sum()
    }

    pub(super) fn t1(&self) -> f64 {
        self.t0 + self.duration()
    }

    /// Path position and speed `tau` seconds into the piece (clamped to the piece).
    pub(super) fn path_state(&self, tau: f64) -> (f64, f64) {
        let mut s = 0.0;
        let mut v = self.v0;
        let mut left = tau.max(0.0);
        for &(d, a) in &self.phases {
            let dt = left.min(d);
            s += v * dt + 0.5 * a * dt * dt;
            v = (v + a * dt).max(0.0);
            left -= dt;
            if left <= 0.0 {
                break;
            }
        }
        (s.clamp(0.0, self.length), v)
    }

    /// Path acceleration `tau` seconds into the piece: that of the phase then running (0
    /// past the last phase). At a phase boundary, the later phase's.
    pub(super) fn path_acceleration(&self, tau: f64) -> f64 {
        let mut left = tau.max(0.0);
        for &(d, a) in &self.phases {
            if left < d {
                return a;
            }
            left -= d;
        }
        0.0
    }

    /// `d²q/ds²` (zero on lines; constant along a blend).
    pub(super) fn second_derivative(&self) -> Vec<f64> {
        match &self.geometry {
            Geometry::Line { dir, .. } => vec![0.0; dir.len()],
            Geometry::Curve { blend, .. } => {
                let mut h = vec![0.0; blend.dof()];
                blend.curvature(&mut h);
                h
            }
        }
    }

    /// The blend parameter `u` at `s` into a curve piece starting at `s0` on `blend`.
    pub(super) fn u(blend: &Blend, s0: f64, s: f64) -> f64 {
        ((s0 + s) / blend.length()).clamp(0.0, 1.0)
    }

    /// The configuration at path position `s`.
    pub(super) fn point(&self, s: f64) -> Vec<f64> {
        match &self.geometry {
            Geometry::Line { from, dir } => from.iter().zip(dir).map(|(f, u)| f + u * s).collect(),
            Geometry::Curve { blend, s0 } => {
                let mut q = vec![0.0; blend.dof()];
                blend.point(Self::u(blend, *s0, s), &mut q);
                q
            }
        }
    }

    /// `dq/ds` at path position `s`.
    pub(super) fn tangent(&self, s: f64) -> Vec<f64> {
        match &self.geometry {
            Geometry::Line { dir, .. } => dir.clone(),
            Geometry::Curve { blend, s0 } => {
                let mut t = vec![0.0; blend.dof()];
                blend.tangent(Self::u(blend, *s0, s), &mut t);
                t
            }
        }
    }

    pub(super) fn end(&self) -> Vec<f64> {
        self.point(self.length)
    }

    /// The same geometry from path position `s` on (a line restarted at its point there, a
    /// curve from `s0 + s`).
    pub(super) fn continued_from(&self, s: f64) -> Geometry {
        match &self.geometry {
            Geometry::Line { dir, .. } => Geometry::Line {
                from: self.point(s),
                dir: dir.clone(),
            },
            Geometry::Curve { blend, s0 } => Geometry::Curve {
                blend: Arc::clone(blend),
                s0: s0 + s,
            },
        }
    }

    /// Largest path speed within the piece.
    pub(super) fn peak_speed(&self) -> f64 {
        let mut v = self.v0;
        let mut peak = v;
        for &(d, a) in &self.phases {
            v = (v + a * d).max(0.0);
            peak = peak.max(v);
        }
        peak
    }

    /// Per joint, the total variation of the configuration between path positions `sa ≤ sb`,
    /// added to `out`.
    pub(super) fn add_variation(&self, sa: f64, sb: f64, out: &mut [f64]) {
        match &self.geometry {
            Geometry::Line { dir, .. } => {
                for (o, u) in out.iter_mut().zip(dir) {
                    *o += u.abs() * (sb - sa).max(0.0);
                }
            }
            Geometry::Curve { blend, s0 } => {
                let mut tv = vec![0.0; blend.dof()];
                let (ua, ub) = (Self::u(blend, *s0, sa), Self::u(blend, *s0, sb));
                blend.variation(ua, ub.max(ua), &mut tv);
                for (o, v) in out.iter_mut().zip(&tv) {
                    *o += v;
                }
            }
        }
    }
}

/// Phases of a piece of `length` entered at `v_in` and left at `v_out` (`|v_in² − v_out²| ≤
/// 2·a·length`, both at most `cap`): up at `a` to at most `cap`, coast, down at `a`.
pub(super) fn bang_coast_bang(
    v_in: f64,
    v_out: f64,
    cap: f64,
    a: f64,
    length: f64,
) -> Vec<(f64, f64)> {
    if v_in == 0.0 && v_out == 0.0 {
        // The rest-to-rest profile of `TimedMotion::rest_to_rest`.
        return if length >= cap * cap / a {
            let ramp = cap / a;
            vec![(ramp, a), (length / cap - ramp, 0.0), (ramp, -a)]
        } else {
            let half = (length / a).sqrt();
            vec![(half, a), (half, -a)]
        };
    }
    let reachable = ((2.0 * a * length + v_in * v_in + v_out * v_out) / 2.0).sqrt();
    let peak = cap.min(reachable).max(v_in).max(v_out);
    let up = (peak * peak - v_in * v_in) / (2.0 * a);
    let down = (peak * peak - v_out * v_out) / (2.0 * a);
    let coast = (length - up - down).max(0.0);
    let mut phases = Vec::with_capacity(3);
    for (d, acc) in [
        ((peak - v_in) / a, a),
        (if peak > 0.0 { coast / peak } else { 0.0 }, 0.0),
        ((peak - v_out) / a, -a),
    ] {
        if d > 0.0 {
            phases.push((d, acc));
        }
    }
    phases
}
