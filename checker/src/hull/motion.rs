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

use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};

use super::ThetaHull;
use super::query::cover_hit;
use crate::checker::{Checker, QueryScratch};
use crate::motion::{Halving, Interval, MotionCheck, first_intervals};
use crate::motion_path::{MotionPath, Segment};

/// Growth (metres) below which an interval is no longer halved.
pub(super) const MIN_GROWTH: f64 = 1e-4;

/// Growth (metres) of the intervals a motion check starts with: coarser ones nearly always
/// meet H and cost the most (the default cell's shortcut: 0.05 and 0.2 cost 20 % more, 0.4
/// twice as much).
pub(super) const FIRST_GROWTH: f64 = 0.1;

/// Most cover queries one motion check makes.
pub(super) const MAX_SAMPLES: usize = 100_000;

/// Cover queries after which a motion check still undecided sweeps the rest in two halves
/// side by side: the long motions of shortcutting and smoothing (40–90 queries, 0.5–1.5 ms
/// each on the default cell), not the planners' steps of a few queries, where handing work
/// to another thread costs more than it saves.
pub(super) const PARALLEL_AFTER: usize = 12;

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
        self.hull_motion_scaled(hull, a, b, 1.0, PARALLEL_AFTER, scratch)
    }

    /// [`Checker::hull_motion`] with the speed bounds multiplied by `scale`, the rest swept
    /// in two halves side by side after `parallel_after` queries.
    pub(crate) fn hull_motion_scaled(
        &self,
        hull: &ThetaHull,
        a: &[f64],
        b: &[f64],
        scale: f64,
        parallel_after: usize,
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
            (first, parallel_after),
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
        self.hull_path_scaled(hull, path, 1.0, PARALLEL_AFTER, scratch)
    }

    /// [`Checker::hull_path`] with the link travel bounds multiplied by `scale`, the rest
    /// swept in two halves side by side after `parallel_after` queries.
    pub(crate) fn hull_path_scaled<P: MotionPath>(
        &self,
        hull: &ThetaHull,
        path: &P,
        scale: f64,
        parallel_after: usize,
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
            (first, parallel_after),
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
    /// `finite`: the bounds exist (else the motion is not certified). A motion still
    /// undecided after `parallel_after` queries ([`PARALLEL_AFTER`] outside tests) is swept
    /// on in two halves side by side (see [`Checker::hull_sweep_halves`]).
    fn hull_sweep<P: MotionPath>(
        &self,
        hull: &ThetaHull,
        path: &P,
        finite: bool,
        (first, parallel_after): (usize, usize),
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
        // One part's halving from the level in its scratch, blocking once the queries made
        // before it (`base`) and by it reach `cap`, pausing as `pause` says: the outcome and
        // the queries it made.
        let sweep = |s: &mut QueryScratch,
                     (base, cap): (usize, usize),
                     pause: &dyn Fn(usize, usize) -> bool,
                     stop: Option<&AtomicBool>| {
            let made = Cell::new(0);
            let outcome = self.halve_levels(
                path,
                |len| pause(made.get(), len),
                stop,
                s,
                |s, t0, t1| {
                    let (box_extra, largest) = grow(s, t0, t1);
                    made.set(made.get() + 1);
                    if self.hull_free_at_poses(hull, true, box_extra, s) {
                        return Interval::Certified;
                    }
                    made.set(made.get() + 1);
                    if largest <= MIN_GROWTH
                        || base + made.get() >= cap
                        || !self.hull_free_at_poses(hull, false, 0.0, s)
                    {
                        Interval::Blocked
                    } else {
                        Interval::Split
                    }
                },
            );
            (outcome, made.get())
        };
        first_intervals(first, scratch);
        // A motion that has cost `parallel_after` queries and still has two intervals to go
        // is swept on from there in two halves.
        let pause = |made: usize, len: usize| made >= parallel_after && len >= 2;
        let (outcome, made) = sweep(scratch, (checked, MAX_SAMPLES), &pause, None);
        let (outcome, checked) = match outcome {
            Halving::Paused => {
                let (outcome, more) = self.hull_sweep_halves(checked + made, scratch, &sweep);
                (outcome, checked + made + more)
            }
            done => (done, checked + made),
        };
        let at = outcome.blocked_at();
        result(at.is_none(), at, checked)
    }

    /// The rest of a paused sweep (its level in `scratch.intervals`): the first half of the
    /// level swept on with `scratch`, the second with its spare buffers, side by side
    /// (`rayon::join`), each within half the queries left. The first half's outcome counts
    /// first: when it is blocked the second half is told to stop and its queries are not
    /// counted; when it is free the second half ran to its own end. So the outcome and the
    /// count do not depend on timing, and the verdict is the one-part sweep's (the same
    /// intervals are tested) except that a half running out of its share of queries blocks.
    fn hull_sweep_halves<S>(
        &self,
        checked: usize,
        scratch: &mut QueryScratch,
        sweep: &S,
    ) -> (Halving, usize)
    where
        S: Fn(
                &mut QueryScratch,
                (usize, usize),
                &dyn Fn(usize, usize) -> bool,
                Option<&AtomicBool>,
            ) -> (Halving, usize)
            + Sync,
    {
        let mut spare = match scratch.spare.take() {
            Some(s) if self.scratch_fits(&s) => s,
            _ => Box::new(self.scratch()),
        };
        spare.deadline = scratch.deadline;
        spare.speed.copy_from_slice(&scratch.speed);
        let half = scratch.intervals.len() / 2;
        spare.intervals.clear();
        spare.intervals.extend(scratch.intervals.drain(half..));
        let cap = checked + MAX_SAMPLES.saturating_sub(checked) / 2;
        let never = |_: usize, _: usize| false;
        let stop = AtomicBool::new(false);
        let ((lo, lo_made), (hi, hi_made)) = rayon::join(
            || {
                let r = sweep(scratch, (checked, cap), &never, None);
                if r.0 != Halving::Free {
                    stop.store(true, Ordering::Relaxed);
                }
                r
            },
            || sweep(&mut spare, (checked, cap), &never, Some(&stop)),
        );
        let out = if lo != Halving::Free {
            (lo, lo_made)
        } else {
            scratch.cut_short = spare.cut_short;
            (hi, lo_made + hi_made)
        };
        scratch.spare = Some(spare);
        out
    }
}
