//! Turning the solver's `b_k = ṡ²` into a path-speed profile that provably respects the limits.
//!
//! An interior-point solution satisfies its constraints only up to the solver tolerance, so it
//! is made conservative before use:
//!
//! 1. clamp every `b_k` into `[0, (1 − MARGIN) · bmax_k]`, where `bmax_k` is the velocity bound
//!    of the adjacent intervals, and set `b_k = 0` at rest points;
//! 2. enforce `|b_{k+1} − b_k| ≤ 2 Δs_k (1 − MARGIN) · Amax_k` by a forward pass
//!    (`b_{k+1} ← min(b_{k+1}, b_k + 2Δs_k Amax_k)`) and a backward pass (the mirror image).
//!    Both passes only lower `b`, and after the backward pass both inequalities hold;
//! 3. recompute `ṡ_k = √b_k`, the interval durations `Δt_k = 2Δs_k / (ṡ_k + ṡ_{k+1})` and the
//!    accelerations `a_k = (ṡ_{k+1} − ṡ_k) / Δt_k` consistently, then verify every interval
//!    against the limits; an interval that fails (by rounding) has its acceleration bound
//!    tightened further and the passes are repeated, slowing that part of the path down.
//!
//! On a straight segment `q̇ = u ṡ` and `q̈ = u s̈` exactly, and `ṡ` is monotone within an
//! interval, so the checks at grid points and per interval cover the continuous trajectory.
//! This repair assumes `q'' = 0` (straight segments); curved paths would also need the
//! `q'' b` term bounded here.

use super::limits::TimingLimits;
use super::path::Grid;
use crate::error::{PlannerError, Result};

/// Relative safety margin applied to every bound before sampling.
pub(crate) const MARGIN: f64 = 1e-9;

/// Rounds of tightening before giving up on an interval that still fails its check.
const MAX_TIGHTEN: usize = 8;

/// A feasible path-speed profile on the grid.
#[derive(Debug, Clone)]
pub(crate) struct Profile {
    /// `ṡ` at each grid point.
    pub sd: Vec<f64>,
    /// Time at each grid point (`t_0 = 0`).
    pub t: Vec<f64>,
    /// Constant path acceleration `s̈` on each interval.
    pub a: Vec<f64>,
}

impl Profile {
    /// Total duration.
    pub(super) fn duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }
}

/// Largest admissible `ṡ²` at each grid point from the velocity limits of adjacent intervals.
fn velocity_bounds(grid: &Grid, limits: &TimingLimits) -> Vec<f64> {
    let mut bmax = vec![f64::INFINITY; grid.points()];
    for (k, iv) in grid.intervals.iter().enumerate() {
        for (point, dq) in [(k, &iv.dq_start), (k + 1, &iv.dq_end)] {
            for (&g, &vmax) in dq.iter().zip(&limits.velocity) {
                if g != 0.0 {
                    bmax[point] = bmax[point].min((vmax / g) * (vmax / g));
                }
            }
        }
    }
    bmax
}

/// Largest admissible `|s̈|` on each interval from the acceleration limits (straight segments).
fn acceleration_bounds(grid: &Grid, limits: &TimingLimits) -> Vec<f64> {
    grid.intervals
        .iter()
        .map(|iv| {
            iv.dq_mid
                .iter()
                .zip(&limits.acceleration)
                .filter(|(g, _)| **g != 0.0)
                .map(|(g, amax)| amax / g.abs())
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// Does interval `k` of the profile respect every joint limit (with `q'' = 0`)?
fn interval_ok(grid: &Grid, limits: &TimingLimits, sd: &[f64], a: f64, k: usize) -> bool {
    let iv = &grid.intervals[k];
    let speed_ok = |dq: &[f64], sd: f64| {
        dq.iter()
            .zip(&limits.velocity)
            .all(|(g, vmax)| (g * sd).abs() <= *vmax)
    };
    let accel_ok = iv
        .dq_mid
        .iter()
        .zip(&iv.ddq_mid)
        .zip(&limits.acceleration)
        .all(|((g, h), amax)| {
            let b = sd[k].max(sd[k + 1]).powi(2);
            (g * a).abs() + h.abs() * b <= *amax
        });
    a.is_finite() && speed_ok(&iv.dq_start, sd[k]) && speed_ok(&iv.dq_end, sd[k + 1]) && accel_ok
}

/// Builds a limit-respecting profile from the solver's `b` (see the module docs).
pub(crate) fn repair(grid: &Grid, limits: &TimingLimits, b_raw: &[f64]) -> Result<Profile> {
    let points = grid.points();
    let bmax = velocity_bounds(grid, limits);
    let mut amax: Vec<f64> = acceleration_bounds(grid, limits)
        .into_iter()
        .map(|a| a * (1.0 - MARGIN))
        .collect();
    let mut b: Vec<f64> = b_raw
        .iter()
        .zip(&bmax)
        .map(|(&b, &hi)| {
            if b.is_finite() {
                b.clamp(0.0, hi * (1.0 - MARGIN))
            } else {
                0.0
            }
        })
        .collect();
    for &k in &grid.rest {
        b[k] = 0.0;
    }
    for _ in 0..MAX_TIGHTEN {
        for k in 0..points - 1 {
            b[k + 1] = b[k + 1].min(b[k] + 2.0 * grid.intervals[k].ds * amax[k]);
        }
        for k in (0..points - 1).rev() {
            b[k] = b[k].min(b[k + 1] + 2.0 * grid.intervals[k].ds * amax[k]);
        }
        let sd: Vec<f64> = b.iter().map(|b| b.sqrt()).collect();
        let mut t = Vec::with_capacity(points);
        let mut a = Vec::with_capacity(points - 1);
        t.push(0.0);
        let mut failed = false;
        for (k, iv) in grid.intervals.iter().enumerate() {
            let sum = sd[k] + sd[k + 1];
            if sum <= 0.0 {
                return Err(PlannerError::TimingSolverFailed {
                    status: format!("path speed vanishes on grid interval {k}"),
                    iterations: 0,
                });
            }
            let dt = 2.0 * iv.ds / sum;
            let acc = (sd[k + 1] - sd[k]) / dt;
            if !interval_ok(grid, limits, &sd, acc, k) {
                amax[k] *= 1.0 - 1e3 * MARGIN;
                failed = true;
            }
            t.push(t[k] + dt);
            a.push(acc);
        }
        if !failed {
            return Ok(Profile { sd, t, a });
        }
    }
    Err(PlannerError::TimingSolverFailed {
        status: "could not make the solution respect the limits".to_string(),
        iterations: 0,
    })
}
