//! Motions against the θ-hull, certified from 3-D clearance.
//!
//! On the straight joint-space segment `a → b`, a point within `ρ` of link L's origin moves
//! with speed at most `S_L = Σ_k |b_k − a_k| (a_Lk + b_Lk ρ)` per unit of the segment
//! parameter, whatever the configuration ([`crate::RobotModel::link_levers`]: lever arms by
//! the triangle inequality along the chain, mimic multipliers and prismatic travel included;
//! continuous joints are interpolated linearly like every other joint, as the planners do).
//! With ρ the farthest cover-sphere centre of the link, every cover sphere of L at any
//! parameter of an interval of width w lies inside the same sphere at the interval's midpoint
//! grown by `S_L · w / 2`. So if the midpoint's cover, each link's spheres grown by its own
//! bound, misses H (and the robot stays in the box shrunk by the interval's 3-D half-travel),
//! no configuration of the interval meets H.
//!
//! The check starts with intervals grown by at most [`FIRST_GROWTH`], then halves what is not
//! certified, breadth first. An interval whose midpoint itself meets H makes the motion invalid; one still not
//! certified when its growth is below [`MIN_GROWTH`] (the robot passes closer than that to H,
//! or the bound is too loose there), or a motion needing more than [`MAX_SAMPLES`] queries,
//! is reported not free: never free without a proof.

use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use super::ThetaHull;
use super::query::cover_hit;
use crate::checker::{Checker, QueryScratch};
use crate::motion::{Interval, MotionCheck};
use crate::motion_path::{MotionPath, Segment};

/// Growth (metres) below which an interval is no longer halved.
pub(super) const MIN_GROWTH: f64 = 1e-4;

/// Growth (metres) of the intervals a motion check starts with: coarser ones nearly always
/// meet H and cost the most (the default cell's shortcut: 0.05 and 0.2 cost 20 % more, 0.4
/// twice as much).
pub(super) const FIRST_GROWTH: f64 = 0.1;

/// Most cover queries one motion check makes.
pub(super) const MAX_SAMPLES: usize = 100_000;

/// First intervals from which a motion's two halves are swept side by side: long motions
/// (the shortcut's and smoothing's, 0.5–1.5 ms each on the default cell), not the planners'
/// short steps, where starting a second thread would cost more than it saves.
pub(super) const PARALLEL_FIRST: usize = 4;

impl Checker {
    /// Per link, `S_L` of the motion `a → b` (see the module docs) times `scale` (1 except
    /// in the test that shows a broken bound is caught), into `scratch.speed`.
    fn link_speeds(&self, a: &[f64], b: &[f64], scale: f64, scratch: &mut QueryScratch) {
        let reach = self.cover.reach();
        for (l, s) in scratch.speed.iter_mut().enumerate() {
            *s = scale
                * self.levers[l]
                    .iter()
                    .zip(a.iter().zip(b))
                    .map(|((fixed, per), (x, y))| (y - x).abs() * (fixed + per * reach[l]))
                    .sum::<f64>();
        }
    }

    /// Whether the robot at `scratch.poses` is inside the box (grown by `box_extra`) and its
    /// cover, grown per link by `scratch.grow` when `grown`, misses `hull`.
    pub(crate) fn hull_free_at_poses(
        &self,
        hull: &ThetaHull,
        grown: bool,
        box_extra: f64,
        scratch: &mut QueryScratch,
    ) -> bool {
        if !self
            .geometry
            .inside_box(&scratch.poses, self.workspace(), box_extra)
        {
            return false;
        }
        let grow = grown.then_some(&scratch.grow[..]);
        cover_hit(
            &self.cover,
            hull,
            &scratch.poses,
            grow,
            &mut scratch.piece_order,
            &mut scratch.hull,
        )
        .is_none()
    }

    /// The motion check against the θ-hull (module docs); `a`, `b` validated by the caller.
    pub(crate) fn hull_motion(
        &self,
        hull: &ThetaHull,
        a: &[f64],
        b: &[f64],
        scratch: &mut QueryScratch,
    ) -> MotionCheck {
        self.hull_motion_scaled(hull, a, b, 1.0, PARALLEL_FIRST, scratch)
    }

    /// [`Checker::hull_motion`] with the speed bounds multiplied by `scale`, halves swept
    /// side by side from `parallel_from` first intervals.
    pub(crate) fn hull_motion_scaled(
        &self,
        hull: &ThetaHull,
        a: &[f64],
        b: &[f64],
        scale: f64,
        parallel_from: usize,
        scratch: &mut QueryScratch,
    ) -> MotionCheck {
        let (_, metres) = self.motion_travel(a, b);
        self.link_speeds(a, b, scale, scratch);
        let max_speed = scratch.speed.iter().copied().fold(0.0, f64::max);
        let finite = scratch.speed.iter().all(|s| s.is_finite()) && metres.is_finite();
        let first = (0.5 * max_speed / FIRST_GROWTH).ceil().clamp(1.0, 1e4) as usize;
        self.hull_sweep(
            hull,
            &Segment { a, b },
            finite,
            (first, parallel_from),
            scratch,
            |s, t0, t1| {
                let w = t1 - t0;
                for (g, v) in s.grow.iter_mut().zip(&s.speed) {
                    *g = 0.5 * w * v;
                }
                (-0.5 * metres * w, 0.5 * w * max_speed)
            },
        )
    }

    /// Per link, how far its cover spheres can move while the joints vary by `tv` (the sum
    /// of `S_L`'s terms with `tv_k` for `|b_k − a_k|`), times `scale`.
    fn link_travel(&self, tv: &[f64], scale: f64, out: &mut [f64]) {
        let reach = self.cover.reach();
        for (l, o) in out.iter_mut().enumerate() {
            *o = scale
                * self.levers[l]
                    .iter()
                    .zip(tv)
                    .filter(|(_, v)| **v != 0.0)
                    .map(|((fixed, per), v)| v * (fixed + per * reach[l]))
                    .sum::<f64>();
        }
    }

    /// The check of any [`MotionPath`] against the θ-hull: each interval is bounded by the
    /// joints' total variation over either half, per link; control points validated by the
    /// caller.
    pub(crate) fn hull_path<P: MotionPath>(
        &self,
        hull: &ThetaHull,
        path: &P,
        scratch: &mut QueryScratch,
    ) -> MotionCheck {
        self.hull_path_scaled(hull, path, 1.0, PARALLEL_FIRST, scratch)
    }

    /// [`Checker::hull_path`] with the link travel bounds multiplied by `scale`, halves
    /// swept side by side from `parallel_from` first intervals.
    pub(crate) fn hull_path_scaled<P: MotionPath>(
        &self,
        hull: &ThetaHull,
        path: &P,
        scale: f64,
        parallel_from: usize,
        scratch: &mut QueryScratch,
    ) -> MotionCheck {
        path.variation(0.0, 1.0, &mut scratch.tv);
        let mut speed = std::mem::take(&mut scratch.speed);
        self.link_travel(&scratch.tv, scale, &mut speed);
        let max_speed = speed.iter().copied().fold(0.0, f64::max);
        let finite = speed.iter().all(|s| s.is_finite()) && self.travel_of(&scratch.tv).is_finite();
        scratch.speed = speed;
        let first = (0.5 * max_speed / FIRST_GROWTH).ceil().clamp(1.0, 1e4) as usize;
        self.hull_sweep(
            hull,
            path,
            finite,
            (first, parallel_from),
            scratch,
            |s, t0, t1| {
                let mid = 0.5 * (t0 + t1);
                let (mut grow, mut speed) =
                    (std::mem::take(&mut s.grow), std::mem::take(&mut s.speed));
                path.variation(t0, mid, &mut s.tv);
                self.link_travel(&s.tv, scale, &mut grow);
                let first_metres = self.travel_of(&s.tv);
                path.variation(mid, t1, &mut s.tv);
                self.link_travel(&s.tv, scale, &mut speed);
                let second_metres = self.travel_of(&s.tv);
                for (g, v) in grow.iter_mut().zip(&speed) {
                    *g = g.max(*v);
                }
                let largest = grow.iter().copied().fold(0.0, f64::max);
                s.grow = grow;
                s.speed = speed;
                (-first_metres.max(second_metres), largest)
            },
        )
    }

    /// The sweep of `path` against the θ-hull (module docs), from `first` intervals; `grow(
    /// scratch, t0, t1)` writes each link's growth over the interval into `scratch.grow` and
    /// returns the workspace box's change (minus the 3-D half travel) and the largest growth.
    /// `finite`: the bounds exist (else the motion is not certified). From `parallel_from`
    /// first intervals ([`PARALLEL_FIRST`] outside tests) the two halves of the motion are
    /// swept side by side (see [`Checker::hull_sweep_halves`]).
    fn hull_sweep<P: MotionPath>(
        &self,
        hull: &ThetaHull,
        path: &P,
        finite: bool,
        (first, parallel_from): (usize, usize),
        scratch: &mut QueryScratch,
        grow: impl Fn(&mut QueryScratch, f64, f64) -> (f64, f64) + Sync,
    ) -> MotionCheck {
        let mut checked = 0;
        let result = |free: bool, at: Option<f64>, checked: usize| MotionCheck {
            free,
            invalid_at: at,
            samples_checked: checked,
            samples: checked,
        };
        let ends = self.blocked_end(path, scratch, &mut checked, |s| {
            self.hull_free_at_poses(hull, false, 0.0, s)
        });
        if ends.is_some() {
            return result(false, ends, checked);
        }
        if !finite {
            return result(false, None, checked);
        }
        // Queries made by every part of the sweep, against MAX_SAMPLES.
        let total = AtomicUsize::new(checked);
        // One part's halving: its outcome and the queries it made.
        let sweep = |s: &mut QueryScratch, part: Range<usize>, stop: Option<&AtomicBool>| {
            let mut made = 0;
            let outcome = self.halve_part(path, first, part, stop, s, |s, t0, t1| {
                let (box_extra, largest) = grow(s, t0, t1);
                made += 1;
                total.fetch_add(1, Ordering::Relaxed);
                if self.hull_free_at_poses(hull, true, box_extra, s) {
                    return Interval::Certified;
                }
                made += 1;
                let n = total.fetch_add(1, Ordering::Relaxed) + 1;
                if largest <= MIN_GROWTH
                    || n >= MAX_SAMPLES
                    || !self.hull_free_at_poses(hull, false, 0.0, s)
                {
                    Interval::Blocked
                } else {
                    Interval::Split
                }
            });
            (outcome, made)
        };
        if first < parallel_from.max(2) {
            let (outcome, made) = sweep(scratch, 0..first, None);
            return result(outcome.is_none(), outcome, checked + made);
        }
        let (outcome, made) = self.hull_sweep_halves(first, scratch, &sweep);
        result(outcome.is_none(), outcome, checked + made)
    }

    /// The first intervals `0..first/2` swept with `scratch` and the rest with its spare
    /// buffers, side by side (`rayon::join`). The first half's outcome counts first: when it
    /// is blocked the second half is told to stop and its queries are not counted; when it
    /// is free the second half ran to its own end. So the verdict, the blocked parameter and
    /// the count do not depend on timing (except past `MAX_SAMPLES`, which blocks either
    /// way), and the verdict is the serial sweep's: both sweep the same intervals.
    fn hull_sweep_halves(
        &self,
        first: usize,
        scratch: &mut QueryScratch,
        sweep: &(
             impl Fn(&mut QueryScratch, Range<usize>, Option<&AtomicBool>) -> (Option<f64>, usize) + Sync
         ),
    ) -> (Option<f64>, usize) {
        let mut spare = match scratch.spare.take() {
            Some(s) if self.scratch_fits(&s) => s,
            _ => Box::new(self.scratch()),
        };
        spare.deadline = scratch.deadline;
        spare.speed.copy_from_slice(&scratch.speed);
        let half = first / 2;
        let stop = AtomicBool::new(false);
        let ((lo, lo_made), (hi, hi_made)) = rayon::join(
            || {
                let r = sweep(scratch, 0..half, None);
                if r.0.is_some() {
                    stop.store(true, Ordering::Relaxed);
                }
                r
            },
            || sweep(&mut spare, half..first, Some(&stop)),
        );
        let out = if lo.is_some() {
            (lo, lo_made)
        } else {
            scratch.cut_short = spare.cut_short;
            (hi, lo_made + hi_made)
        };
        scratch.spare = Some(spare);
        out
    }
}
