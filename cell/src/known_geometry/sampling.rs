//! Seeded random configurations for the "always in collision" analysis, and the per-thread
//! scratch buffers of the hot path.

use std::cell::RefCell;

use argus_checker::RobotModel;
use nalgebra::Isometry3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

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

    /// The candidates that `hits` in every random configuration, in their order. A candidate
    /// that is `constant` (its answer does not depend on the configuration: its links are
    /// fixed) is asked once; the others are asked over the samples in parallel chunks, each
    /// chunk stopping when none is left. The answer is the same set whatever the chunks.
    pub(crate) fn always_hit<T: Copy + PartialEq + Send + Sync>(
        &self,
        robot: &RobotModel,
        candidates: &[T],
        constant: impl Fn(&T) -> bool,
        hits: impl Fn(&[Isometry3<f64>], &T) -> bool + Sync,
    ) -> Vec<T> {
        if candidates.is_empty() || self.samples == 0 {
            return Vec::new();
        }
        let samples = self.configurations(robot);
        let dof = robot.dof();
        let mut poses = Vec::new();
        robot.link_poses(&samples[..dof], &mut poses);
        let (fixed, moving): (Vec<T>, Vec<T>) = candidates.iter().partition(|c| constant(c));
        let fixed_hit: Vec<T> = fixed.into_iter().filter(|c| hits(&poses, c)).collect();
        let moving_hit: Vec<T> = if moving.is_empty() || dof == 0 {
            // Without joints every sample is the first.
            moving.into_iter().filter(|c| hits(&poses, c)).collect()
        } else {
            // At least one chunk: there are samples and joints.
            let chunk = self.samples.div_ceil(rayon::current_num_threads().max(1)) * dof;
            let per_chunk: Vec<Vec<T>> = samples
                .par_chunks(chunk)
                .map(|qs| {
                    let mut left = moving.clone();
                    let mut poses = Vec::new();
                    for q in qs.chunks_exact(dof) {
                        robot.link_poses(q, &mut poses);
                        left.retain(|c| hits(&poses, c));
                        if left.is_empty() {
                            break;
                        }
                    }
                    left
                })
                .collect();
            moving
                .into_iter()
                .filter(|c| per_chunk.iter().all(|p| p.contains(c)))
                .collect()
        };
        candidates
            .iter()
            .copied()
            .filter(|c| fixed_hit.contains(c) || moving_hit.contains(c))
            .collect()
    }

    /// The random configurations, one after another (`samples × dof` values): each joint
    /// uniform within its limits, in order, from the seeded generator.
    fn configurations(&self, robot: &RobotModel) -> Vec<f64> {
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
        let mut out = Vec::with_capacity(self.samples * robot.dof());
        for _ in 0..self.samples {
            for &(lo, hi) in &ranges {
                out.push(if hi > lo {
                    rng.random_range(lo..hi)
                } else {
                    lo
                });
            }
        }
        out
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

#[cfg(test)]
mod tests {
    use std::path::Path;

    use argus_checker::robot::LoadOptions;

    use super::*;

    const ARM: &str = r#"<robot name="arm">
      <link name="base"/><link name="a"/><link name="b"/>
      <joint name="j0" type="revolute"><parent link="base"/><child link="a"/>
        <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
        <limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
        <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
        <limit lower="-2.5" upper="2.5" velocity="1" effort="1"/></joint>
    </robot>"#;

    #[test]
    fn always_hit_is_the_plain_loop_over_every_sample() {
        let robot = RobotModel::from_urdf_str(ARM, Path::new("."), &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{e}"));
        // Candidate (link, h): "hits" when the link's origin is above h cm, or (h < 0) when
        // it is below -h cm. Base: constant; `a`: constant too (its origin is on the axis);
        // `b`: moves.
        let hits = |poses: &[Isometry3<f64>], &(l, h): &(usize, i32)| {
            let z = poses[l].translation.z * 100.0;
            if h >= 0 {
                z > f64::from(h)
            } else {
                z < f64::from(-h)
            }
        };
        let candidates: Vec<(usize, i32)> = (0..3)
            .flat_map(|l| [-95, -60, -10, 0, 10, 20, 40, 49, 60, 95].map(|h| (l, h)))
            .collect();
        for (samples, seed) in [(1, 0), (7, 1), (1000, 2), (1001, 3)] {
            let sampling = ContactSampling { samples, seed };
            let configs = sampling.configurations(&robot);
            let mut want = candidates.clone();
            let mut poses = Vec::new();
            for q in configs.chunks_exact(robot.dof()) {
                robot.link_poses(q, &mut poses);
                want.retain(|c| hits(&poses, c));
            }
            let got = sampling.always_hit(&robot, &candidates, |c| c.0 < 2, hits);
            assert_eq!(got, want, "{samples} samples");
            // Without the constant shortcut too.
            assert_eq!(
                sampling.always_hit(&robot, &candidates, |_| false, hits),
                want
            );
            if samples >= 1000 {
                // Some of each kind are kept and some dropped: the test can fail.
                assert!(want.iter().any(|c| c.0 == 2) && want.iter().any(|c| c.0 < 2));
                assert!(want.len() < candidates.len() / 2, "{want:?}");
            }
        }
    }
}
