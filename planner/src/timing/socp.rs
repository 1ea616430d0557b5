//! The time-optimal path-tracking problem as a second-order-cone program (Verscheure, Demeulenaere,
//! Swevers, De Schutter, Diehl: "Time-optimal path tracking for robots: a convex optimization
//! approach", IEEE TAC 2009), solved with Clarabel.
//!
//! With `b(s) = ṡ²` and `a(s) = s̈` (so `b' = 2a`), joint velocity and acceleration along the
//! path are `q̇ = q'(s) ṡ` and `q̈ = q'(s) a + q''(s) b`. On the grid `s_0 < … < s_K` the
//! variables are `b_k ≥ 0` at grid points and `a_k` on intervals (constant `s̈` per interval,
//! hence `b` linear in `s` there):
//!
//! * dynamics: `b_{k+1} − b_k = 2 a_k Δs_k`;
//! * velocity: `q'_j(s)² b ≤ vmax_j²` at both ends of every interval;
//! * acceleration: `|q'_j(m_k) a_k + q''_j(m_k) (b_k + b_{k+1})/2| ≤ amax_j` at the midpoint;
//! * rest: `b = 0` at the path ends and at every corner;
//! * time: `T = Σ 2Δs_k / (√b_k + √b_{k+1})`, made convex with `c_k ≤ √b_k`
//!   (`‖(2c_k, b_k − 1)‖ ≤ b_k + 1`) and `d_k ≥ 1/(c_k + c_{k+1})`
//!   (`‖(2, c_k + c_{k+1} − d_k)‖ ≤ c_k + c_{k+1} + d_k`), minimising `Σ 2Δs_k d_k`.
//!
//! Clarabel's form is `min ½xᵀPx + qᵀx` subject to `Ax + s = b`, `s ∈ K`.
//!
//! Segments of very different length and limits would make the cones badly scaled (the cone
//! `c² ≤ b` has a unit offset), so the program is posed in per-segment units: with `V`, `A`
//! the segment's path-speed and path-acceleration limits and `L` its length,
//! `β = min(V², A L)` (the largest reachable `ṡ²`), the solver's variables are `b̃ = b / β`,
//! `ã = a / A`, `c̃ = c / √β` and `d̃ = √β d`, every row is divided by its bound, and the
//! objective is normalised to order one.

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

/// Per-segment scales `(β, A)` of `grid` under `limits` (see the module docs).
fn segment_scales(grid: &Grid, limits: &TimingLimits) -> Vec<(f64, f64)> {
    let segments = grid.intervals.last().map_or(0, |iv| iv.segment + 1);
    // (V, A, L) per segment, accumulated over its intervals.
    let mut acc = vec![(f64::INFINITY, f64::INFINITY, 0.0); segments];
    for iv in &grid.intervals {
        let bound = |max: &[f64]| {
            iv.dq_mid
                .iter()
                .zip(max)
                .filter(|(g, _)| **g != 0.0)
                .map(|(g, m)| m / g.abs())
                .fold(f64::INFINITY, f64::min)
        };
        let e = &mut acc[iv.segment];
        e.0 = e.0.min(bound(&limits.velocity));
        e.1 = e.1.min(bound(&limits.acceleration));
        e.2 += iv.ds;
    }
    acc.into_iter()
        .map(|(v, a, l)| ((v * v).min(a * l), a))
        .collect()
}

/// Builds and solves the SOCP on `grid` under `limits`.
pub(crate) fn solve(grid: &Grid, limits: &TimingLimits) -> Result<SocpSolution> {
    let kk = grid.intervals.len();
    let points = grid.points();
    let scales = segment_scales(grid, limits);
    // Scale of b at each grid point: that of the interval it starts (the last point: ends).
    let beta: Vec<f64> = (0..points)
        .map(|k| scales[grid.intervals[k.min(kk - 1)].segment].0)
        .collect();
    if let Some(bad) = scales
        .iter()
        .find(|(b, a)| !(b.is_finite() && *b > 0.0 && a.is_finite()))
    {
        return Err(PlannerError::TimingSolverFailed {
            status: format!("degenerate segment scale {bad:?}"),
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
        let (beta_iv, acc) = scales[iv.segment];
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
        let acc = scales[iv.segment].1;
        for (joint, &vmax) in limits.velocity.iter().enumerate() {
            for (point, dq) in [(k, &iv.dq_start), (k + 1, &iv.dq_end)] {
                let g = dq[joint] / vmax;
                if g != 0.0 {
                    rows.push(&[(b(point), g * g * beta[point])], 1.0);
                }
            }
        }
        for (joint, &amax) in limits.acceleration.iter().enumerate() {
            let (dq, ddq) = (iv.dq_mid[joint] / amax, 0.5 * iv.ddq_mid[joint] / amax);
            if dq == 0.0 && ddq == 0.0 {
                continue;
            }
            for sign in [1.0, -1.0] {
                rows.push(
                    &[
                        (a(k), sign * dq * acc),
                        (b(k), sign * ddq * beta[k]),
                        (b(k + 1), sign * ddq * beta[k + 1]),
                    ],
                    1.0,
                );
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
        let beta_iv = scales[iv.segment].0;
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
