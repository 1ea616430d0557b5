//! [`KnownGeometry`] — joint limits ∧ no self-collision ∧ no static obstacle hit — as a
//! planner validity, its conservative motion check, and the [`And`] combinator.

use std::sync::{Arc, OnceLock};

use argus_checker::geometry::Shape;
use argus_checker::{CheckerError, RobotModel};
use nalgebra::Isometry3;

use super::bodies::{Margins, RobotBodies};
use super::memo::MotionMemo;
use super::sampling::{ContactSampling, Scratch, with_scratch};
use super::self_collision::SelfCollision;
use super::static_geometry::StaticGeometry;
use super::sweep::{Line, Sweep};
use crate::blend_piece::BlendPiece;
use argus_planner::{
    Blend, MotionValidity, StateValidity, ValidityError, require_positive as positive,
};

use crate::error::Result;

/// Default largest displacement of any robot point between two motion samples, in metres.
pub const DEFAULT_MAX_STEP_M: f64 = 0.005;

/// Largest number of pieces a motion is split into; longer motions are reported invalid.
const MAX_PIECES: f64 = 1e7;

/// Finest steps per interval at the coarsest level of the motion check. With per-link and
/// per-pair margins a midpoint certifies intervals of 15 cm of travel on the default cell;
/// 32 measured cheapest there (shortcutting its path: 2 costs 4×, 8 about 15 % more, 128
/// about 40 % more).
const COARSE_PIECES: u64 = 32;

/// What makes a configuration invalid, with names for messages.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum CollisionKind {
    /// Two links of the robot intersect.
    SelfCollision {
        /// Name of the first link (lower index).
        a: String,
        /// Name of the second link.
        b: String,
    },
    /// A link intersects a static object.
    Static {
        /// Name of the link.
        link: String,
        /// Name of the object.
        object: String,
    },
    /// A joint value is outside its limits or not finite.
    Limits {
        /// Name of the joint.
        joint: String,
        /// The offending value.
        value: f64,
    },
    /// The configuration is malformed otherwise (e.g. wrong length).
    Invalid {
        /// The robot model's description of the problem.
        reason: String,
    },
}

/// Why [`KnownGeometry::explain`] found a configuration invalid.
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    /// The first failing check, in checking order (limits, self, static).
    pub kind: CollisionKind,
}

impl std::fmt::Display for Collision {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.kind {
            CollisionKind::SelfCollision { a, b } => {
                write!(f, "self-collision between links '{a}' and '{b}'")
            }
            CollisionKind::Static { link, object } => {
                write!(f, "link '{link}' hits static object '{object}'")
            }
            CollisionKind::Limits { joint, value } => {
                write!(f, "joint '{joint}' value {value} is outside its limits")
            }
            CollisionKind::Invalid { reason } => write!(f, "invalid configuration: {reason}"),
        }
    }
}

/// Which check failed, by index.
enum Hit {
    SelfPair(usize, usize),
    Static(usize, usize),
}

/// Validity from the known geometry: `q` is valid when it is within the joint limits, the
/// robot is free of itself (if a [`SelfCollision`] is set) and of the static objects (if a
/// [`StaticGeometry`] is set). All tests are exact (parry3d) on the collision geometry
/// ([`RobotModel::body_source`]).
///
/// As a [`MotionValidity`] it certifies the straight joint-space segment interval by
/// interval from per-shape travel bounds ([`RobotModel::shape_motion_bounds`]: over a step
/// `Δq` no point of shape S moves more than `τ_S = Σ_k |Δq_k| r_{S,k}`). An interval is
/// certified by its midpoint configuration when every shape keeps half its travel over the
/// interval from the static objects and every checked pair the sum of both halves from each
/// other: every configuration of the interval then lies within those distances of the
/// midpoint's, so none collides. Intervals that are not certified are halved until the
/// largest travel over one is at most `max_step_m`; a midpoint that collides, or an interval that small still not
/// certified, makes the motion invalid. The price: motions passing closer than about
/// `max_step_m / 2` to an obstacle are rejected. Joint limits are checked at the end points
/// (the box is convex).
///
/// Motion verdicts are memoised (a bounded table keyed by the exact bits of `a` and `b`, see
/// `collision/memo.rs`): the same motion asked again — the replanner re-validating the rest
/// of its trajectory on every frame set, Lazy PRM re-checking roadmap edges in a new frame
/// generation — is answered from the table with the verdict the check gave it. The builder
/// methods start a new, empty memo; a clone starts empty too.
///
/// `Sync`; checks allocate nothing (per-thread scratch buffers, a memo allocated once).
#[derive(Debug, Clone)]
pub struct KnownGeometry {
    robot: Arc<RobotModel>,
    bodies: RobotBodies,
    self_collision: Option<SelfCollision>,
    statics: Option<StaticGeometry>,
    /// Per robot part (one per shape, [`RobotBodies`] order), then per checked self pair, per
    /// configuration index: how far a step moves the part ([`RobotModel::shape_motion_bound`])
    /// or changes the pair's distances ([`RobotModel::pair_motion_bounds`]).
    travel_bounds: Vec<Vec<f64>>,
    max_step_m: f64,
    /// Every link keeps at least this distance from the static objects (0: touching is a hit
    /// only when they intersect).
    clearance_m: f64,
    memo: MotionMemo,
    /// The first malformed input a check met (shared by clones; see
    /// [`StateValidity::failure`]).
    failure: Arc<OnceLock<ValidityError>>,
}

impl KnownGeometry {
    /// Joint limits of `robot` only; add checks with [`KnownGeometry::with_self_collision`] and
    /// [`KnownGeometry::with_statics`]. `max_step_m` starts at [`DEFAULT_MAX_STEP_M`].
    ///
    /// # Errors
    /// [`CellError::InvalidGeometry`](crate::CellError::InvalidGeometry) for collision
    /// geometry that cannot be converted.
    pub fn new(robot: Arc<RobotModel>) -> Result<Self> {
        // A link described only by the other kind would be missing from every check.
        if let Err(e @ CheckerError::MissingGeometry { .. }) =
            robot.check_geometry(robot.body_source())
        {
            return Err(crate::CellError::InvalidGeometry {
                owner: format!("robot '{}'", robot.name()),
                reason: e.to_string(),
            });
        }
        let bodies = RobotBodies::new(&robot)?;
        // One bound per part, in `RobotBodies::part_index` order (built with the parts).
        let part_bounds = bodies.part_travel_bounds().to_vec();
        Ok(Self {
            robot,
            bodies,
            self_collision: None,
            statics: None,
            travel_bounds: part_bounds,
            max_step_m: DEFAULT_MAX_STEP_M,
            clearance_m: 0.0,
            memo: MotionMemo::default(),
            failure: Arc::default(),
        })
    }

    /// Adds (or replaces) the self-collision check; see [`SelfCollision::with_sampling`].
    pub fn with_self_collision(
        mut self,
        disabled: &[(String, String)],
        sampling: &ContactSampling,
    ) -> Result<Self> {
        let pairs = SelfCollision::with_sampling(&self.robot, disabled, sampling)?;
        self.travel_bounds.truncate(self.bodies.part_count());
        let source = self.robot.body_source();
        self.travel_bounds.extend(
            self.robot
                .pairs_motion_bounds(pairs.checked_pairs(), source),
        );
        self.self_collision = Some(pairs);
        self.memo = self.memo.emptied();
        Ok(self)
    }

    /// Adds (or replaces) the static objects; `ignored` lists `(link, object)` name pairs not
    /// to check, and contacts present in every configuration of `sampling` are ignored too
    /// (see [`StaticGeometry::ignore_contacts`]).
    pub fn with_statics(
        mut self,
        objects: Vec<(String, Shape, Isometry3<f64>)>,
        ignored: &[(String, String)],
        sampling: &ContactSampling,
    ) -> Result<Self> {
        let mut statics = StaticGeometry::new(objects)?;
        statics.ignore_contacts(&self.robot, &self.bodies, ignored, sampling)?;
        self.statics = Some(statics);
        // Static objects do not move: no clearance beyond contact.
        self.clearance_m = 0.0;
        self.memo = self.memo.emptied();
        Ok(self)
    }

    /// Adds (or replaces) the static objects with `objects` that may move, every link to keep
    /// `clearance_m` from each (the distance they can cover before the robot can be at rest):
    /// no contact is ignored, not even one present in every configuration.
    ///
    /// # Errors
    /// [`CellError::InvalidGeometry`](crate::CellError::InvalidGeometry) for an object that
    /// cannot be converted or a name used twice; [`CellError::Planner`](crate::CellError::Planner)
    /// for a clearance that is negative or not finite.
    pub fn with_moving_obstacles(
        mut self,
        objects: Vec<(String, Shape, Isometry3<f64>)>,
        clearance_m: f64,
    ) -> Result<Self> {
        if !(clearance_m.is_finite() && clearance_m >= 0.0) {
            return Err(argus_planner::PlannerError::InvalidParameter {
                name: "clearance_m",
                value: clearance_m,
                reason: "must be a finite distance >= 0",
            }
            .into());
        }
        self.statics = Some(StaticGeometry::new(objects)?);
        self.clearance_m = clearance_m;
        self.memo = self.memo.emptied();
        Ok(self)
    }

    /// The distance every link keeps from the static objects, metres (0 unless set by
    /// [`KnownGeometry::with_moving_obstacles`]).
    pub fn clearance_m(&self) -> f64 {
        self.clearance_m
    }

    /// Sets the largest displacement of any robot point between motion samples, in metres
    /// (finite, positive).
    pub fn with_max_step(mut self, max_step_m: f64) -> Result<Self> {
        self.max_step_m = positive("max_step_m", max_step_m)?;
        self.memo = self.memo.emptied();
        Ok(self)
    }

    /// Sets the number of motion verdicts the memo holds (at least 1; default 4096) and
    /// empties it. More slots keep more of a large roadmap's edges; each costs `16·dof + 1`
    /// bytes.
    pub fn with_memo_slots(mut self, slots: usize) -> Self {
        self.memo = MotionMemo::new(slots);
        self
    }

    /// The robot model.
    pub fn robot(&self) -> &Arc<RobotModel> {
        &self.robot
    }

    /// The self-collision check, if set.
    pub fn self_collision(&self) -> Option<&SelfCollision> {
        self.self_collision.as_ref()
    }

    /// The static objects, if set.
    pub fn statics(&self) -> Option<&StaticGeometry> {
        self.statics.as_ref()
    }

    /// The motion sampling step in metres.
    pub fn max_step_m(&self) -> f64 {
        self.max_step_m
    }

    /// The first geometric hit with links at `poses`: self pairs within `self_margin`, then
    /// link–object pairs within `static_margin`.
    fn first_hit(
        &self,
        poses: &[Isometry3<f64>],
        self_margin: Margins<'_>,
        static_margin: Margins<'_>,
    ) -> Option<Hit> {
        if let Some((a, b)) = self
            .self_collision
            .as_ref()
            .and_then(|s| s.colliding_pair_with(poses, self_margin))
        {
            return Some(Hit::SelfPair(a, b));
        }
        self.statics
            .as_ref()
            .and_then(|s| s.colliding_with(poses, &self.bodies, static_margin))
            .map(|(l, o)| Hit::Static(l, o))
    }

    /// Whether `q` is within the joint limits. A configuration of the wrong length or not
    /// finite is malformed input, not a collision: the first one is kept as the failure.
    fn within_limits(&self, q: &[f64]) -> bool {
        match self.robot.validate_config(q) {
            Ok(()) => true,
            Err(e @ (CheckerError::DofMismatch { .. } | CheckerError::NotFinite { .. })) => {
                // Only the first is kept: a later one is the same fault seen again.
                let _ = self.failure.set(ValidityError::new(e));
                false
            }
            Err(_) => false,
        }
    }

    /// Whether there is any geometric check at all.
    fn has_geometry_checks(&self) -> bool {
        self.self_collision.is_some() || self.statics.as_ref().is_some_and(|s| !s.is_empty())
    }

    /// Why `q` is invalid (the first failing check, with link, object and joint names), or
    /// `None` if it is valid. Allocates; meant for messages, not the planning loop.
    pub fn explain(&self, q: &[f64]) -> Option<Collision> {
        if let Err(e) = self.robot.validate_config(q) {
            let kind = match e {
                CheckerError::OutOfLimit { joint, value, .. }
                | CheckerError::NotFinite { joint, value } => {
                    CollisionKind::Limits { joint, value }
                }
                other => CollisionKind::Invalid {
                    reason: other.to_string(),
                },
            };
            return Some(Collision { kind });
        }
        let mut poses = Vec::new();
        self.robot.link_poses(q, &mut poses);
        let static_margin = Margins::Uniform(self.clearance_m);
        let kind = match self.first_hit(&poses, Margins::Uniform(0.0), static_margin)? {
            Hit::SelfPair(a, b) => CollisionKind::SelfCollision {
                a: self.bodies.link_name(a).to_string(),
                b: self.bodies.link_name(b).to_string(),
            },
            Hit::Static(l, o) => CollisionKind::Static {
                link: self.bodies.link_name(l).to_string(),
                object: self
                    .statics
                    .as_ref()
                    .and_then(|s| s.names().get(o))
                    .cloned()
                    .unwrap_or_default(),
            },
        };
        Some(Collision { kind })
    }

    /// Whether the configuration at parameter `t` of `sweep` is free: with `interval`, every
    /// link keeps its half margin over that parameter interval ([`Sweep::half_margins`]) from
    /// the static objects and every checked pair its own from each other; without, the
    /// configuration itself is free. Links keep the clearance on top.
    fn clear_at<S: Sweep>(
        &self,
        s: &mut Scratch,
        sweep: &S,
        t: f64,
        interval: Option<(f64, f64)>,
    ) -> bool {
        sweep.pose(t, &mut s.q);
        self.robot.link_poses(&s.q, &mut s.poses);
        let n_parts = self.bodies.part_count();
        let clearance = self.clearance_m;
        match interval {
            Some((t0, t1)) => {
                let (bounds, travel) = (&self.travel_bounds, &s.travel);
                sweep.half_margins(bounds, travel, (t0, t1), &mut s.tv, &mut s.margins);
                s.margins
                    .iter_mut()
                    .take(n_parts)
                    .for_each(|m| *m += clearance);
            }
            None => {
                s.margins.clear();
                s.margins
                    .extend((0..s.travel.len()).map(|k| if k < n_parts { clearance } else { 0.0 }));
            }
        }
        let (parts, pairs) = s.margins.split_at(n_parts);
        let m = Margins::Motion { parts, pairs };
        self.first_hit(&s.poses, m, m).is_none()
    }
}

impl StateValidity for KnownGeometry {
    fn is_valid(&self, q: &[f64]) -> bool {
        if !self.within_limits(q) {
            return false;
        }
        if !self.has_geometry_checks() {
            return true;
        }
        with_scratch(|s| {
            self.robot.link_poses(q, &mut s.poses);
            let clear = Margins::Uniform(self.clearance_m);
            self.first_hit(&s.poses, Margins::Uniform(0.0), clear)
                .is_none()
        })
    }

    /// The first configuration of the wrong length or not finite that a check met.
    fn failure(&self) -> Option<ValidityError> {
        self.failure.get().cloned()
    }
}

impl KnownGeometry {
    /// The motion check without the memo (the reference the memoised answers equal).
    pub fn is_motion_valid_unmemoised(&self, a: &[f64], b: &[f64]) -> bool {
        if !(self.within_limits(a) && self.within_limits(b)) {
            return false;
        }
        if !self.has_geometry_checks() {
            return true;
        }
        self.certify(&Line { a, b })
    }

    /// The check of `blend` over `u ∈ [u0, u1]` ([`MotionValidity::is_curve_valid`]): the
    /// same certificate as a segment's, each parameter interval bounded by every joint's
    /// total variation along the curve there. Joint limits are checked at the three control
    /// points (the curve lies in their triangle, and the limits are a box).
    pub fn is_curve_valid_unmemoised(&self, blend: &Blend, u0: f64, u1: f64) -> bool {
        let Some(piece) = BlendPiece::new(blend, u0, u1) else {
            return false;
        };
        if ![blend.start(), blend.corner_point(), blend.end()]
            .iter()
            .all(|q| self.within_limits(q))
        {
            return false;
        }
        if !self.has_geometry_checks() {
            return true;
        }
        self.certify(&piece)
    }

    /// The conservative sweep of `sweep`; its end points validated by the caller.
    fn certify<S: Sweep>(&self, sweep: &S) -> bool {
        let n_bounds = self.travel_bounds.len();
        with_scratch(|s| {
            // Per link and per pair, how far the motion may move them; any infinite or NaN
            // travel refuses the motion below.
            sweep.total(&self.travel_bounds, &mut s.tv, &mut s.travel);
            let travel = s.travel.iter().copied().fold(0.0, f64::max);
            let pieces = (travel / self.max_step_m).ceil().max(1.0);
            if !(pieces.is_finite() && pieces <= MAX_PIECES)
                || s.travel.len() != n_bounds
                || !s.travel.iter().all(|t| t.is_finite())
            {
                return false;
            }
            let n = pieces as u64;
            let step = self.max_step_m;
            // End points as states (no margin needed for a configuration itself).
            if !self.clear_at(s, sweep, 1.0, None) || !self.clear_at(s, sweep, 0.0, None) {
                return false;
            }
            // An interval is certified by its midpoint when every shape keeps its travel over
            // either half from the static objects, and every pair its own from each other (no
            // configuration of the interval is farther from the midpoint's); intervals that
            // are not are halved, down to a largest travel <= max_step (the flat sampling's
            // spacing and margins). Start at COARSE_PIECES steps; a midpoint that is itself in
            // collision ends the check.
            let mut level = std::mem::take(&mut s.level);
            let mut next = std::mem::take(&mut s.next);
            level.clear();
            let first = n.div_ceil(COARSE_PIECES).max(1);
            level.extend(
                (0..first).map(|k| (k as f64 / first as f64, (k + 1) as f64 / first as f64)),
            );
            let mut free = true;
            'levels: while !level.is_empty() {
                next.clear();
                for &(t0, t1) in &level {
                    let mid = 0.5 * (t0 + t1);
                    if self.clear_at(s, sweep, mid, Some((t0, t1))) {
                        continue;
                    }
                    let bounds = &self.travel_bounds;
                    let finest = sweep.interval_travel(bounds, travel, (t0, t1), &mut s.tv) <= step;
                    if finest || !self.clear_at(s, sweep, mid, None) {
                        free = false;
                        break 'levels;
                    }
                    next.push((t0, mid));
                    next.push((mid, t1));
                }
                std::mem::swap(&mut level, &mut next);
            }
            s.level = level;
            s.next = next;
            free
        })
    }
}

impl MotionValidity for KnownGeometry {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        if let Some(verdict) = self.memo.get(a, b) {
            return verdict;
        }
        let verdict = self.is_motion_valid_unmemoised(a, b);
        self.memo.put(a, b, verdict);
        verdict
    }

    /// Not memoised (the replanner asks about few curves per frame set).
    fn is_curve_valid(&self, blend: &Blend, u0: f64, u1: f64) -> bool {
        self.is_curve_valid_unmemoised(blend, u0, u1)
    }
}

#[cfg(test)]
#[path = "combined_curve_tests.rs"]
mod curve_tests;
