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

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use super::limits::JointLimits;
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

/// Builds and solves the SOCP on `grid` under `limits`.
pub(crate) fn solve(grid: &Grid, limits: &JointLimits) -> Result<SocpSolution> {
    let kk = grid.intervals.len();
    let points = grid.points();
    // Variable layout: b (K+1) | a (K) | c (K+1) | d (K).
    let b = |k: usize| k;
    let a = |k: usize| points + k;
    let c = |k: usize| points + kk + k;
    let d = |k: usize| 2 * points + kk + k;
    let n = 2 * points + 2 * kk;

    let mut rows = Rows::default();
    let mut cones = Vec::new();

    // Zero cone: dynamics and rest conditions.
    for (k, iv) in grid.intervals.iter().enumerate() {
        rows.push(&[(b(k + 1), 1.0), (b(k), -1.0), (a(k), -2.0 * iv.ds)], 0.0);
    }
    for &k in &grid.rest {
        rows.push(&[(b(k), 1.0)], 0.0);
    }
    cones.push(SupportedConeT::ZeroConeT(rows.len()));

    // Nonnegative cone: b ≥ 0, velocity and acceleration bounds.
    let start = rows.len();
    for k in 0..points {
        rows.push(&[(b(k), -1.0)], 0.0);
    }
    for (k, iv) in grid.intervals.iter().enumerate() {
        for (joint, &vmax) in limits.velocity.iter().enumerate() {
            for (point, dq) in [(k, &iv.dq_start), (k + 1, &iv.dq_end)] {
                let g = dq[joint] * dq[joint];
                if g > 0.0 {
                    rows.push(&[(b(point), g)], vmax * vmax);
                }
            }
        }
        for (joint, &amax) in limits.acceleration.iter().enumerate() {
            let (dq, ddq) = (iv.dq_mid[joint], 0.5 * iv.ddq_mid[joint]);
            if dq == 0.0 && ddq == 0.0 {
                continue;
            }
            for sign in [1.0, -1.0] {
                rows.push(
                    &[
                        (a(k), sign * dq),
                        (b(k), sign * ddq),
                        (b(k + 1), sign * ddq),
                    ],
                    amax,
                );
            }
        }
    }
    cones.push(SupportedConeT::NonnegativeConeT(rows.len() - start));

    // Second-order cones: c_k² ≤ b_k, then d_k (c_k + c_{k+1}) ≥ 1.
    for k in 0..points {
        rows.push(&[(b(k), -1.0)], 1.0);
        rows.push(&[(c(k), -2.0)], 0.0);
        rows.push(&[(b(k), -1.0)], -1.0);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    for k in 0..kk {
        rows.push(&[(c(k), -1.0), (c(k + 1), -1.0), (d(k), -1.0)], 0.0);
        rows.push(&[], 2.0);
        rows.push(&[(c(k), -1.0), (c(k + 1), -1.0), (d(k), 1.0)], 0.0);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }

    let m = rows.len();
    let Rows { i, j, v, rhs } = rows;
    let a_mat = CscMatrix::new_from_triplets(m, n, i, j, v);
    let p_mat = CscMatrix::zeros((n, n));
    let mut q = vec![0.0; n];
    for (k, iv) in grid.intervals.iter().enumerate() {
        q[d(k)] = 2.0 * iv.ds;
    }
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
            b: solution.x[..points].to_vec(),
            solve_time_s: solution.solve_time,
            iterations: solution.iterations,
        }),
        status => Err(PlannerError::TimingSolverFailed {
            status: format!("{status:?}"),
            iterations: solution.iterations,
        }),
    }
}
