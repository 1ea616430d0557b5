//! The time-optimal path-tracking problem as a second-order-cone program (Verscheure, Demeulenaere,
//! Swevers, De Schutter, Diehl: "Time-optimal path tracking for robots: a convex optimization
//! approach", IEEE TAC 2009), solved with Clarabel.
//!
//! With `b(s) = ṡ²` and `a(s) = s̈` (so `b' = 2a`), joint velocity and acceleration along the
//! path are `q̇ = q'(s) ṡ` and `q̈ = q'(s) a + q''(s) b`. On the grid `s_0 < … < s_K` the
//! variables are `b_k ≥ 0` at grid points and `a_k` on intervals (constant `s̈` per interval,
//! hence `b` affine in `s` there). On every piece `q'` is affine in `s` and `q''` constant
//! (zero on straight segments, see the `path` module), so the rows below hold on the whole
//! interval, not only at grid points:
//!
//! * dynamics: `b_{k+1} − b_k = 2 a_k Δs_k`;
//! * velocity: `G_j² b ≤ vmax_j²` at both ends of every interval, with
//!   `G_j = max(|q'_j(s_k)|, |q'_j(s_{k+1})|) ≥ |q'_j|` on the interval; `ṡ` is monotone there,
//!   so its largest value is at an end;
//! * acceleration: `|q'_j(s_k) a_k + q''_j b_k| ≤ amax_j` and
//!   `|q'_j(s_{k+1}) a_k + q''_j b_{k+1}| ≤ amax_j`: `q̈_j` is affine in `s` on the interval
//!   (`q'` and `b` are, `a_k` and `q''` constant), so its extremes are at the ends. On a
//!   straight segment both rows are `|u_j a_k| ≤ amax_j`, written once;
//! * centripetal cap on blends: `|q''_j| b ≤ amax_j` at both ends (what the joints would need at
//!   `s̈ = 0`; the `profile` module's repair relies on it);
//! * rest: `b = 0` at the path ends and at every corner that is not blended;
//! * time: `T = Σ 2Δs_k / (√b_k + √b_{k+1})`, made convex with `c_k ≤ √b_k`
//!   (`‖(2c_k, b_k − 1)‖ ≤ b_k + 1`) and `d_k ≥ 1/(c_k + c_{k+1})`
//!   (`‖(2, c_k + c_{k+1} − d_k)‖ ≤ c_k + c_{k+1} + d_k`), minimising `Σ 2Δs_k d_k`.
//!
//! Clarabel's form is `min ½xᵀPx + qᵀx` subject to `Ax + s = b`, `s ∈ K`.
//!
//! Pieces of very different length and limits would make the cones badly scaled (the cone
//! `c² ≤ b` has a unit offset), so the program is posed in per-piece units: with `V`, `A` the
//! piece's path-speed and path-acceleration limits, `L` the length of its stage (the stretch
//! between two rests it lies on: on a polyline, its segment) and `C = min_j amax_j / |q''_j|`
//! its centripetal cap (infinite on lines), `β = min(V², A L, C)` (the largest reachable
//! `ṡ²`), the solver's variables are `b̃ = b / β`, `ã = a / A`, `c̃ = c / √β` and `d̃ = √β d`,
//! every row is divided by its bound, and the objective is normalised to order one.

use super::closed_form::joint_cap;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use super::limits::TimingLimits;
use super::path::Grid;
use crate::error::{PlannerError, Result};

/// What the solver returned: `b_k = ṡ²` at every grid point, plus statistics.
#[derive(Debug, Clone)]
pub(crate) struct SocpSolution {
    /// `ṡ²` at each grid point, straight from the solver (may violate bounds by its tolerance).
    pub b: Vec<f64>,
    /// Wall-clock solve time reported by Clarabel, seconds.
    pub solve_time_s: f64,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Whether the solver stopped at its reduced accuracy (`AlmostSolved`).
    pub reduced_accuracy: bool,
}

/// Constraint rows in triplet form, appended block by block in cone order.
#[derive(Default)]
struct Rows {
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<f64>,
    rhs: Vec<f64>,
}

impl Rows {
    /// Appends the row `Σ coef·x[col] + s = rhs`.
    fn push(&mut self, entries: &[(usize, f64)], rhs: f64) {
        let row = self.rhs.len();
        for &(col, coef) in entries {
            if coef != 0.0 {
                self.i.push(row);
                self.j.push(col);
                self.v.push(coef);
            }
        }
        self.rhs.push(rhs);
    }

    fn len(&self) -> usize {
        self.rhs.len()
    }
}

/// Per-piece scales `(β, A)` of `grid` under `limits` (see the module docs).
fn piece_scales(grid: &Grid, limits: &TimingLimits) -> Vec<(f64, f64)> {
    let pieces = grid.intervals.last().map_or(0, |iv| iv.piece + 1);
    let mut at_rest = vec![false; grid.points()];
    for &k in &grid.rest {
        at_rest[k] = true;
    }
    // Stage lengths, and the stage of each piece.
    let mut stages: Vec<f64> = Vec::new();
    // (V, A, C, stage) per piece, accumulated over its intervals.
    let mut acc = vec![(f64::INFINITY, f64::INFINITY, f64::INFINITY, 0); pieces];
    for (k, iv) in grid.intervals.iter().enumerate() {
        if k == 0 || at_rest[k] {
            stages.push(0.0);
        }
        let bound = |max: &[f64]| {
            (0..max.len())
                .map(|j| (iv.dq_bound(j), max[j]))
                .filter(|(g, _)| *g != 0.0)
                .map(|(g, m)| m / g)
                .fold(f64::INFINITY, f64::min)
        };
        let cap = joint_cap(&iv.ddq, &limits.acceleration);
        let e = &mut acc[iv.piece];
        e.0 = e.0.min(bound(&limits.velocity));
        e.1 = e.1.min(bound(&limits.acceleration));
        e.2 = e.2.min(cap);
        e.3 = stages.len() - 1;
        if let Some(length) = stages.last_mut() {
            *length += iv.ds;
        }
    }
    acc.into_iter()
        .map(|(v, a, c, stage)| ((v * v).min(a * stages[stage]).min(c), a))
        .collect()
}

/// Builds and solves the SOCP on `grid` under `limits`.
pub(crate) fn solve(grid: &Grid, limits: &TimingLimits) -> Result<SocpSolution> {
    let kk = grid.intervals.len();
    let points = grid.points();
    let scales = piece_scales(grid, limits);
    // Scale of b at each grid point: that of the interval it starts (the last point: ends).
    let beta: Vec<f64> = (0..points)
        .map(|k| scales[grid.intervals[k.min(kk - 1)].piece].0)
        .collect();
    if let Some(bad) = scales
        .iter()
        .find(|(b, a)| !(b.is_finite() && *b > 0.0 && a.is_finite()))
    {
        return Err(PlannerError::TimingSolverFailed {
            status: format!("degenerate piece scale {bad:?}"),
            iterations: 0,
        });
    }
    // Variable layout (scaled): b̃ (K+1) | ã (K) | c̃ (K+1) | d̃ (K).
    let b = |k: usize| k;
    let a = |k: usize| points + k;
    let c = |k: usize| points + kk + k;
    let d = |k: usize| 2 * points + kk + k;
    let n = 2 * points + 2 * kk;

    let mut rows = Rows::default();
    let mut cones = Vec::new();

    // Zero cone: dynamics b_{k+1} − b_k − 2Δs a_k = 0 (divided by β), and rest conditions.
    for (k, iv) in grid.intervals.iter().enumerate() {
        let (beta_iv, acc) = scales[iv.piece];
        rows.push(
            &[
                (b(k + 1), beta[k + 1] / beta_iv),
                (b(k), -beta[k] / beta_iv),
                (a(k), -2.0 * iv.ds * acc / beta_iv),
            ],
            0.0,
        );
    }
    // At rest points b = c = 0 is known; leaving those points out of the `b ≥ 0` rows and the
    // cones keeps the solution away from cone apexes, where interior-point methods stall.
    let mut at_rest = vec![false; points];
    for &k in &grid.rest {
        at_rest[k] = true;
        rows.push(&[(b(k), 1.0)], 0.0);
        rows.push(&[(c(k), 1.0)], 0.0);
    }
    cones.push(SupportedConeT::ZeroConeT(rows.len()));

    // Nonnegative cone: b ≥ 0, velocity and acceleration bounds (each divided by its bound).
    let start = rows.len();
    for k in (0..points).filter(|&k| !at_rest[k]) {
        rows.push(&[(b(k), -1.0)], 0.0);
    }
    for (k, iv) in grid.intervals.iter().enumerate() {
        let acc = scales[iv.piece].1;
        for (joint, &vmax) in limits.velocity.iter().enumerate() {
            let g = iv.dq_bound(joint) / vmax;
            if g != 0.0 {
                for point in [k, k + 1] {
                    rows.push(&[(b(point), g * g * beta[point])], 1.0);
                }
            }
        }
        for (joint, &amax) in limits.acceleration.iter().enumerate() {
            let (dq0, dq1) = (iv.dq_start[joint] / amax, iv.dq_end[joint] / amax);
            if !iv.curved {
                if dq0 == 0.0 {
                    continue;
                }
                for sign in [1.0, -1.0] {
                    rows.push(&[(a(k), sign * dq0 * acc)], 1.0);
                }
                continue;
            }
            let h = iv.ddq[joint] / amax;
            for (point, dq) in [(k, dq0), (k + 1, dq1)] {
                if dq == 0.0 && h == 0.0 {
                    continue;
                }
                for sign in [1.0, -1.0] {
                    rows.push(
                        &[(a(k), sign * dq * acc), (b(point), sign * h * beta[point])],
                        1.0,
                    );
                }
                if h != 0.0 {
                    rows.push(&[(b(point), h.abs() * beta[point])], 1.0);
                }
            }
        }
    }
    cones.push(SupportedConeT::NonnegativeConeT(rows.len() - start));

    // Second-order cones: c̃_k² ≤ b̃_k, then d̃_k (r_k c̃_k + r_{k+1} c̃_{k+1}) ≥ 1 with
    // r = √(β_point / β_interval), i.e. d_k (c_k + c_{k+1}) ≥ 1 in unscaled units.
    for k in (0..points).filter(|&k| !at_rest[k]) {
        rows.push(&[(b(k), -1.0)], 1.0);
        rows.push(&[(c(k), -2.0)], 0.0);
        rows.push(&[(b(k), -1.0)], -1.0);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    let mut q = vec![0.0; n];
    for (k, iv) in grid.intervals.iter().enumerate() {
        let beta_iv = scales[iv.piece].0;
        let r = |k: usize| {
            if at_rest[k] {
                0.0
            } else {
                (beta[k] / beta_iv).sqrt()
            }
        };
        let (r0, r1) = (r(k), r(k + 1));
        rows.push(&[(c(k), -r0), (c(k + 1), -r1), (d(k), -1.0)], 0.0);
        rows.push(&[], 2.0);
        rows.push(&[(c(k), -r0), (c(k + 1), -r1), (d(k), 1.0)], 0.0);
        cones.push(SupportedConeT::SecondOrderConeT(3));
        // Time of interval k is 2Δs d_k = (2Δs / √β) d̃_k.
        q[d(k)] = 2.0 * iv.ds / beta_iv.sqrt();
    }
    let total: f64 = q.iter().sum();
    q.iter_mut().for_each(|w| *w /= total);

    let m = rows.len();
    let Rows { i, j, v, rhs } = rows;
    let a_mat = CscMatrix::new_from_triplets(m, n, i, j, v);
    let p_mat = CscMatrix::zeros((n, n));
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut solver =
        DefaultSolver::new(&p_mat, &q, &a_mat, &rhs, &cones, settings).map_err(|err| {
            PlannerError::TimingSolverFailed {
                status: err.to_string(),
                iterations: 0,
            }
        })?;
    solver.solve();
    let solution = &solver.solution;
    match solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(SocpSolution {
            reduced_accuracy: solution.status == SolverStatus::AlmostSolved,
            b: solution.x[..points]
                .iter()
                .zip(&beta)
                .map(|(b, beta)| b * beta)
                .collect(),
            solve_time_s: solution.solve_time,
            iterations: solution.iterations,
        }),
        status => Err(PlannerError::TimingSolverFailed {
            status: format!("{status:?}"),
            iterations: solution.iterations,
        }),
    }
}
