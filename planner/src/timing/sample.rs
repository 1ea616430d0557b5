//! Sampling a path-speed profile at a fixed rate into a joint-space [`Trajectory`].
//!
//! Between grid points the path acceleration is constant, so with `τ = t − t_k` on interval `k`
//! the path speed and position are exact: `ṡ(t) = ṡ_k + a_k τ` and
//! `s(t) = s_k + (ṡ_k + ṡ(t)) τ / 2`. Joint values follow the path's piece at `s`: on a
//! straight segment `q = w_i + (s − S_i)/L_i · (w_{i+1} − w_i)`, on a blend its point
//! [`Blend::point`](crate::Blend::point) at `u = s / 2d`; joint velocities are `q̇ = q'(s) ṡ`.

use std::fmt::Write as _;

use super::path::{Geometry, Grid};
use super::profile::Profile;
use crate::error::{PlannerError, Result};

/// Sample times closer than this fraction of a period to the final time are dropped, so the
/// final sample is never a near-duplicate of the last regular one.
const MIN_LAST_GAP: f64 = 1e-6;

/// A time-parameterised joint trajectory sampled at a fixed rate.
///
/// Samples are at `t = i / rate_hz` for every `i` with `t < duration_s`, plus a final sample at
/// `t = duration_s` (the last gap may therefore be shorter, or up to a millionth of a period
/// longer, than `1 / rate_hz`). A zero-duration trajectory has a single sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Total duration in seconds.
    pub duration_s: f64,
    /// Sample rate in Hz.
    pub rate_hz: f64,
    /// Sample times in seconds, increasing, starting at 0 and ending at `duration_s`.
    pub t: Vec<f64>,
    /// Joint positions at each sample.
    pub q: Vec<Vec<f64>>,
    /// Joint velocities at each sample.
    pub qd: Vec<Vec<f64>>,
}

impl Trajectory {
    /// Number of joints (zero for an empty trajectory).
    pub fn dof(&self) -> usize {
        self.q.first().map_or(0, Vec::len)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the trajectory has no samples (never true for one built by this crate).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// CSV with header `t,q0,…,q{n-1},qd0,…,qd{n-1}` and one line per sample.
    pub fn to_csv(&self) -> String {
        let names: Vec<String> = (0..self.dof()).map(|j| j.to_string()).collect();
        self.csv(&names, "q", "qd")
    }

    /// CSV with header `t,q_<name>,…,qd_<name>,…` using the given joint names (one per joint).
    pub fn to_csv_named<S: AsRef<str>>(&self, names: &[S]) -> Result<String> {
        if names.len() != self.dof() {
            return Err(PlannerError::DofMismatch {
                input: names.len(),
                required: self.dof(),
            });
        }
        let names: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
        Ok(self.csv(&names, "q_", "qd_"))
    }

    fn csv<S: AsRef<str>>(&self, names: &[S], q: &str, qd: &str) -> String {
        let mut out = String::from("t");
        for prefix in [q, qd] {
            for name in names {
                // Writing to a String cannot fail.
                let _ = write!(out, ",{prefix}{}", name.as_ref());
            }
        }
        out.push('\n');
        for ((t, q), qd) in self.t.iter().zip(&self.q).zip(&self.qd) {
            let _ = write!(out, "{t}");
            for v in q.iter().chain(qd) {
                let _ = write!(out, ",{v}");
            }
            out.push('\n');
        }
        out
    }
}

/// The trajectory that stays at `q` for zero time.
pub(crate) fn stationary(q: &[f64], rate_hz: f64) -> Trajectory {
    Trajectory {
        duration_s: 0.0,
        rate_hz,
        t: vec![0.0],
        q: vec![q.to_vec()],
        qd: vec![vec![0.0; q.len()]],
    }
}

/// Samples `profile` on `grid` over `path` at `rate_hz`.
pub(crate) fn sample(
    path: &impl Geometry,
    grid: &Grid,
    profile: &Profile,
    rate_hz: f64,
) -> Trajectory {
    let duration = profile.duration();
    let period = 1.0 / rate_hz;
    let mut times = Vec::new();
    let mut i = 0u64;
    loop {
        let t = i as f64 * period;
        if t >= duration - MIN_LAST_GAP * period {
            break;
        }
        times.push(t);
        i += 1;
    }
    times.push(duration);

    let mut q = Vec::with_capacity(times.len());
    let mut qd = Vec::with_capacity(times.len());
    let last = grid.intervals.len() - 1;
    let mut k = 0;
    for &t in &times[..times.len() - 1] {
        while k < last && t >= profile.t[k + 1] {
            k += 1;
        }
        let iv = &grid.intervals[k];
        let (sd0, sd1) = (profile.sd[k], profile.sd[k + 1]);
        let tau = (t - profile.t[k]).clamp(0.0, profile.t[k + 1] - profile.t[k]);
        let sd = (sd0 + profile.a[k] * tau).clamp(sd0.min(sd1), sd0.max(sd1));
        let s = (iv.s_start + 0.5 * (sd0 + sd) * tau).clamp(iv.s_start, iv.s_start + iv.ds);
        q.push(path.point(iv.piece, s));
        qd.push(path.velocity(iv.piece, s, sd));
    }
    let end = path.end();
    qd.push(vec![0.0; end.len()]);
    q.push(end);
    Trajectory {
        duration_s: duration,
        rate_hz,
        t: times,
        q,
        qd,
    }
}
