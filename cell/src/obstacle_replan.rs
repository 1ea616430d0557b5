//! [`ObstacleReplanner`]: the re-planning loop fed the obstacles' true geometry instead of
//! camera frames — the baseline that measures what seeing only through cameras costs.
//!
//! It runs the same [`Replanner`] as [`ImageReplanner`](crate::ImageReplanner) with the same
//! planner, seed, limits, latency and growth rule: per frame set the obstacles, placed where
//! they are at the frame's instant, must stay `reach` away from every link, the distance a
//! person moving at `v_max` covers until the robot can have reacted to the next frame set and
//! stopped ([`SafetyConfig::reach_m`]). What it does not have is everything the cameras add:
//! no occlusion, no ghosts where viewing cones cross, no silhouette margins, no unhealthy
//! frames. The known geometry (limits, self-collision, static objects) is checked as in the
//! image loop.

use std::sync::{Arc, OnceLock};

use argus_checker::geometry::Shape;
use argus_planner::replan::{Decision, ReplanConfig, Replanner};
use argus_planner::{And, Blend, MotionValidity, StateValidity, ValidityError};
use nalgebra::Isometry3;

use crate::error::Result;
use crate::known_geometry::KnownGeometry;
use crate::live_replan::{ReplanTask, SafetyConfig, replanner_core};

/// The validity of one frame set of the baseline: the obstacles grown by the reach ∧ the known
/// geometry (the frame's world first, as in the image loop).
pub type ObstacleValidity = And<ObstacleWorld, Arc<KnownGeometry>>;

/// The obstacles of one frame set, where they are at its instant, each grown by the reach; a
/// motion over by an earlier age ([`MotionValidity::is_motion_valid_by`]) is checked against
/// them grown by what people cover until then, as the image loop's hull is, so that both
/// loops creep alike.
#[derive(Debug, Clone)]
pub struct ObstacleWorld {
    /// Grown by the whole reach.
    whole: Arc<KnownGeometry>,
    /// The robot alone, the obstacles and the people's speed, to build a smaller growth.
    bare: Arc<KnownGeometry>,
    obstacles: Arc<Vec<PlacedObstacle>>,
    speed: f64,
    /// Grown for one age (the first asked; the replanner asks for one per frame set).
    sooner: Arc<OnceLock<Option<(f64, KnownGeometry)>>>,
}

impl ObstacleWorld {
    /// `obstacles` (placed where they are at the frame set's instant) around the robot of
    /// `bare` (its other checks kept), each grown by `reach`, for people walking at `speed`.
    ///
    /// # Errors
    ///
    /// An obstacle that cannot be converted, a reach that is negative or not finite.
    pub fn new(
        bare: &Arc<KnownGeometry>,
        obstacles: Vec<PlacedObstacle>,
        reach: f64,
        speed: f64,
    ) -> Result<Self> {
        let whole = KnownGeometry::clone(bare).with_moving_obstacles(obstacles.clone(), reach)?;
        Ok(ObstacleWorld {
            whole: Arc::new(whole),
            bare: bare.clone(),
            obstacles: Arc::new(obstacles),
            speed,
            sooner: Arc::default(),
        })
    }
}

impl StateValidity for ObstacleWorld {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.whole.is_valid(q)
    }

    fn failure(&self) -> Option<ValidityError> {
        let sooner = self.sooner.get().and_then(|s| s.as_ref());
        self.whole
            .failure()
            .or_else(|| sooner.and_then(|(_, k)| k.failure()))
    }
}

impl MotionValidity for ObstacleWorld {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.whole.is_motion_valid(a, b)
    }

    fn is_curve_valid(&self, blend: &Blend, u0: f64, u1: f64) -> bool {
        self.whole.is_curve_valid(blend, u0, u1)
    }

    /// Against the obstacles grown by `speed · age` (built once, for the first age asked;
    /// a later, longer age is answered with the whole reach); an age longer than the window
    /// is not valid.
    fn is_motion_valid_by(&self, a: &[f64], b: &[f64], age: f64) -> bool {
        let reach = self.speed * age;
        if !(age >= 0.0 && reach.is_finite() && reach <= self.whole.clearance_m()) {
            return false;
        }
        let sooner = self.sooner.get_or_init(|| {
            let grown = KnownGeometry::clone(&self.bare)
                .with_moving_obstacles(self.obstacles.to_vec(), reach);
            grown.ok().map(|k| (reach, k))
        });
        match sooner {
            Some((r, k)) if reach <= *r => k.is_motion_valid(a, b),
            _ => self.whole.is_motion_valid(a, b),
        }
    }
}

/// One obstacle as placed at a frame's instant: name, shape, world-from-shape pose.
pub type PlacedObstacle = (String, Shape, Isometry3<f64>);

/// The re-planning loop over the obstacles' true geometry (see the module docs).
pub struct ObstacleReplanner {
    known: Arc<KnownGeometry>,
    /// The robot alone (no self-collision, no statics): each frame set's obstacles are added
    /// to a copy of it.
    bare: Arc<KnownGeometry>,
    core: Replanner<ObstacleValidity>,
    safety: SafetyConfig,
    stop_time: f64,
}

impl ObstacleReplanner {
    /// A baseline replanner for the robot of `known` doing `task`, with the image loop's
    /// `config` and `safety` (of which only `v_max` and `frame_period` matter: frames have no
    /// health here).
    ///
    /// # Errors
    ///
    /// Invalid start, goal, limits or parameters; robot geometry that cannot be converted.
    pub fn new(
        known: Arc<KnownGeometry>,
        task: ReplanTask,
        config: ReplanConfig,
        safety: SafetyConfig,
    ) -> Result<Self> {
        let (core, stop_time) = replanner_core(known.robot(), task, config, &safety)?;
        let bare = Arc::new(KnownGeometry::new(known.robot().clone())?);
        Ok(ObstacleReplanner {
            known,
            bare,
            core,
            safety,
            stop_time,
        })
    }

    /// Sets a new goal, taken from the next frame set on (see [`Replanner::set_goal`]).
    ///
    /// # Errors
    ///
    /// A goal outside the robot's joint limits (the old goal then stays).
    pub fn set_goal(&mut self, goal: &[f64]) -> Result<()> {
        Ok(self.core.set_goal(goal)?)
    }

    /// The flag that cancels the running planning attempt from another thread (see
    /// [`Replanner::cancel_flag`]).
    pub fn cancel_flag(&self) -> argus_planner::CancelFlag {
        self.core.cancel_flag()
    }

    /// The underlying replanner (its commanded motion, goal, roadmap).
    pub fn replanner(&self) -> &Replanner<ObstacleValidity> {
        &self.core
    }

    /// The distance every link keeps from the obstacles, metres (the image loop's reach).
    pub fn reach_m(&self) -> f64 {
        self.safety
            .reach_m(self.core.config().latency, self.stop_time)
    }

    /// Handles the frame set at `t`, the obstacles placed where they are then.
    ///
    /// # Errors
    ///
    /// An obstacle that cannot be converted (the robot is then commanded to stop), frame
    /// times that are not finite or run back, planner parameter errors.
    pub fn on_obstacles(&mut self, t: f64, obstacles: Vec<PlacedObstacle>) -> Result<Decision> {
        let world =
            match ObstacleWorld::new(&self.bare, obstacles, self.reach_m(), self.safety.v_max) {
                Ok(world) => world,
                Err(e) => {
                    self.core.stop(t);
                    return Err(e);
                }
            };
        let validity = And(world, self.known.clone());
        Ok(self.core.step(t, validity)?)
    }
}
