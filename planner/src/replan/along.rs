//! [`TimedMotion::along`]: timing a blended path as a whole, so the robot passes blended
//! corners without stopping, for the replanner (closed form, microseconds; the cone program of
//! [`time_optimal`](crate::time_optimal) takes tens of milliseconds).
//!
//! **The profile.** Every piece has a path-speed cap `V` and a path-acceleration limit `A`
//! that hold everywhere on it; it speeds up at `A` from the speed it enters with, coasts at
//! most at `V`, and brakes at `A` into the speed it leaves with (zero at a rest). Lines keep the
//! limits as rest-to-rest segments do (`q̈ = u·s̈`: `V = min_j vmax_j/|u_j|`, `A = min_j
//! amax_j/|u_j|`). On a blend `q̇ = q'(σ)·ṡ` and `q̈ = q'(σ)·s̈ + h·ṡ²`, with `q'` affine in `σ`
//! between the two line directions and `h = d²q/dσ²` constant, so with `G_j = max |q'_j|` over
//! the blend's ends:
//!
//! * velocity: `|q̇_j| ≤ G_j·V ≤ vmax_j` for `V ≤ min_j vmax_j/G_j`;
//! * the turn: `|h_j|·ṡ² ≤ γ·amax_j` for `V² ≤ γ·min_j amax_j/|h_j|` ([`CURVE_SHARE`] = γ);
//! * acceleration: `|q̈_j| ≤ G_j·|s̈| + |h_j|·ṡ² ≤ amax_j` for `A = min_j (amax_j − |h_j|·V²)/G_j`.
//!
//! The junction speeds come from a forward and a backward pass (`v_out² ≤ v_in² + 2AL` both
//! ways, each at most both neighbours' caps), every margin as in
//! [`TimedMotion::rest_to_rest`]. A safe stop brakes at each piece's `A`, at least as hard as
//! the profile anywhere, so its speed stays below the profile's and every bound above holds
//! for it too.
//!
//! **Stops stay within the stopping time.** The reach a cell grows obstacles by assumes every
//! stop ends within a budget (the limits' [`stopping_time`](TimingLimits::stopping_time)). A
//! stop through a blend decelerates at `A_b < A`, so it can take longer than `V/A`; where the
//! bound of [`TimedMotion::stopping_time_within`] exceeds the budget, that piece's cruise speed
//! is lowered (by δ shortens the bound by at least δ/A), or its junctions' speeds when its
//! cruise is already at them, and the profile rebuilt. When the limits'
//! ratios `vmax_j/amax_j` are all equal, a line along which `V/A` equals the budget leaves no
//! room at all without that scaling: passing a corner costs cruise speed, and a blended motion
//! is not always faster than resting at the corners (the replanner takes the sooner of the two).

use std::sync::Arc;

use super::motion::{MARGIN, TimedMotion};
use super::piece::{Geometry, Piece, bang_coast_bang};
use crate::blend::{BlendedPath, PathPiece, blend_path};
use crate::curve::Blend;
use crate::error::{Result, require_positive};
use crate::timing::TimingLimits;
use crate::timing::closed_form::segment_limits;
use crate::validity::{Validity, check_failure};

/// Share γ of each joint's acceleration the turn of a blend may use at cruise speed; the rest
/// is left for a safe stop on it.
pub(super) const CURVE_SHARE: f64 = 0.5;

/// Rounds of lowering speeds to keep every stop within the budget.
const BUDGET_ROUNDS: usize = 12;

/// A blend's speed cap and its braking rate at a speed.
struct BlendLimits {
    /// Per joint, `max |q'_j|` over the blend.
    g: Vec<f64>,
    /// Per joint, `|h_j|`.
    h: Vec<f64>,
    /// The largest constant speed the limits allow.
    cap: f64,
}

impl BlendLimits {
    fn new(blend: &Blend, limits: &TimingLimits) -> Self {
        let dof = blend.dof();
        let (mut t0, mut t1, mut h) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
        blend.tangent(0.0, &mut t0);
        blend.tangent(1.0, &mut t1);
        blend.curvature(&mut h);
        let g: Vec<f64> = t0
            .iter()
            .zip(&t1)
            .map(|(a, b)| a.abs().max(b.abs()))
            .collect();
        let h: Vec<f64> = h.iter().map(|x| x.abs()).collect();
        let mut cap = f64::INFINITY;
        for j in 0..dof {
            if g[j] > 0.0 {
                cap = cap.min(limits.velocity[j] / g[j]);
            }
            if h[j] > 0.0 {
                cap = cap.min((CURVE_SHARE * limits.acceleration[j] / h[j]).sqrt());
            }
        }
        BlendLimits {
            g,
            h,
            cap: cap * (1.0 - MARGIN),
        }
    }

    /// Path deceleration a stop may use on the blend at speeds up to `v` (positive for
    /// `v ≤ cap`).
    fn brake(&self, v: f64, limits: &TimingLimits) -> f64 {
        let mut a = f64::INFINITY;
        for j in 0..self.g.len() {
            if self.g[j] > 0.0 {
                a = a.min((limits.acceleration[j] - self.h[j] * v * v) / self.g[j]);
            }
        }
        a * (1.0 - MARGIN)
    }
}

/// What one path piece needs for timing.
enum Plan<'a> {
    Line {
        from: &'a [f64],
        dir: &'a [f64],
        length: f64,
        v: f64,
        a: f64,
    },
    Blend {
        blend: Arc<Blend>,
        limits: BlendLimits,
    },
}

impl TimedMotion {
    /// The motion along the polyline `path` from rest at `t0` through its corners rounded
    /// within `tolerance` where `validity` certifies the curves ([`blend_path`]), every stop
    /// within `stop_budget` seconds (at least the limits'
    /// [`stopping_time`](TimingLimits::stopping_time) to gain anything) — or resting at every
    /// waypoint ([`TimedMotion::rest_to_rest`]) when that arrives sooner, no corner could be
    /// rounded, or `tolerance` is 0. The replanner and [`PlanSetup`](crate::PlanSetup) time
    /// their paths with it, so `argus plan` shows the motion `argus run` commands.
    ///
    /// # Errors
    ///
    /// As [`TimedMotion::rest_to_rest`] and [`blend_path`];
    /// [`PlannerError::Validity`](crate::PlannerError::Validity) when a check met an error.
    pub fn through_corners<V: Validity + ?Sized>(
        path: &[Vec<f64>],
        tolerance: f64,
        limits: &TimingLimits,
        t0: f64,
        stop_budget: f64,
        validity: &V,
    ) -> Result<Self> {
        let rest = TimedMotion::rest_to_rest(path, limits, t0)?;
        if tolerance <= 0.0 || path.len() < 3 {
            return Ok(rest);
        }
        let blended = blend_path(path, tolerance, validity)?;
        check_failure(validity)?;
        if blended.blends() == 0 {
            return Ok(rest);
        }
        Ok(
            match TimedMotion::along(&blended, limits, t0, stop_budget)? {
                Some(m) if m.t_end() < rest.t_end() => m,
                _ => rest,
            },
        )
    }

    /// The motion along `path` starting at rest at `t0` (see the module docs): through blended
    /// corners without stopping, at rest at the ends and at corners left unblended, within
    /// `limits`, every safe stop ending within `stop_budget` seconds. `None` when the budget
    /// cannot be kept that way (the caller then rests at every corner).
    ///
    /// # Errors
    ///
    /// Limits of the wrong length or invalid, a budget that is not positive and finite.
    pub fn along(
        path: &BlendedPath,
        limits: &TimingLimits,
        t0: f64,
        stop_budget: f64,
    ) -> Result<Option<Self>> {
        limits.validate(path.dof())?;
        require_positive("stop_budget", stop_budget)?;
        let plans: Vec<Plan<'_>> = path
            .pieces()
            .iter()
            .map(|p| match p {
                PathPiece::Line(line) => {
                    let (v, a) = segment_limits(line.direction(), limits);
                    Plan::Line {
                        from: line.start(),
                        dir: line.direction(),
                        length: line.length(),
                        v: v * (1.0 - MARGIN),
                        a: a * (1.0 - MARGIN),
                    }
                }
                PathPiece::Blend(blend) => Plan::Blend {
                    limits: BlendLimits::new(blend, limits),
                    blend: Arc::new(blend.clone()),
                },
            })
            .collect();
        let untraversable = plans.iter().any(|p| match p {
            Plan::Blend { limits: bl, .. } => !(bl.cap > 0.0 && bl.cap.is_finite()),
            Plan::Line { .. } => false,
        });
        if untraversable {
            return Ok(None);
        }
        let n = plans.len();
        // Extra caps on each piece's cruise speed and on each junction's speed, lowered until
        // every stop keeps the budget.
        let mut peak_cap = vec![f64::INFINITY; n];
        let mut junction_cap = vec![f64::INFINITY; n + 1];
        let limit = stop_budget * (1.0 - 1e-9);
        for _ in 0..BUDGET_ROUNDS {
            let (motion, origin) = build(path, &plans, &peak_cap, &junction_cap, limits, t0);
            let mut kept = true;
            for (k, &i) in origin.iter().enumerate() {
                let bound = motion.stop_bound(k);
                if bound <= limit {
                    continue;
                }
                kept = false;
                // Lowering the piece's peak by δ shortens the bound by at least δ/A.
                let piece = &motion.pieces[k];
                let ends = piece.v0.max(motion.pieces.get(k + 1).map_or(0.0, |p| p.v0));
                let lower = piece.peak_speed() - (bound - limit) * piece.brake;
                if lower > ends {
                    peak_cap[i] = lower;
                } else {
                    // Its ends are too fast: slow the junctions it starts and ends at.
                    peak_cap[i] = ends;
                    for j in [i, i + 1] {
                        junction_cap[j] = 0.8 * junction_cap[j].min(ends);
                    }
                }
            }
            if kept {
                return Ok(Some(motion));
            }
        }
        Ok(None)
    }
}

/// The profile with each piece's cruise speed at most `peak_cap` and each junction's speed at
/// most `junction_cap` besides the limits, and the path piece each of its pieces comes from
/// (pieces of zero length are left out).
fn build(
    path: &BlendedPath,
    plans: &[Plan<'_>],
    peak_cap: &[f64],
    junction_cap: &[f64],
    limits: &TimingLimits,
    t0: f64,
) -> (TimedMotion, Vec<usize>) {
    let n = plans.len();
    // Per piece: length, speed cap and path acceleration (a blend's at its cap).
    let caps: Vec<(f64, f64, f64)> = plans
        .iter()
        .zip(peak_cap)
        .map(|(plan, extra)| match plan {
            Plan::Line { length, v, a, .. } => (*length, v.min(*extra), *a),
            Plan::Blend { blend, limits: bl } => {
                let v = bl.cap.min(*extra);
                (blend.length(), v, bl.brake(v, limits))
            }
        })
        .collect();
    // Junction speeds: 0 at rests, at most both neighbours' caps, then both passes.
    let mut speed = vec![0.0; n + 1];
    for j in 1..n {
        if !path.rests_at(j) {
            speed[j] = caps[j - 1].1.min(caps[j].1).min(junction_cap[j]);
        }
    }
    for (k, &(length, _, a)) in caps.iter().enumerate() {
        speed[k + 1] = speed[k + 1].min((speed[k].powi(2) + 2.0 * a * length).sqrt());
    }
    for (k, &(length, _, a)) in caps.iter().enumerate().rev() {
        speed[k] = speed[k].min((speed[k + 1].powi(2) + 2.0 * a * length).sqrt());
    }
    let mut motion = TimedMotion::stationary(path.start(), t0);
    let mut origin = Vec::with_capacity(n);
    for (k, plan) in plans.iter().enumerate() {
        let (length, cap, a) = caps[k];
        if length <= 0.0 {
            continue;
        }
        let geometry = match plan {
            Plan::Line { from, dir, .. } => Geometry::Line {
                from: from.to_vec(),
                dir: dir.to_vec(),
            },
            Plan::Blend { blend, .. } => Geometry::Curve {
                blend: Arc::clone(blend),
                s0: 0.0,
            },
        };
        motion.pieces.push(Piece {
            t0: motion.t_end(),
            geometry,
            length,
            v0: speed[k],
            brake: a,
            phases: bang_coast_bang(speed[k], speed[k + 1], cap, a, length),
        });
        origin.push(k);
    }
    (motion, origin)
}

#[cfg(test)]
#[path = "along_tests.rs"]
mod tests;
