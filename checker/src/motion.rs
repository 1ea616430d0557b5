//! Conservative motion checks in image space.
//!
//! Along the straight joint-space segment from `a` to `b`, samples are spaced so that no point
//! of the robot's geometry moves more than `s = motion_step_px` pixels between neighbouring
//! samples in any camera, using `d = Σ_k |Δq_k| r_k` ([`RobotModel::motion_bounds`]) and
//! the image-speed bound `max(fx, fy) · √(1 + x̄² + ȳ²) / z_min` of the grown workspace box in
//! that camera (x̄, ȳ bound the box corners' normalised coordinates, so they hold wherever the
//! robot may be). Every configuration on the segment lies within half a step of some sample, so
//! it moves at most s/2 pixels from that sample's image in every camera at once; each sample's
//! image is therefore grown by s/2 (on top of the robot margin) and checked with the ordinary
//! predicate, which is monotone in the images. Likewise each sample must stay inside the box
//! shrunk by the half-step 3-D bound. A camera for which no image-speed bound exists (part of
//! the grown box at or behind its near plane) is counted as seeing an obstacle at every
//! sample: it cannot make a motion free, only the others can.
//!
//! [`RobotModel::motion_bounds`]: crate::robot::RobotModel::motion_bounds

use crate::checker::{Checker, QueryScratch};
use crate::scene::Scene;
use crate::{CheckerError, Result};

/// The answer of a motion check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionCheck {
    /// No configuration on the segment is in collision.
    pub free: bool,
    /// Parameter in [0, 1] of a colliding sample found (not necessarily the first).
    pub invalid_at: Option<f64>,
    /// Samples evaluated.
    pub samples_checked: usize,
    /// Samples the segment needs (segments + 1).
    pub samples: usize,
}

impl Checker {
    /// Number of segments the motion `a → b` is cut into, and the 3-D half-step bound (m).
    pub fn motion_resolution(&self, a: &[f64], b: &[f64]) -> (usize, f64) {
        let d: f64 = a
            .iter()
            .zip(b)
            .zip(&self.motion_bounds)
            .map(|((x, y), r)| (x - y).abs() * r)
            .sum();
        let factor = self
            .cameras
            .iter()
            .zip(&self.views)
            .filter(|(_, v)| v.all_in_front)
            .map(|(c, v)| {
                let k = c.intrinsics();
                k.fx.max(k.fy) * (1.0 + v.max_abs_x.powi(2) + v.max_abs_y.powi(2)).sqrt() / v.z_min
            })
            .fold(0.0, f64::max);
        let n_img = (d * factor / self.config.motion_step_px).ceil();
        // Keep the 3-D half step within half the workspace tolerance (or 1 mm when it is 0).
        let n_box = (d / self.workspace.tolerance.max(0.002)).ceil();
        let n = n_img.max(n_box).max(1.0);
        let n = if n.is_finite() && n < 1e7 {
            n as usize
        } else {
            10_000_000
        };
        (n, d / (2.0 * n as f64))
    }

    /// Checks the straight joint-space motion from `a` to `b` against `scene`: end points
    /// first, then by bisection (OMPL's discrete motion validator order), stopping at the first
    /// colliding sample. A motion reported free has no colliding configuration on it.
    pub fn check_motion(
        &self,
        scene: &Scene,
        a: &[f64],
        b: &[f64],
        scratch: &mut QueryScratch,
    ) -> Result<MotionCheck> {
        self.robot.validate_config(a)?;
        self.robot.validate_config(b)?;
        if a.len() != b.len() {
            return Err(CheckerError::DofMismatch {
                input: b.len(),
                required: a.len(),
            });
        }
        let (n, delta) = self.motion_resolution(a, b);
        let half = 0.5 + self.config.robot_margin_px as f64 + 0.5 * self.config.motion_step_px;
        for (f, v) in scratch.forced.iter_mut().zip(&self.views) {
            *f = !v.all_in_front;
        }
        let mut checked = 0;
        let mut sample = |i: usize, scratch: &mut QueryScratch| -> bool {
            let t = i as f64 / n as f64;
            for ((q, x), y) in scratch.q.iter_mut().zip(a).zip(b) {
                *q = x + t * (y - x);
            }
            let q = std::mem::take(&mut scratch.q);
            self.robot.link_poses(&q, &mut scratch.poses);
            scratch.q = q;
            checked += 1;
            self.free_at_poses(scene, half, -delta, scratch)
        };
        let result = |free: bool, at: Option<usize>, checked: usize| MotionCheck {
            free,
            invalid_at: at.map(|i| i as f64 / n as f64),
            samples_checked: checked,
            samples: n + 1,
        };
        for i in [0, n] {
            if !sample(i, scratch) {
                return Ok(result(false, Some(i), checked));
            }
        }
        let mut step = n.next_power_of_two();
        while step > 1 {
            let h = step / 2;
            let mut i = h;
            while i < n {
                if !sample(i, scratch) {
                    return Ok(result(false, Some(i), checked));
                }
                i += step;
            }
            step = h;
        }
        Ok(result(true, None, checked))
    }
}
