//! Creeping: leaving a rest that the frame set's world refuses, with a move short enough to
//! need only the growth until it is over.
//!
//! The world of a frame set captured at `t` is grown for everything that can move until the
//! robot can have reacted to the next frame set and stopped. A robot at rest where that world
//! refuses it (an obstacle came to a stop within the growth of it) has no valid start, and
//! waiting does not help while the obstacle stays. But a move that starts at the reaction
//! instant `t + latency` and is at rest again by `t + latency + window` only meets what the
//! obstacles can occupy until then: it is certified against the world as it can be `age =
//! latency + window` seconds after `t` ([`MotionValidity::is_motion_valid_by`]), a smaller
//! growth than the whole window's. After it the robot rests, as after any stop; the next
//! frame set plans from there, or creeps on.
//!
//! Each creep heads for a configuration nearer the goal (joint-space distance) that the frame
//! set's world accepts (`is_valid`, with the whole growth), along a straight line certified
//! with the growth for `age`, and covers what a rest-to-rest motion within the limits covers
//! in `window` seconds. A creep never takes the robot away from its goal: a person walking up
//! to a resting robot is waited for, as before, not fled from (fleeing cost
//! `two_people_crossing` 0.13 s). The candidate targets are tried nearest first: at each
//! radius of [`CREEP_RADII`] (joint-space distance), the direction of the goal, then
//! [`CREEP_DIRECTIONS`] − 1 directions drawn from a seeded stream (the same every frame set, so
//! successive creeps keep one heading).

use rand::{RngExt, SeedableRng};

use super::motion::TimedMotion;
use crate::error::Result;
use crate::space::JointSpace;
use crate::timing::TimingLimits;
use crate::validity::{Validity, check_failure};

/// Joint-space distances of the candidate targets, nearest first, radians.
pub const CREEP_RADII: [f64; 4] = [0.05, 0.1, 0.2, 0.4];

/// Candidate directions per radius (the goal's first).
pub const CREEP_DIRECTIONS: usize = 24;

/// Seed of the directions' stream (mixed with the replanner's seed).
const CREEP_STREAM: u64 = 0x6372_6565_7000;

/// Bisection steps that fit the move into its window.
const FIT_STEPS: usize = 40;

/// Where and when a creep may go: from `here` at rest at `t_start`, at rest again by `t_end`,
/// certified against the world as it can be `age` seconds after the frame set's instant.
#[derive(Debug, Clone, Copy)]
pub(super) struct CreepWindow<'a> {
    pub here: &'a [f64],
    pub t_start: f64,
    pub t_end: f64,
    pub age: f64,
}

/// The creep from `w.here` toward a target the world `v` accepts (see the module docs), or
/// `None` when no candidate is certified.
///
/// # Errors
///
/// A check that met an error ([`check_failure`]), invalid limits.
pub(super) fn creep<V: Validity>(
    w: CreepWindow<'_>,
    goal: &[f64],
    space: &JointSpace,
    limits: &TimingLimits,
    seed: u64,
    v: &V,
) -> Result<Option<TimedMotion>> {
    // A window that is empty (or not a number) has no room to move in.
    if w.t_end.partial_cmp(&w.t_start) != Some(std::cmp::Ordering::Greater) {
        return Ok(None);
    }
    let dof = w.here.len();
    let toward_goal: Vec<f64> = goal.iter().zip(w.here).map(|(g, h)| g - h).collect();
    let mut target = vec![0.0; dof];
    for radius in CREEP_RADII {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ CREEP_STREAM);
        for k in 0..CREEP_DIRECTIONS {
            let mut dir = if k == 0 {
                toward_goal.clone()
            } else {
                (0..dof).map(|_| rng.random_range(-1.0..=1.0)).collect()
            };
            let norm = dir.iter().map(|d| d * d).sum::<f64>().sqrt();
            if !(norm > 1e-12 && norm.is_finite()) {
                continue;
            }
            dir.iter_mut().for_each(|d| *d /= norm);
            for ((t, h), d) in target.iter_mut().zip(w.here).zip(&dir) {
                *t = h + radius * d;
            }
            if space.validate(&target).is_err()
                || space.distance(&target, goal) >= space.distance(w.here, goal)
                || !v.is_valid(&target)
            {
                continue;
            }
            let certified = v.is_motion_valid_by(w.here, &target, w.age);
            check_failure(v)?;
            if certified {
                let step = fit(w, &target, limits)?;
                // A window too short to move in leaves the robot where it is.
                return Ok((step.t_end() > w.t_start).then_some(step));
            }
        }
    }
    check_failure(v)?;
    Ok(None)
}

/// The rest-to-rest motion from `w.here` toward `target` along their line, as far as one
/// started at `w.t_start` gets while at rest again by `w.t_end` (all the way if it can).
fn fit(w: CreepWindow<'_>, target: &[f64], limits: &TimingLimits) -> Result<TimedMotion> {
    let along = |f: f64| -> Result<TimedMotion> {
        let to: Vec<f64> = w
            .here
            .iter()
            .zip(target)
            .map(|(h, t)| h + f * (t - h))
            .collect();
        TimedMotion::rest_to_rest(&[w.here.to_vec(), to], limits, w.t_start)
    };
    let whole = along(1.0)?;
    if whole.t_end() <= w.t_end {
        return Ok(whole);
    }
    // The time to cover a fraction of the line grows with it: keep the largest that fits.
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..FIT_STEPS {
        let mid = 0.5 * (lo + hi);
        if along(mid)?.t_end() <= w.t_end {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    along(lo)
}
