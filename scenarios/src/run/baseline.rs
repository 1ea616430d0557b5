//! The truth-knowing baseline of a synthetic run: the same re-planning loop fed the obstacles'
//! true geometry at each frame's instant instead of rendered frames
//! ([`ObstacleReplanner`]), graded against the same ground truth, so the run can say what
//! seeing only through cameras cost.

use argus_cell::{ObstacleReplanner, PlacedObstacle};
use argus_planner::replan::{Action, TimedMotion};

use super::synthetic::{obstacles_at, truth_between};
use super::{RunOptions, planner_err};
use crate::error::Result;
use crate::load::{LoadedScenario, placed};

/// What the baseline did over a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Baseline {
    /// Frame-set time and action of each of its decisions, in order.
    pub actions: Vec<(f64, Action)>,
    /// When it reached the goal, if it did.
    pub arrived_at: Option<f64>,
    /// Time spent at rest (stopped or waiting) before arriving, or until its last frame set.
    pub rest_s: f64,
    /// Ground-truth smallest robot–obstacle distance over its motion, metres.
    pub truth_min_distance: Option<f64>,
    /// Ground truth: first time its robot touched an obstacle.
    pub truth_collision_at: Option<f64>,
    /// The distance every link kept from the obstacles, metres (the image loop's reach).
    pub reach_m: f64,
}

/// The baseline while the run goes on.
pub(super) struct BaselineRun {
    replanner: ObstacleReplanner,
    actions: Vec<(f64, Action)>,
    arrived_at: Option<f64>,
    min_distance: f64,
    collision_at: Option<f64>,
    last_t: f64,
    /// False from the frame set at its arrival plus the linger on (like the image loop, it
    /// still decides at that frame set).
    active: bool,
}

impl BaselineRun {
    /// The baseline of `loaded` with the run's options.
    pub(super) fn new(loaded: &LoadedScenario, opts: &RunOptions) -> Result<Self> {
        Ok(BaselineRun {
            replanner: super::baseline_replanner(loaded, opts)?,
            actions: Vec::new(),
            arrived_at: None,
            min_distance: f64::INFINITY,
            collision_at: None,
            last_t: 0.0,
            active: true,
        })
    }

    /// Whether it is done: its last frame set was at least `linger` seconds after its arrival.
    pub(super) fn done(&self) -> bool {
        !self.active
    }

    /// Its commanded motion.
    pub(super) fn motion(&self) -> &TimedMotion {
        self.replanner.replanner().motion()
    }

    /// A new goal from the next frame set on.
    pub(super) fn set_goal(&mut self, loaded: &LoadedScenario, goal: &[f64]) -> Result<()> {
        self.replanner
            .set_goal(goal)
            .map_err(|e| planner_err(loaded, "goal (baseline)", e))
    }

    /// The frame set at `t`: decide on the obstacles placed where they are then, then grade
    /// the motion until `t + period` (`bounds` and `v_obstacles` as in the image run's grade).
    /// An arrival counts once `last_goal` (every goal has been given).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn step(
        &mut self,
        loaded: &LoadedScenario,
        t: f64,
        period: f64,
        bounds: &[f64],
        v_obstacles: f64,
        last_goal: bool,
        linger: f64,
    ) -> Result<()> {
        let obstacles: Vec<PlacedObstacle> = obstacles_at(loaded, t)
            .iter()
            .enumerate()
            .map(|(k, o)| {
                let p = placed(o);
                // Unique whatever the file names its obstacles.
                let name = format!("{k}: {}", o.name.as_deref().unwrap_or("unnamed"));
                (name, p.shape, p.origin)
            })
            .collect();
        let decision = self
            .replanner
            .on_obstacles(t, obstacles)
            .map_err(|e| planner_err(loaded, "run (baseline)", e))?;
        self.last_t = t;
        self.actions.push((t, decision.action));
        if decision.action == Action::Arrived && self.arrived_at.is_none() && last_goal {
            self.arrived_at = Some(t);
        }
        let (min, hit) = truth_between(loaded, self.motion(), bounds, v_obstacles, t, t + period);
        self.min_distance = self.min_distance.min(min);
        if self.collision_at.is_none() {
            self.collision_at = hit;
        }
        self.active = !self.arrived_at.is_some_and(|a| t >= a + linger);
        Ok(())
    }

    /// What it did.
    pub(super) fn finish(self) -> Baseline {
        let end = self.arrived_at.unwrap_or(self.last_t);
        Baseline {
            rest_s: self.motion().time_at_rest(0.0, end),
            reach_m: self.replanner.reach_m(),
            actions: self.actions,
            arrived_at: self.arrived_at,
            truth_min_distance: self.min_distance.is_finite().then_some(self.min_distance),
            truth_collision_at: self.collision_at,
        }
    }
}
