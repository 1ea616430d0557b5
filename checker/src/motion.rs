//! Conservative motion checks in image space.
//!
//! On the straight joint-space segment from `a` to `b`, no point of the robot's geometry
//! moves faster than `d = Σ_k |Δq_k| r_k` per unit of the segment parameter
//! ([`RobotModel::motion_bounds`]), and its image in a camera no faster than `d` times
//! `max(fx, fy) · √(1 + x̄² + ȳ²) / z_min`, where z_min is the nearest depth of the grown
//! workspace box in that camera and x̄, ȳ bound the box corners' normalised coordinates (so the
//! bound holds wherever the robot may be). Hence every configuration of a parameter interval
//! whose image travel is at most L pixels (3-D travel at most ℓ metres) lies within L/2 pixels
//! of the interval's midpoint image in every camera at once (and within ℓ/2 metres in space).
//! The midpoint's images grown by L/2 on top of the robot margin therefore cover the swept
//! images of the whole interval, and since the predicate is monotone in the images, a free
//! verdict for that grown midpoint (with the workspace box shrunk by ℓ/2) makes the whole
//! interval free.
//!
//! The check uses this at every scale: end points first (plain predicate), then intervals of
//! `COARSE_STEPS` (4) finest steps, each by its midpoint grown accordingly, and any interval
//! that is not certified that way is halved, breadth first (OMPL's discrete motion validator order), down to intervals of at
//! most `motion_step_px` pixels and half the workspace tolerance — the spacing and its
//! growth by s/2 of docs/motion-bounds.md. An interval still not free at that size, or whose midpoint is itself in
//! collision, makes the motion invalid. Free space
//! is certified with few samples; near obstacles it costs at most about twice the flat
//! spacing. A camera for which no image-speed bound exists (part of the grown box at or
//! behind its near plane) is counted as seeing an obstacle in every sample: it cannot make a
//! motion free, only the others can.
//!
//! [`RobotModel::motion_bounds`]: crate::robot::RobotModel::motion_bounds

use crate::checker::{Checker, QueryScratch};
use crate::motion_path::{MotionPath, Segment};
use crate::scene::Scene;
use crate::{CheckerError, Result};

/// The answer of a motion check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionCheck {
    /// No configuration on the segment is in collision.
    pub free: bool,
    /// Parameter in [0, 1] of a colliding sample found (not necessarily the first).
    pub invalid_at: Option<f64>,
    /// Predicate evaluations made.
    pub samples_checked: usize,
    /// Intervals of the finest level the segment needs (the flat check's sample count − 1).
    pub samples: usize,
}

/// Most finest-level steps a motion check certifies (about 10⁷ pixels of image travel).
const MAX_LEAVES: f64 = 1e7;

/// Finest steps per interval at the coarsest level of the motion check. Small: a midpoint
/// grown by tens of pixels meets pseudo-obstacles or obstacles in more cameras and costs more
/// pixels, then its refinement too (4 measured cheapest for RRT-Connect on the default cell;
/// 16 cost 15 % more instructions, 2 and 8 about 10 %).
const COARSE_STEPS: f64 = 4.0;

impl Checker {
    /// Image travel bound (pixels) and 3-D travel bound (metres) of the motion `a → b`.
    pub fn motion_travel(&self, a: &[f64], b: &[f64]) -> (f64, f64) {
        let d: f64 = a
            .iter()
            .zip(b)
            .zip(&self.motion_bounds)
            .map(|((x, y), r)| (x - y).abs() * r)
            .sum();
        (d * self.image_factor(), d)
    }

    /// Pixels of image travel per metre of 3-D travel, the largest over the cameras that
    /// have a bound (see the module docs).
    fn image_factor(&self) -> f64 {
        self.cameras()
            .iter()
            .zip(self.views())
            .filter(|(_, v)| v.all_in_front)
            .map(|(c, v)| c.image_speed(v.max_abs_x, v.max_abs_y) / v.z_min)
            .fold(0.0, f64::max)
    }

    /// 3-D travel bound (metres) of the robot over joint variations `tv`: `Σ_k r_k·tv_k`,
    /// a joint that does not move adding nothing.
    pub(crate) fn travel_of(&self, tv: &[f64]) -> f64 {
        tv.iter()
            .zip(&self.motion_bounds)
            .filter(|(v, _)| **v != 0.0)
            .map(|(v, r)| v * r)
            .sum()
    }

    /// Checks the straight joint-space motion from `a` to `b` against `scene` (see the module
    /// docs). A motion reported free has no colliding configuration on it. A check still
    /// undecided at the scratch's deadline ([`QueryScratch::set_deadline`]) is reported not
    /// free.
    ///
    /// Under the θ-hull a long motion's two halves are checked side by side on rayon's pool
    /// (the verdict is the one-thread verdict). While the calling thread waits for the other
    /// half, rayon may run other queued work on it: per-thread buffers kept in a
    /// `thread_local!` `RefCell` around this call must tolerate being asked for again
    /// (`try_borrow_mut`, fresh buffers when in use), as `argus_cell`'s validity checkers do.
    pub fn check_motion(
        &self,
        scene: &Scene,
        a: &[f64],
        b: &[f64],
        scratch: &mut QueryScratch,
    ) -> Result<MotionCheck> {
        self.prepare_motion(scene, a, b, scratch)?;
        if let Some(hull) = self.scene_hull(scene)? {
            return Ok(self.hull_motion(hull, a, b, scratch));
        }
        let path = Segment { a, b };
        let (px, metres) = self.motion_travel(a, b);
        Ok(
            self.image_sweep(scene, &path, (px, metres), scratch, |_, t0, t1| {
                let w = t1 - t0;
                let (lp, lm) = (px * w, metres * w);
                (0.5 * lp, 0.5 * lm, lp, lm)
            }),
        )
    }

    /// What every motion check of `a → b` in `scene` verifies first: a scene of this
    /// checker, both ends valid configurations of the same length.
    pub(crate) fn prepare_motion(
        &self,
        scene: &Scene,
        a: &[f64],
        b: &[f64],
        scratch: &mut QueryScratch,
    ) -> Result<()> {
        self.prepare(scene, scratch)?;
        self.robot.validate_config(a)?;
        self.robot.validate_config(b)?;
        if a.len() != b.len() {
            return Err(CheckerError::DofMismatch {
                input: b.len(),
                required: a.len(),
            });
        }
        Ok(())
    }

    /// Checks `path` against `scene` like [`Checker::check_motion`] a segment: each parameter
    /// interval is bounded by every joint's total variation over either half
    /// ([`MotionPath::variation`]), so a joint that turns inside an interval is counted out and
    /// back. Joint limits are checked at the path's control points.
    ///
    /// # Errors
    /// As [`Checker::check_motion`]: a scene of another checker, a control point of the wrong
    /// length, outside the joint limits or not finite.
    pub fn check_path(
        &self,
        scene: &Scene,
        path: &impl MotionPath,
        scratch: &mut QueryScratch,
    ) -> Result<MotionCheck> {
        self.prepare(scene, scratch)?;
        for q in path.control_points() {
            self.robot.validate_config(q)?;
        }
        if let Some(hull) = self.scene_hull(scene)? {
            return Ok(self.hull_path(hull, path, scratch));
        }
        let factor = self.image_factor();
        path.variation(0.0, 1.0, &mut scratch.tv);
        let metres = self.travel_of(&scratch.tv);
        Ok(self.image_sweep(
            scene,
            path,
            (metres * factor, metres),
            scratch,
            |s, t0, t1| {
                let mid = 0.5 * (t0 + t1);
                path.variation(t0, mid, &mut s.tv);
                let first = self.travel_of(&s.tv);
                path.variation(mid, t1, &mut s.tv);
                let second = self.travel_of(&s.tv);
                let half = first.max(second);
                let whole = first + second;
                (half * factor, half, whole * factor, whole)
            },
        ))
    }

    /// The image-space sweep of `path` (module docs): `(px, metres)` bound the whole motion's
    /// travel, and `travel(scratch, t0, t1)` gives an interval's half travel in pixels and
    /// metres (what certifies it by its midpoint) and its whole travel.
    fn image_sweep<P: MotionPath>(
        &self,
        scene: &Scene,
        path: &P,
        (px, metres): (f64, f64),
        scratch: &mut QueryScratch,
        mut travel: impl FnMut(&mut QueryScratch, f64, f64) -> (f64, f64, f64, f64),
    ) -> MotionCheck {
        let step = self.config.motion_step_px;
        let box_step = self.workspace().tolerance.max(0.002);
        let leaves = (px / step).max(metres / box_step).ceil().max(1.0);
        // A motion needing more finest steps than this is not certified (reported not free)
        // rather than sampled for minutes: split it.
        if !(leaves.is_finite() && leaves <= MAX_LEAVES) {
            return MotionCheck {
                free: false,
                invalid_at: None,
                samples_checked: 0,
                samples: usize::MAX,
            };
        }
        let leaves = leaves as usize;
        let margin = self.config.robot_half_px();
        let mut checked = 0;
        let result = |free: bool, at: Option<f64>, checked: usize| MotionCheck {
            free,
            invalid_at: at,
            samples_checked: checked,
            samples: leaves,
        };
        // End points: the plain predicate.
        scratch.forced.iter_mut().for_each(|f| *f = false);
        let ends = self.blocked_end(path, scratch, &mut checked, |s| {
            self.free_at_poses(scene, margin, 0.0, s)
        });
        if ends.is_some() {
            return result(false, ends, checked);
        }
        for (f, v) in scratch.forced.iter_mut().zip(self.views()) {
            *f = !v.all_in_front;
        }
        // Start at intervals of at most COARSE_STEPS finest steps: coarser samples, grown by
        // hundreds of pixels, would touch something anyway and only cost time.
        let first = (leaves as f64 / COARSE_STEPS).ceil().max(1.0) as usize;
        let outcome = self.halve(path, first, scratch, |s, t0, t1| {
            let (hp, hm, lp, lm) = travel(s, t0, t1);
            checked += 1;
            if self.free_at_poses(scene, margin + hp, -hm, s) {
                return Interval::Certified;
            }
            // Not certified: is the midpoint itself in collision? Then so is the motion,
            // without refining further (this finds blocked motions early).
            checked += 1;
            if (lp <= step && lm <= box_step) || !self.free_at_poses(scene, margin, 0.0, s) {
                Interval::Blocked
            } else {
                Interval::Split
            }
        });
        result(outcome.is_none(), outcome, checked)
    }

    /// The first end of `path` (t = 0, then t = 1) at which `free(scratch)`, with the robot
    /// posed there, is false; `None` when both are free. Counts each end tested in `checked`.
    #[inline]
    pub(crate) fn blocked_end<P: MotionPath>(
        &self,
        path: &P,
        scratch: &mut QueryScratch,
        checked: &mut usize,
        mut free: impl FnMut(&mut QueryScratch) -> bool,
    ) -> Option<f64> {
        for t in [0.0, 1.0] {
            *checked += 1;
            self.pose_robot(path, t, scratch);
            if !free(scratch) {
                return Some(t);
            }
        }
        None
    }

    /// Poses the robot at parameter `t` of `path` into `scratch.poses`.
    pub(crate) fn pose_robot<P: MotionPath>(&self, path: &P, t: f64, scratch: &mut QueryScratch) {
        let mut q = std::mem::take(&mut scratch.q);
        path.pose(t, &mut q);
        self.robot.link_poses(&q, &mut scratch.poses);
        scratch.q = q;
    }
}

/// What the test of one interval of a motion found.
pub(crate) enum Interval {
    /// No configuration of the interval is in collision.
    Certified,
    /// The motion is not free (its midpoint collides, or it cannot be certified).
    Blocked,
    /// Not decided: test both halves.
    Split,
}

impl Checker {
    /// Breadth-first halving of `path` (OMPL's discrete motion validator order), from `first`
    /// equal parameter intervals: the robot is posed at each interval's midpoint in
    /// `scratch.poses` and `test(scratch, t0, t1)` decides the interval. Returns the parameter
    /// of the midpoint of a blocked interval, `None` when every interval was certified.
    pub(crate) fn halve<P: MotionPath>(
        &self,
        path: &P,
        first: usize,
        scratch: &mut QueryScratch,
        test: impl FnMut(&mut QueryScratch, f64, f64) -> Interval,
    ) -> Option<f64> {
        first_intervals(first, scratch);
        self.halve_levels(path, |_| false, None, scratch, test)
            .blocked_at()
    }

    /// [`Checker::halve`] from the level in `scratch.intervals`, pausing before a level
    /// when `pause(its length)` (that level left in `scratch.intervals`), and stopping (with
    /// the interval's midpoint, as if blocked) once `stop` is set.
    pub(crate) fn halve_levels<P: MotionPath>(
        &self,
        path: &P,
        pause: impl Fn(usize) -> bool,
        stop: Option<&std::sync::atomic::AtomicBool>,
        scratch: &mut QueryScratch,
        mut test: impl FnMut(&mut QueryScratch, f64, f64) -> Interval,
    ) -> Halving {
        let mut level = std::mem::take(&mut scratch.intervals);
        let mut next = std::mem::take(&mut scratch.next_intervals);
        scratch.cut_short = false;
        let deadline = scratch.deadline;
        let outcome = 'levels: loop {
            if level.is_empty() {
                break Halving::Free;
            }
            if pause(level.len()) {
                break Halving::Paused;
            }
            next.clear();
            for &(t0, t1) in &level {
                let mid = 0.5 * (t0 + t1);
                // Past the deadline the motion is not certified: not free.
                if deadline.is_some_and(|d| std::time::Instant::now() >= d) {
                    scratch.cut_short = true;
                    break 'levels Halving::Blocked(mid);
                }
                if stop.is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed)) {
                    break 'levels Halving::Blocked(mid);
                }
                self.pose_robot(path, mid, scratch);
                match test(scratch, t0, t1) {
                    Interval::Certified => {}
                    Interval::Blocked => break 'levels Halving::Blocked(mid),
                    Interval::Split => {
                        next.push((t0, mid));
                        next.push((mid, t1));
                    }
                }
            }
            std::mem::swap(&mut level, &mut next);
        };
        scratch.intervals = level;
        scratch.next_intervals = next;
        outcome
    }
}

/// Where a breadth-first halving stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Halving {
    /// Every interval certified.
    Free,
    /// At the midpoint of an interval that is blocked (or was being tested at the deadline,
    /// or when told to stop).
    Blocked(f64),
    /// Before a level, left in the scratch's intervals.
    Paused,
}

impl Halving {
    /// Where the motion is not certified: `None` when free. A paused halving is not
    /// certified either (at the middle, for want of a blocked interval).
    pub(crate) fn blocked_at(self) -> Option<f64> {
        match self {
            Halving::Free => None,
            Halving::Blocked(t) => Some(t),
            Halving::Paused => Some(0.5),
        }
    }
}

/// `first` equal parameter intervals of `[0, 1]` as the level a halving starts from.
pub(crate) fn first_intervals(first: usize, scratch: &mut QueryScratch) {
    scratch.intervals.clear();
    scratch
        .intervals
        .extend((0..first).map(|k| (k as f64 / first as f64, (k + 1) as f64 / first as f64)));
}
