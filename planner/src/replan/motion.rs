//! [`TimedMotion`]: the motion a robot is commanded to execute, in absolute time, that can be
//! evaluated exactly at any instant, cut short by a safe stop, and extended by a new plan.
//!
//! A motion is a sequence of straight joint-space pieces, each followed at constant path
//! accelerations (at most three phases: accelerate, coast, brake). Plans become pieces by the
//! time-optimal rest-to-rest profile of each segment ([`TimedMotion::rest_to_rest`]): with rest
//! at every waypoint (see [`timing`](crate::timing)) a straight segment's optimum is
//! bang–coast–bang at the segment's path limits `V = min_j vmax_j/|u_j|`, `A = min_j
//! amax_j/|u_j|`, the same optimum the cone program of [`time_optimal`](crate::time_optimal)
//! approximates on its grid, computed here in closed form because a re-plan has milliseconds.
//! A safe stop ([`TimedMotion::brake_at`]) follows the same piece at deceleration `A`; the
//! segment's own profile brakes at `A` into the next waypoint, so the stop always ends on the
//! segment: the robot never leaves the path it was validated on.
//!
//! A motion can also run through corner blends without resting
//! ([`TimedMotion::along`], see the `along` module): then a safe stop may cross several pieces
//! (always ending before the next rest, see [`TimedMotion::brake_at`]), and the validity is
//! asked about what lies ahead piece by piece ([`TimedMotion::ahead`]), curves as curves.

use std::sync::Arc;

use super::piece::{Geometry, Piece, bang_coast_bang};
use crate::curve::Blend;
use crate::error::{PlannerError, Result};
use crate::timing::closed_form::segment_limits;
use crate::timing::{TimingLimits, Trajectory};
use crate::validity::MotionValidity;

/// Relative margin applied to the path limits, so rounding never exceeds a joint limit.
pub(super) const MARGIN: f64 = 1e-9;

/// Points [`TimedMotion::path_from`] draws inside each piece of a blend.
pub const CURVE_SAMPLES: usize = 8;

/// Waypoints closer than this (joint-space norm) are merged.
const MIN_SEGMENT: f64 = 1e-12;

/// A commanded motion in absolute time; at rest at its first configuration before it starts
/// and at its last one after it ends.
#[derive(Clone, Debug, PartialEq)]
pub struct TimedMotion {
    pub(super) start: Vec<f64>,
    pub(super) t_start: f64,
    pub(super) pieces: Vec<Piece>,
}

/// A stretch of the path a motion has ahead, as a validity checks it.
#[derive(Clone, Debug, PartialEq)]
pub enum Stretch {
    /// The straight motion from `a` to `b`.
    Line {
        /// Start.
        a: Vec<f64>,
        /// End.
        b: Vec<f64>,
    },
    /// The part `u ∈ [u0, u1]` of a corner blend.
    Curve {
        /// The blend.
        blend: Arc<Blend>,
        /// Start parameter.
        u0: f64,
        /// End parameter.
        u1: f64,
    },
}

impl Stretch {
    /// Whether `validity` certifies the stretch ([`MotionValidity::is_motion_valid`] for a
    /// line, [`MotionValidity::is_curve_valid`] for a curve).
    pub fn is_valid<V: MotionValidity + ?Sized>(&self, validity: &V) -> bool {
        match self {
            Stretch::Line { a, b } => validity.is_motion_valid(a, b),
            Stretch::Curve { blend, u0, u1 } => validity.is_curve_valid(blend, *u0, *u1),
        }
    }

    /// Where the stretch starts.
    pub fn start(&self) -> Vec<f64> {
        match self {
            Stretch::Line { a, .. } => a.clone(),
            Stretch::Curve { blend, u0, .. } => Self::on_curve(blend, *u0),
        }
    }

    /// Where the stretch ends.
    pub fn end(&self) -> Vec<f64> {
        match self {
            Stretch::Line { b, .. } => b.clone(),
            Stretch::Curve { blend, u1, .. } => Self::on_curve(blend, *u1),
        }
    }

    fn on_curve(blend: &Blend, u: f64) -> Vec<f64> {
        let mut q = vec![0.0; blend.dof()];
        blend.point(u, &mut q);
        q
    }
}

/// One stretch of the path ahead ([`TimedMotion::ahead`]) with its timing.
#[derive(Clone, Debug, PartialEq)]
pub struct Ahead {
    /// When the robot enters it (the first: the time asked about).
    pub t_enter: f64,
    /// When it leaves it.
    pub t_exit: f64,
    /// Where it runs.
    pub stretch: Stretch,
    /// Whether the robot is at rest where it ends (a waypoint of a rest-to-rest plan, a corner
    /// left unblended, the end).
    pub rest_at_exit: bool,
}

impl TimedMotion {
    /// Standing still at `q` from time `t`.
    pub fn stationary(q: &[f64], t: f64) -> Self {
        TimedMotion {
            start: q.to_vec(),
            t_start: t,
            pieces: Vec::new(),
        }
    }

    /// The time-optimal rest-to-rest motion along the polyline `path`, starting at `t0`.
    ///
    /// # Errors
    ///
    /// An empty path, waypoints of the wrong length or not finite, or invalid limits.
    pub fn rest_to_rest(path: &[Vec<f64>], limits: &TimingLimits, t0: f64) -> Result<Self> {
        let first = path.first().ok_or(PlannerError::EmptyPath)?;
        limits.validate(limits.dof())?;
        let dof = limits.dof();
        let mut motion = TimedMotion::stationary(first, t0);
        for (k, w) in path.iter().enumerate() {
            if w.len() != dof {
                return Err(PlannerError::WaypointDofMismatch {
                    waypoint: k,
                    input: w.len(),
                    required: dof,
                });
            }
            if let Some((joint, &value)) = w.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(PlannerError::NonFiniteWaypoint {
                    waypoint: k,
                    joint,
                    value,
                });
            }
        }
        for pair in path.windows(2) {
            motion.push_segment(&pair[1], limits);
        }
        Ok(motion)
    }

    /// Appends the rest-to-rest segment from the current end to `to`.
    fn push_segment(&mut self, to: &[f64], limits: &TimingLimits) {
        let from = self.end();
        let delta: Vec<f64> = to.iter().zip(&from).map(|(b, a)| b - a).collect();
        let length = delta.iter().map(|d| d * d).sum::<f64>().sqrt();
        if length < MIN_SEGMENT {
            return;
        }
        let dir: Vec<f64> = delta.iter().map(|d| d / length).collect();
        let (v, a) = segment_limits(&dir, limits);
        let (v, a) = (v * (1.0 - MARGIN), a * (1.0 - MARGIN));
        let phases = bang_coast_bang(0.0, 0.0, v, a, length);
        let t0 = self.t_end();
        self.pieces.push(Piece {
            t0,
            geometry: Geometry::Line { from, dir },
            length,
            v0: 0.0,
            brake: a,
            phases,
        });
    }

    /// When the motion starts moving.
    pub fn t_start(&self) -> f64 {
        self.t_start
    }

    /// When the motion comes to its final rest.
    pub fn t_end(&self) -> f64 {
        self.pieces.last().map_or(self.t_start, Piece::t1)
    }

    /// The final configuration.
    pub fn end(&self) -> Vec<f64> {
        self.pieces.last().map_or(self.start.clone(), Piece::end)
    }

    /// The first configuration.
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// Position and velocity at time `t` (exact).
    pub fn state(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let zero = vec![0.0; self.start.len()];
        let Some(k) = self.piece_at(t) else {
            // At rest: at the end of the last piece finished by t, else at the start.
            let q = self
                .pieces
                .iter()
                .rev()
                .find(|p| p.t1() <= t)
                .map_or_else(|| self.start.clone(), Piece::end);
            return (q, zero);
        };
        let p = &self.pieces[k];
        let (s, v) = p.path_state(t - p.t0);
        (p.point(s), p.tangent(s).iter().map(|u| u * v).collect())
    }

    /// Acceleration at time `t` (exact): `dq/ds · s̈ + d²q/ds² · ṡ²`, zero at rest. Where the
    /// path acceleration switches, the value after the switch.
    pub fn acceleration(&self, t: f64) -> Vec<f64> {
        let Some(k) = self.piece_at(t) else {
            return vec![0.0; self.start.len()];
        };
        let p = &self.pieces[k];
        let (s, v) = p.path_state(t - p.t0);
        let a = p.path_acceleration(t - p.t0);
        p.tangent(s)
            .iter()
            .zip(p.second_derivative())
            .map(|(u, h)| u * a + h * v * v)
            .collect()
    }

    /// The piece being executed at `t` (`None` before the start and after the end).
    pub(super) fn piece_at(&self, t: f64) -> Option<usize> {
        self.pieces.iter().position(|p| t >= p.t0 && t < p.t1())
    }

    /// Points along the path still ahead at time `t`, for pictures: the position at `t`, then
    /// the end of every piece not yet finished (every waypoint of a rest-to-rest plan), with
    /// [`CURVE_SAMPLES`] points inside each piece of a blend. A single point when the motion is
    /// over. Not for validation: check what lies ahead with [`ahead`](Self::ahead).
    pub fn path_from(&self, t: f64) -> Vec<Vec<f64>> {
        let mut out = vec![self.state(t).0];
        for p in &self.pieces {
            if p.t1() <= t {
                continue;
            }
            if let Geometry::Curve { .. } = p.geometry {
                let s0 = if t > p.t0 {
                    p.path_state(t - p.t0).0
                } else {
                    0.0
                };
                for i in 1..=CURVE_SAMPLES {
                    let f = i as f64 / (CURVE_SAMPLES + 1) as f64;
                    out.push(p.point(s0 + f * (p.length - s0)));
                }
            }
            out.push(p.end());
        }
        out
    }

    /// The position at `t`, then the end of every piece not yet finished, each with the time it
    /// is reached (the first: `t`): every waypoint of a rest-to-rest plan.
    pub fn rests_from(&self, t: f64) -> Vec<(f64, Vec<f64>)> {
        let mut out = vec![(t, self.state(t).0)];
        for p in &self.pieces {
            if p.t1() > t {
                out.push((p.t1(), p.end()));
            }
        }
        out
    }

    /// The path ahead at time `t`, piece by piece: the piece running at `t` from the robot's
    /// position then, and every later piece. Empty when the motion is over (or has not
    /// started and has no pieces).
    pub fn ahead(&self, t: f64) -> Vec<Ahead> {
        let mut out = Vec::new();
        for (k, p) in self.pieces.iter().enumerate() {
            let t1 = p.t1();
            if t1 <= t {
                continue;
            }
            let s = if t > p.t0 {
                p.path_state(t - p.t0).0
            } else {
                0.0
            };
            let stretch = match &p.geometry {
                Geometry::Line { .. } => Stretch::Line {
                    a: p.point(s),
                    b: p.end(),
                },
                Geometry::Curve { blend, s0 } => Stretch::Curve {
                    blend: Arc::clone(blend),
                    u0: Piece::u(blend, *s0, s),
                    u1: Piece::u(blend, *s0, p.length),
                },
            };
            let rest_at_exit = self.pieces.get(k + 1).is_none_or(|n| n.v0 <= 0.0);
            out.push(Ahead {
                t_enter: p.t0.max(t),
                t_exit: t1,
                stretch,
                rest_at_exit,
            });
        }
        out
    }

    /// Per joint, the total variation of the commanded configuration over `[t0, t1]`, exact up
    /// to rounding (a joint that turns on a blend counts both ways).
    pub fn joint_variation(&self, t0: f64, t1: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.start.len()];
        for p in &self.pieces {
            let (a, b) = (t0.max(p.t0), t1.min(p.t1()));
            if b <= a {
                continue;
            }
            let (sa, sb) = (p.path_state(a - p.t0).0, p.path_state(b - p.t0).0);
            p.add_variation(sa, sb, &mut out);
        }
        out
    }

    /// The motion up to time `t` (the piece running then is cut, so the motion ends at its
    /// position at `t`: only meaningful where the robot is at rest, or followed by a stop).
    fn cut_at(&self, t: f64) -> TimedMotion {
        let mut out = TimedMotion {
            start: self.start.clone(),
            t_start: self.t_start,
            pieces: Vec::new(),
        };
        for p in &self.pieces {
            if p.t1() <= t {
                out.pieces.push(p.clone());
            } else if p.t0 < t {
                let tau = t - p.t0;
                let (s, _) = p.path_state(tau);
                let mut cut = p.clone();
                cut.length = s;
                let mut left = tau;
                cut.phases.clear();
                for &(d, a) in &p.phases {
                    let dt = left.min(d);
                    if dt > 0.0 {
                        cut.phases.push((dt, a));
                    }
                    left -= dt;
                }
                out.pieces.push(cut);
            }
        }
        out
    }

    /// The motion as commanded until `t`, then a safe stop: the path is followed at each
    /// piece's full deceleration until rest. On a rest-to-rest plan the stop ends on the piece
    /// running at `t` (its own profile brakes at the same rate into the next waypoint); through
    /// blends it may cross several pieces, and ends no later than the next rest: the stop's
    /// speed is at most the profile's wherever both are (it brakes at least as hard on every
    /// piece), so it never passes a place where the profile is at rest. Unchanged if the robot
    /// is at rest at `t` or reaches a rest exactly then.
    pub fn brake_at(&self, t: f64) -> TimedMotion {
        let Some(k) = self.piece_at(t) else {
            // At rest (before the start, between pieces, or after the end).
            return self.cut_at(t);
        };
        let p = &self.pieces[k];
        let (s, v) = p.path_state(t - p.t0);
        let mut out = self.cut_at(t);
        if v <= 0.0 {
            return out;
        }
        let (mut v, mut t_now, mut idx) = (v, t, k);
        let mut geometry = p.continued_from(s);
        let mut room = p.length - s;
        loop {
            let piece = &self.pieces[idx];
            let brake = piece.brake;
            let stop = v / brake;
            let last = self.pieces.get(idx + 1).is_none_or(|n| n.v0 <= 0.0);
            let stop_length = v * stop - 0.5 * brake * stop * stop;
            if last || stop_length <= room {
                // Braking at this rate stops no later than the profile does; where rounding
                // puts the stop a hair past the rest, it brakes that hair harder to end there.
                let (brake, stop, length) = if stop_length <= room {
                    (brake, stop, stop_length.max(0.0))
                } else {
                    let harder = v * v / (2.0 * room.max(f64::MIN_POSITIVE));
                    // A stop commanded within rounding of the rest (a nanometre or less
                    // left, at a speed of rounding size) ends there at once.
                    debug_assert!(
                        harder <= brake * (1.0 + 1e-6) || room <= 1e-9,
                        "{harder} vs {brake}, room {room}"
                    );
                    (harder, v / harder, room)
                };
                out.pieces.push(Piece {
                    t0: t_now,
                    geometry,
                    length,
                    v0: v,
                    brake,
                    phases: vec![(stop, -brake)],
                });
                return out;
            }
            // Through the rest of this piece, then on along the next one.
            let v_exit = (v * v - 2.0 * brake * room).max(0.0).sqrt();
            let dt = (v - v_exit) / brake;
            out.pieces.push(Piece {
                t0: t_now,
                geometry,
                length: room,
                v0: v,
                brake,
                phases: vec![(dt, -brake)],
            });
            t_now += dt;
            v = v_exit;
            idx += 1;
            geometry = self.pieces[idx].continued_from(0.0);
            room = self.pieces[idx].length;
        }
    }

    /// The motion as commanded until it comes to rest at the waypoint reached at time `t_rest`
    /// (a time returned by [`rests_from`](Self::rests_from)).
    pub fn hold_at(&self, t_rest: f64) -> TimedMotion {
        self.cut_at(t_rest)
    }

    /// This motion followed by `next`, which must start where this one ends (at rest), at or
    /// after its end.
    ///
    /// # Errors
    ///
    /// [`InvalidParameter`](PlannerError::InvalidParameter) when `next` starts before this
    /// motion ends or elsewhere than its end.
    pub fn then(mut self, next: TimedMotion) -> Result<TimedMotion> {
        let gap: f64 = self
            .end()
            .iter()
            .zip(&next.start)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            .sqrt();
        if gap > 1e-9 || next.start.len() != self.start.len() {
            return Err(PlannerError::InvalidParameter {
                name: "next motion start",
                value: gap,
                reason: "must be the end of the motion it follows",
            });
        }
        if next.t_start < self.t_end() - 1e-12 {
            return Err(PlannerError::InvalidParameter {
                name: "next motion start time",
                value: next.t_start,
                reason: "must not begin before the motion it follows ends",
            });
        }
        self.pieces.extend(next.pieces);
        Ok(self)
    }

    /// Longest time a safe stop can take when it is commanded anywhere in `[t0, t1]`. A stop
    /// commanded on piece p brakes at each piece's deceleration `A_q` and enters the later
    /// pieces at speeds `e_q`; its duration is `Σ_q (e_q − e_{q+1})/A_q = e_p/A_p + Σ_{q>p}
    /// e_q·(1/A_q − 1/A_{q−1})`. With `e_p` at most p's peak speed, and each later `e_q` at most
    /// the profile's speed there (the stop is never faster than the profile) and at most what
    /// is left after braking through the piece before (`√(e_{q−1}² − 2·A_{q−1}·L_{q−1})`), every
    /// term is bounded; on a rest-to-rest plan the bound is the peak speed over the deceleration.
    pub fn stopping_time_within(&self, t0: f64, t1: f64) -> f64 {
        (0..self.pieces.len())
            .filter(|&k| self.pieces[k].t1() > t0 && self.pieces[k].t0 < t1)
            .map(|k| self.stop_bound(k))
            .fold(0.0, f64::max)
    }

    /// The bound of [`stopping_time_within`](Self::stopping_time_within) for a stop commanded
    /// on piece `k`.
    pub(super) fn stop_bound(&self, k: usize) -> f64 {
        let p = &self.pieces[k];
        let peak = p.peak_speed();
        let mut bound = peak / p.brake;
        let (mut prev, mut entry) = (p.brake, peak);
        for q in &self.pieces[k + 1..] {
            // The speed the stop can still have entering q (braking from anywhere on p, so
            // possibly from its very end).
            entry = entry.min(q.v0);
            if entry <= 0.0 {
                break;
            }
            bound += entry * (1.0 / q.brake - 1.0 / prev).max(0.0);
            prev = q.brake;
            entry = (entry * entry - 2.0 * q.brake * q.length).max(0.0).sqrt();
        }
        bound
    }

    /// How long the robot is at rest within `[t0, t1]`, seconds: the time no piece runs
    /// (before the start, between pieces, after the end). Instants of rest at a waypoint take
    /// no time.
    pub fn time_at_rest(&self, t0: f64, t1: f64) -> f64 {
        let moving: f64 = self
            .pieces
            .iter()
            .map(|p| (p.t1().min(t1) - p.t0.max(t0)).max(0.0))
            .sum();
        ((t1 - t0).max(0.0) - moving).max(0.0)
    }

    /// Samples `[t0, t1]` at `rate_hz` (times relative to `t0`; the last sample at `t1`).
    pub fn sample(&self, t0: f64, t1: f64, rate_hz: f64) -> Trajectory {
        let period = 1.0 / rate_hz;
        let duration = (t1 - t0).max(0.0);
        let mut t = Vec::new();
        let mut i = 0u64;
        while (i as f64) * period < duration - 1e-9 * period {
            t.push(i as f64 * period);
            i += 1;
        }
        t.push(duration);
        let (q, qd) = t.iter().map(|&tau| self.state(t0 + tau)).unzip();
        Trajectory {
            duration_s: duration,
            rate_hz,
            t,
            q,
            qd,
        }
    }

    /// Knot times for handing the motion from `t0` on to a controller that interpolates
    /// between timed points: every `period` seconds, every instant where a piece or its path
    /// acceleration changes, and the final rest, in increasing order (`t0` first; `t0` alone
    /// when the motion is over by then).
    ///
    /// Between two knots a straight piece runs with one path acceleration, so its joint
    /// positions are quadratic in time there: spline interpolation through the knots' exact
    /// positions and velocities (cubic) or also accelerations (quintic) reproduces it
    /// exactly. On a blend the positions are quartic in time between knots; a cubic through
    /// them deviates by at most [`knot_deviation`](Self::knot_deviation).
    pub fn knots(&self, t0: f64, period: f64) -> Vec<f64> {
        let end = self.t_end();
        let mut out = vec![t0];
        if end <= t0 {
            return out;
        }
        let mut times: Vec<f64> = Vec::new();
        for p in &self.pieces {
            let mut t = p.t0;
            times.push(t);
            for &(d, _) in &p.phases {
                t += d;
                times.push(t);
            }
        }
        if period > 0.0 && period.is_finite() {
            let mut i = 1u64;
            while t0 + i as f64 * period < end {
                times.push(t0 + i as f64 * period);
                i += 1;
            }
        }
        times.retain(|&t| t > t0 && t < end);
        times.sort_by(f64::total_cmp);
        // Knots closer than a microsecond are one (below any controller's resolution).
        for t in times {
            if t - out[out.len() - 1] > 1e-6 {
                out.push(t);
            }
        }
        if end - out[out.len() - 1] <= 1e-6 && out.len() > 1 {
            out.pop();
        }
        out.push(end);
        out
    }

    /// Largest deviation, per joint, of a cubic spline through `knots` (exact positions and
    /// velocities there) from the motion. Zero on straight pieces. On a blend `q(t) = P(σ(t))`
    /// with `P'' = c` constant and `σ'' = a` constant between knots, so the fourth time
    /// derivative of `q` is `3·c·a²` (`q''' = 3·c·σ'·a`) and a cubic Hermite interpolant over an
    /// interval of length `h` deviates by at most `3·|c|·a²·h⁴/384`. The knots must split the motion where
    /// [`knots`](Self::knots) does (every piece and phase boundary is a knot).
    pub fn knot_deviation(&self, knots: &[f64]) -> Vec<f64> {
        let mut dev = vec![0.0; self.start.len()];
        for w in knots.windows(2) {
            let mid = 0.5 * (w[0] + w[1]);
            let Some(k) = self.piece_at(mid) else {
                continue;
            };
            let p = &self.pieces[k];
            let acc = p.path_acceleration(mid - p.t0);
            let h = w[1] - w[0];
            for (d, c) in dev.iter_mut().zip(p.second_derivative()) {
                *d = f64::max(*d, 3.0 * c.abs() * acc * acc * h.powi(4) / 384.0);
            }
        }
        dev
    }
}

#[cfg(test)]
#[path = "motion_tests.rs"]
pub(super) mod tests;
