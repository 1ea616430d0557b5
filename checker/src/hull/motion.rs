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

use super::ThetaHull;
use super::query::cover_hit;
use crate::checker::{Checker, QueryScratch};
use crate::motion::{Interval, MotionCheck};

/// Growth (metres) below which an interval is no longer halved.
pub(super) const MIN_GROWTH: f64 = 1e-4;

/// Growth (metres) of the intervals a motion check starts with: coarser ones nearly always
/// meet H and cost the most (the default cell's shortcut: 0.05 and 0.2 cost 20 % more, 0.4
/// twice as much).
pub(super) const FIRST_GROWTH: f64 = 0.1;

/// Most cover queries one motion check makes.
pub(super) const MAX_SAMPLES: usize = 100_000;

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
        self.hull_motion_scaled(hull, a, b, 1.0, scratch)
    }

    /// [`Checker::hull_motion`] with the speed bounds multiplied by `scale`.
    pub(crate) fn hull_motion_scaled(
        &self,
        hull: &ThetaHull,
        a: &[f64],
        b: &[f64],
        scale: f64,
        scratch: &mut QueryScratch,
    ) -> MotionCheck {
        let (_, metres) = self.motion_travel(a, b);
        let mut checked = 0;
        let result = |free: bool, at: Option<f64>, checked: usize| MotionCheck {
            free,
            invalid_at: at,
            samples_checked: checked,
            samples: checked,
        };
        for (t, q) in [(0.0, a), (1.0, b)] {
            checked += 1;
            self.robot.link_poses(q, &mut scratch.poses);
            if !self.hull_free_at_poses(hull, false, 0.0, scratch) {
                return result(false, Some(t), checked);
            }
        }
        self.link_speeds(a, b, scale, scratch);
        let max_speed = scratch.speed.iter().copied().fold(0.0, f64::max);
        if !(scratch.speed.iter().all(|s| s.is_finite()) && metres.is_finite()) {
            return result(false, None, checked);
        }
        let first = (0.5 * max_speed / FIRST_GROWTH).ceil().clamp(1.0, 1e4) as usize;
        let outcome = self.halve(a, b, first, scratch, |s, w| {
            for (g, v) in s.grow.iter_mut().zip(&s.speed) {
                *g = 0.5 * w * v;
            }
            checked += 1;
            if self.hull_free_at_poses(hull, true, -0.5 * metres * w, s) {
                return Interval::Certified;
            }
            checked += 1;
            if 0.5 * w * max_speed <= MIN_GROWTH
                || checked >= MAX_SAMPLES
                || !self.hull_free_at_poses(hull, false, 0.0, s)
            {
                Interval::Blocked
            } else {
                Interval::Split
            }
        });
        result(outcome.is_none(), outcome, checked)
    }
}
