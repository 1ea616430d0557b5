//! Seeded random configurations for the "always in collision" analysis, and the per-thread
//! scratch buffers of the hot path.

use std::cell::RefCell;

use argus_checker::RobotModel;
use nalgebra::Isometry3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use argus_planner::PlannerError;

use crate::error::Result;

/// Default number of random configurations of the "always in collision" analysis (as in
/// MoveIt's setup assistant).
pub const DEFAULT_SAMPLES: usize = 1000;

/// How pairs that collide in every configuration are found: a pair (of links, or of a link
/// and a static object) is excluded when it intersects in each of `samples` random
/// configurations drawn uniformly within the joint limits from a generator seeded by `seed`.
///
/// Unbounded (continuous) joints are sampled in `[-π, π]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ContactSampling {
    /// Number of random configurations (at least 1).
    pub samples: usize,
    /// Seed of the random generator; equal seeds give equal exclusions.
    pub seed: u64,
}

impl Default for ContactSampling {
    fn default() -> Self {
        Self {
            samples: DEFAULT_SAMPLES,
            seed: 0,
        }
    }
}

impl ContactSampling {
    /// Checks the parameters.
    pub(crate) fn validate(&self) -> Result<()> {
        if self.samples == 0 {
            return Err(PlannerError::InvalidParameter {
                name: "samples",
                value: 0.0,
                reason: "at least one configuration is needed to call a pair always colliding",
            }
            .into());
        }
        Ok(())
    }

    /// Calls `visit(poses)` with the world-from-link poses of each random configuration, in
    /// order, until it returns `false` (nothing left to decide) or the samples run out.
    pub(crate) fn for_each_pose_set(
        &self,
        robot: &RobotModel,
        mut visit: impl FnMut(&[Isometry3<f64>]) -> bool,
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        let ranges: Vec<(f64, f64)> = (0..robot.dof())
            .map(|k| {
                let l = robot.active_joint(k).limits;
                let (lo, hi) = (l.lower, l.upper);
                if lo.is_finite() && hi.is_finite() {
                    (lo, hi)
                } else {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                }
            })
            .collect();
        let mut q = vec![0.0; robot.dof()];
        let mut poses = Vec::new();
        for _ in 0..self.samples {
            for (x, &(lo, hi)) in q.iter_mut().zip(&ranges) {
                *x = if hi > lo {
                    rng.random_range(lo..hi)
                } else {
                    lo
                };
            }
            robot.link_poses(&q, &mut poses);
            if !visit(&poses) {
                return;
            }
        }
    }
}

/// Per-thread buffers of the hot path.
#[derive(Default)]
pub(crate) struct Scratch {
    /// World-from-link poses.
    pub poses: Vec<Isometry3<f64>>,
    /// An interpolated configuration.
    pub q: Vec<f64>,
    /// Parameter intervals of the current level of a motion check.
    pub level: Vec<(f64, f64)>,
    /// Those of the next level.
    pub next: Vec<(f64, f64)>,
    /// Per link, then per checked self pair: the travel bounds of the motion being checked
    /// (metres over the whole motion).
    pub travel: Vec<f64>,
    /// The margins of the interval being certified, in the same layout.
    pub margins: Vec<f64>,
    /// Per joint, a curve's variations over the halves of the interval being certified.
    pub tv: super::sweep::Variations,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// Runs `f` with this thread's scratch buffers (fresh ones if they are already in use, e.g. by
/// a nested check), so repeated checks on one thread do not allocate.
pub(crate) fn with_scratch<R>(f: impl FnOnce(&mut Scratch) -> R) -> R {
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut scratch) => f(&mut scratch),
        Err(_) => f(&mut Scratch::default()),
    })
}
