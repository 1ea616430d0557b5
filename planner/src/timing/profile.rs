//! Turning the solver's `b_k = ṡ²` into a path-speed profile that provably respects the limits.
//!
//! An interior-point solution satisfies its constraints only up to the solver tolerance, so it
//! is made conservative before use. On interval `k` (length `Δs`, `a = (y − x)/(2Δs)` for
//! `x = b_k`, `y = b_{k+1}`) let `F_k` be the set of `(x, y)` that satisfy the interval's rows
//! (see the `socp` module) with every acceleration limit lowered by `MARGIN`:
//! `|q'_j(s_k) a + q''_j x| ≤ A_j`, `|q'_j(s_{k+1}) a + q''_j y| ≤ A_j`. It is an intersection of
//! half-planes, so convex, and it contains the diagonal `(x, x)` for every `x` up to the
//! interval's cap `C_k = min_j A_j / |q''_j|` (at `a = 0` only the `q'' b` term is left; the cap
//! is infinite on straight segments).
//!
//! 1. clamp every `b_k` into `[0, (1 − MARGIN) · bmax_k]`, where `bmax_k` is the velocity bound
//!    `min_j vmax_j² / G_j²` of the adjacent intervals, and below the caps `C` of the adjacent
//!    intervals; set `b_k = 0` at rest points;
//! 2. a forward pass `b_{k+1} ← min(b_{k+1}, hi_k(b_k))`, with `hi_k(x)` the largest `y` such
//!    that `(x, y) ∈ F_k`, then a backward pass `b_k ← min(b_k, lo_k(b_{k+1}))`, with `lo_k(y)`
//!    the largest `x` such that `(x, y) ∈ F_k`. Each is the smallest of at most `4·dof` bounds of
//!    half-planes, in closed form; on a straight segment both are
//!    `b ± 2Δs · min_j A_j / |u_j|`. Both passes only lower `b`. After the backward pass every
//!    `(b_k, b_{k+1}) ∈ F_k`: either `b_k = lo_k(b_{k+1})`, or `b_k` kept its forward value `x`,
//!    with `b_{k+1} ≤ hi_k(x)`; then `(x, b_{k+1})` lies on the segment from `(x, x)` to
//!    `(x, hi_k(x))` (if `b_{k+1} ≥ x`) or from `(b_{k+1}, b_{k+1})` to `(lo_k(b_{k+1}), b_{k+1})`
//!    (if not), whose ends are in `F_k`, which is convex;
//! 3. recompute `ṡ_k = √b_k`, the interval durations `Δt_k = 2Δs_k / (ṡ_k + ṡ_{k+1})` and the
//!    accelerations `a_k = (ṡ_{k+1} − ṡ_k) / Δt_k` consistently, then verify every interval
//!    against the exact limits (`interval_ok`); an interval that fails (by rounding) has its
//!    acceleration bounds tightened further and the passes are repeated, slowing that part of
//!    the path down.
//!
//! **Why the checks cover the continuous trajectory.** On interval `k` the path acceleration
//! `s̈ = a_k` is constant, so `ṡ` is monotone (its extremes are `ṡ_k` and `ṡ_{k+1}`) and
//! `b = ṡ²` is affine in `s`. On every piece `q'` is affine in `s` and `q''` constant (zero on
//! straight segments). Hence `|q̇_j| = |q'_j| ṡ ≤ G_j · max(ṡ_k, ṡ_{k+1})` with
//! `G_j = max(|q'_j(s_k)|, |q'_j(s_{k+1})|)`, and `q̈_j = q'_j a_k + q''_j b` is affine in `s`,
//! so its extremes are `q'_j(s_k) a_k + q''_j ṡ_k²` and `q'_j(s_{k+1}) a_k + q''_j ṡ_{k+1}²`, at
//! the interval's ends. `interval_ok` checks exactly these, so the trajectory is within the
//! limits at every instant, not only at grid points or samples.

use super::closed_form::joint_cap;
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
        for point in [k, k + 1] {
            for (joint, &vmax) in limits.velocity.iter().enumerate() {
                let g = iv.dq_bound(joint);
                if g != 0.0 {
                    bmax[point] = bmax[point].min((vmax / g) * (vmax / g));
                }
            }
        }
    }
    bmax
}

/// Largest admissible `|s̈|` on each straight interval from the acceleration limits (unused on
/// blends).
fn acceleration_bounds(grid: &Grid, limits: &TimingLimits) -> Vec<f64> {
    grid.intervals
        .iter()
        .map(|iv| joint_cap(&iv.dq_start, &limits.acceleration))
        .collect()
}

/// The centripetal cap `min_j amax_j / |q''_j|` of each interval (infinite on straight ones).
fn curvature_caps(grid: &Grid, limits: &TimingLimits) -> Vec<f64> {
    grid.intervals
        .iter()
        .map(|iv| joint_cap(&iv.ddq, &limits.acceleration))
        .collect()
}

/// The smallest `r / c` over the half-planes `c·z ≤ r` with `c > 0` (infinite if none).
fn upper(bounds: impl Iterator<Item = (f64, f64)>) -> f64 {
    bounds
        .filter(|(c, _)| *c > 0.0)
        .map(|(c, r)| r / c)
        .fold(f64::INFINITY, f64::min)
}

/// On blend interval `k`, with every acceleration limit scaled by `factor`: the largest `y`
/// with `(x, y) ∈ F_k` (`forward`), or the largest `x` with `(x, y) ∈ F_k` for `z` = `y`.
fn curved_bound(
    grid: &Grid,
    limits: &TimingLimits,
    k: usize,
    factor: f64,
    z: f64,
    forward: bool,
) -> f64 {
    let iv = &grid.intervals[k];
    let e = 0.5 / iv.ds;
    let rows = (0..limits.acceleration.len()).flat_map(move |j| {
        let amax = limits.acceleration[j] * factor;
        let (g0, g1, h) = (iv.dq_start[j] * e, iv.dq_end[j] * e, iv.ddq[j]);
        // Start row |g0 (y − x) + h x| ≤ A and end row |g1 (y − x) + h y| ≤ A, each as two
        // half-planes in the unknown.
        if forward {
            let x = z;
            [
                (g0, amax - h * x + g0 * x),
                (-g0, amax + h * x - g0 * x),
                (g1 + h, amax + g1 * x),
                (-(g1 + h), amax - g1 * x),
            ]
        } else {
            let y = z;
            [
                (h - g0, amax - g0 * y),
                (g0 - h, amax + g0 * y),
                (-g1, amax - g1 * y - h * y),
                (g1, amax + g1 * y + h * y),
            ]
        }
    });
    upper(rows)
}

/// Does interval `k` of the profile respect every joint limit (see the module docs)?
fn interval_ok(grid: &Grid, limits: &TimingLimits, sd: &[f64], a: f64, k: usize) -> bool {
    let iv = &grid.intervals[k];
    let fastest = sd[k].max(sd[k + 1]);
    let speed_ok =
        (0..limits.velocity.len()).all(|j| iv.dq_bound(j) * fastest <= limits.velocity[j]);
    let (b0, b1) = (sd[k] * sd[k], sd[k + 1] * sd[k + 1]);
    let accel_ok = (0..limits.acceleration.len()).all(|j| {
        let (amax, h) = (limits.acceleration[j], iv.ddq[j]);
        (iv.dq_start[j] * a + h * b0).abs() <= amax && (iv.dq_end[j] * a + h * b1).abs() <= amax
    });
    a.is_finite() && speed_ok && accel_ok
}

/// Builds a limit-respecting profile from the solver's `b` (see the module docs).
pub(crate) fn repair(grid: &Grid, limits: &TimingLimits, b_raw: &[f64]) -> Result<Profile> {
    let points = grid.points();
    let bmax = velocity_bounds(grid, limits);
    let caps = curvature_caps(grid, limits);
    // Straight intervals: the path-acceleration bound; blends: the factor on every amax_j.
    let mut amax: Vec<f64> = acceleration_bounds(grid, limits)
        .into_iter()
        .map(|a| a * (1.0 - MARGIN))
        .collect();
    let mut factor = vec![1.0 - MARGIN; grid.intervals.len()];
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
        for (k, iv) in grid.intervals.iter().enumerate() {
            if iv.curved {
                let cap = caps[k] * factor[k];
                b[k] = b[k].min(cap);
                b[k + 1] = b[k + 1].min(cap);
            }
        }
        for (k, iv) in grid.intervals.iter().enumerate() {
            b[k + 1] = b[k + 1].min(if iv.curved {
                curved_bound(grid, limits, k, factor[k], b[k], true)
            } else {
                b[k] + 2.0 * iv.ds * amax[k]
            });
        }
        for (k, iv) in grid.intervals.iter().enumerate().rev() {
            b[k] = b[k].min(if iv.curved {
                curved_bound(grid, limits, k, factor[k], b[k + 1], false)
            } else {
                b[k + 1] + 2.0 * iv.ds * amax[k]
            });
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
                factor[k] *= 1.0 - 1e3 * MARGIN;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blend::blend_path;
    use crate::timing::path::Grid;
    use crate::timing::socp;
    use crate::{DiscreteMotion, FnValidity, JointSpace};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A blended random walk in 3 joints with every corner rounded, its grid and limits.
    fn setup(seed: u64) -> (Grid, TimingLimits) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut q = vec![0.0; 3];
        let mut path = vec![q.clone()];
        for _ in 0..6 {
            q.iter_mut().for_each(|x| *x += rng.random_range(-1.0..1.0));
            path.push(q.clone());
        }
        let space = JointSpace::uniform(3, -10.0, 10.0).unwrap();
        let free = DiscreteMotion::new(space, FnValidity(|_: &[f64]| true), 0.05).unwrap();
        let blended = blend_path(&path, 0.2, &free).unwrap();
        assert!(blended.blends() >= 3);
        let limits = TimingLimits::new(vec![1.0, 0.7, 1.3], vec![2.0, 3.0, 1.5]).unwrap();
        (Grid::blended(&blended, 12), limits)
    }

    /// The profile passes every interval's check, and lies at or below `b_raw`.
    fn assert_feasible(grid: &Grid, limits: &TimingLimits, b_raw: &[f64], p: &Profile) {
        for k in 0..grid.intervals.len() {
            assert!(interval_ok(grid, limits, &p.sd, p.a[k], k), "interval {k}");
        }
        for (sd, b) in p.sd.iter().zip(b_raw) {
            assert!(sd * sd <= b.max(0.0) * (1.0 + 1e-12), "{} > {b}", sd * sd);
        }
    }

    #[test]
    fn repair_makes_any_profile_feasible_on_blends() {
        for seed in 0..5 {
            let (grid, limits) = setup(seed);
            let mut rng = ChaCha8Rng::seed_from_u64(100 + seed);
            let bmax = velocity_bounds(&grid, &limits);
            let caps = curvature_caps(&grid, &limits);
            // From 1% to 1.5 times the velocity and centripetal caps, anywhere (the repair only
            // lowers b, so a profile that vanishes between rests stays infeasible).
            let b_raw: Vec<f64> = (0..grid.points())
                .map(|k| {
                    let cap = caps[k.min(caps.len() - 1)].min(caps[k.saturating_sub(1)]);
                    rng.random_range(0.01..1.5) * bmax[k].min(cap)
                })
                .collect();
            let p = repair(&grid, &limits, &b_raw).unwrap();
            assert_feasible(&grid, &limits, &b_raw, &p);
        }
    }

    #[test]
    fn repair_of_a_perturbed_solver_answer_stays_feasible_and_close() {
        let (grid, limits) = setup(7);
        let solution = socp::solve(&grid, &limits).unwrap();
        let exact = repair(&grid, &limits, &solution.b).unwrap();
        assert_feasible(&grid, &limits, &solution.b, &exact);
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let b_raw: Vec<f64> = solution
            .b
            .iter()
            .map(|b| b * (1.0 + rng.random_range(-1e-3..1e-3)))
            .collect();
        let p = repair(&grid, &limits, &b_raw).unwrap();
        assert_feasible(&grid, &limits, &b_raw, &p);
        let change = p.duration() / exact.duration() - 1.0;
        assert!(change.abs() < 2e-3, "{change}");
    }
}
