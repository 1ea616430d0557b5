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

use crate::error::{PlannerError, Result};
use crate::timing::closed_form::segment_limits;
use crate::timing::{TimingLimits, Trajectory};

/// Relative margin applied to the path limits, so rounding never exceeds a joint limit.
const MARGIN: f64 = 1e-9;

/// Waypoints closer than this (joint-space norm) are merged.
const MIN_SEGMENT: f64 = 1e-12;

/// One straight piece followed with piecewise-constant path acceleration.
#[derive(Clone, Debug, PartialEq)]
struct Piece {
    /// Start time, seconds.
    t0: f64,
    /// Start configuration.
    from: Vec<f64>,
    /// Unit direction in joint space.
    dir: Vec<f64>,
    /// Path length (joint-space norm).
    length: f64,
    /// Path speed at `t0`.
    v0: f64,
    /// Path deceleration limit of this direction (for safe stops).
    brake: f64,
    /// Phases `(duration, path acceleration)`.
    phases: Vec<(f64, f64)>,
}

impl Piece {
    fn duration(&self) -> f64 {
        self.phases.iter().map(|p| p.0).sum()
    }

    fn t1(&self) -> f64 {
        self.t0 + self.duration()
    }

    /// Path position and speed `tau` seconds into the piece (clamped to the piece).
    fn path_state(&self, tau: f64) -> (f64, f64) {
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

    fn point(&self, s: f64) -> Vec<f64> {
        self.from
            .iter()
            .zip(&self.dir)
            .map(|(f, u)| f + u * s)
            .collect()
    }

    fn end(&self) -> Vec<f64> {
        self.point(self.length)
    }

    /// Largest path speed within the piece.
    fn peak_speed(&self) -> f64 {
        let mut v = self.v0;
        let mut peak = v;
        for &(d, a) in &self.phases {
            v = (v + a * d).max(0.0);
            peak = peak.max(v);
        }
        peak
    }
}

/// A commanded motion in absolute time; at rest at its first configuration before it starts
/// and at its last one after it ends.
#[derive(Clone, Debug, PartialEq)]
pub struct TimedMotion {
    start: Vec<f64>,
    t_start: f64,
    pieces: Vec<Piece>,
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
        let phases = if length >= v * v / a {
            let ramp = v / a;
            vec![(ramp, a), (length / v - ramp, 0.0), (ramp, -a)]
        } else {
            let half = (length / a).sqrt();
            vec![(half, a), (half, -a)]
        };
        let t0 = self.t_end();
        self.pieces.push(Piece {
            t0,
            from,
            dir,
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
        (p.point(s), p.dir.iter().map(|u| u * v).collect())
    }

    /// The piece being executed at `t` (`None` before the start and after the end).
    fn piece_at(&self, t: f64) -> Option<usize> {
        self.pieces.iter().position(|p| t >= p.t0 && t < p.t1())
    }

    /// The geometric path still ahead at time `t`: the position at `t`, then every waypoint
    /// not yet reached. A single point when the motion is over.
    pub fn path_from(&self, t: f64) -> Vec<Vec<f64>> {
        self.rests_from(t).into_iter().map(|(_, q)| q).collect()
    }

    /// [`path_from`](Self::path_from) with the time each point is reached (the first: `t`).
    pub fn rests_from(&self, t: f64) -> Vec<(f64, Vec<f64>)> {
        let mut out = vec![(t, self.state(t).0)];
        for p in &self.pieces {
            if p.t1() > t {
                out.push((p.t1(), p.end()));
            }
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

    /// The motion as commanded until `t`, then a safe stop: the piece running at `t` is
    /// followed at its full deceleration until rest. Unchanged if the robot is at rest at `t`
    /// or reaches a waypoint exactly then.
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
        let stop = v / p.brake;
        // Braking at A from the profile stops no later than the segment's own profile does.
        let length = (v * stop - 0.5 * p.brake * stop * stop)
            .min(p.length - s)
            .max(0.0);
        out.pieces.push(Piece {
            t0: t,
            from: p.point(s),
            dir: p.dir.clone(),
            length,
            v0: v,
            brake: p.brake,
            phases: vec![(stop, -p.brake)],
        });
        out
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

    /// Longest time a safe stop can take when it is commanded anywhere in `[t0, t1]`: the
    /// peak path speed over the pieces running then divided by their deceleration.
    pub fn stopping_time_within(&self, t0: f64, t1: f64) -> f64 {
        self.pieces
            .iter()
            .filter(|p| p.t1() > t0 && p.t0 < t1)
            .map(|p| p.peak_speed() / p.brake)
            .fold(0.0, f64::max)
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
}

#[cfg(test)]
#[path = "motion_tests.rs"]
mod tests;
