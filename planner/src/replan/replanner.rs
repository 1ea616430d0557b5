//! [`Replanner`]: on every frame set, keep the commanded motion if what is left of it is still
//! valid, re-plan from where the robot can be after the reaction latency if not, and stop it
//! safely along its path when no new plan comes; resume once one does.
//!
//! The replanner is generic over the validity of one frame set (`V`), so it knows nothing of
//! cameras: the cell crate's `ImageReplanner` builds that validity from live frames.
//! Decisions are made in the frame's time: the robot keeps executing the old motion for the
//! reaction latency `latency` after the capture time `t`, so a new motion starts from the state
//! at `t + latency` at the earliest:
//!
//! * the path ahead is checked stretch by stretch ([`TimedMotion::ahead`]: straight pieces as
//!   motions, pieces of corner blends as curves) up to the first one the frame set does not
//!   certify;
//! * if that stretch begins where the robot rests (a waypoint of a rest-to-rest plan, a corner
//!   left unblended) no earlier than `t + latency`, the old motion is kept up to there and the
//!   new plan starts there;
//! * otherwise the robot brakes along its path from `t + latency` and the new plan starts where
//!   it comes to rest ([`TimedMotion::brake_at`]). Through blends a stop may cross several
//!   pieces, always ending before the next rest, and every stretch before that rest was
//!   certified by the frame set that kept the motion: the braking path is validated from every
//!   decision point, not only up to the next waypoint.
//!
//! New paths are rounded at their corners where the frame set certifies the curves
//! ([`ReplanConfig::blend_tolerance`]) and timed through them ([`TimedMotion::along`]), every
//! stop kept within the limits' stopping time so the growth between frames stays what it is.
//!
//! If the stretch the robot cannot avoid (from `t` to the start of the new plan) is not free in
//! this frame's world, the decision says so (`unavoidable`). That is not by itself a collision:
//! the stretch was certified by the previous frame against everything that could reach it
//! until the robot is at rest (that is what the growth for motion between frames is for), and
//! this frame's world is grown for a later window; but it means the margin is used up. With a
//! planner limited by iterations the decisions are deterministic for a seed; with a time budget
//! they depend on the machine's speed.
//!
//! **An error stops the robot.** When a step fails (a validity that met an error, a planner
//! refusing its input), the commanded motion becomes a safe stop from `t + latency` before the
//! error is returned: a caller that logs it and goes on executing [`Replanner::motion`] stops,
//! and never keeps a trajectory nothing certified.

use rand::SeedableRng;

use super::creep::{CreepWindow, creep};
use super::motion::{Ahead, TimedMotion};
use crate::error::{PlannerError, Result};
use crate::planner::{AnyPlanner, Planner, PlannerKind};
use crate::prm::RoadmapConfig;
use crate::space::JointSpace;
use crate::status::PlannerStatus;
use crate::termination::{CancelFlag, Termination};
use crate::timing::TimingLimits;
use crate::validity::{Validity, check_failure};
use crate::{LazyPrm, RrtConnect, simplify};

/// Least time a shortened motion must save before it replaces a kept one, seconds.
pub const SHORTEN_GAIN: f64 = 0.05;

/// Default [`ReplanConfig::blend_tolerance`], radians (joint-space distance).
pub const DEFAULT_BLEND_TOLERANCE: f64 = 0.0;

/// How much longer than the limits' [`stopping_time`](TimingLimits::stopping_time) a stop of a
/// blended motion may take by default ([`ReplanConfig::stop_budget`]), as a fraction. A stop
/// through a corner brakes more gently than along a line; with no allowance, limits whose
/// ratios `vmax_j/amax_j` are all equal leave a blended motion no room at all.
pub const BLEND_STOP_ALLOWANCE: f64 = 0.25;

/// The stop budget a blending loop over `limits` allows: their stopping time plus
/// [`BLEND_STOP_ALLOWANCE`] (what the cell's loops grow the world for, and what `argus plan`
/// times blended paths with).
pub fn blend_stop_budget(limits: &TimingLimits) -> f64 {
    limits.stopping_time() * (1.0 + BLEND_STOP_ALLOWANCE)
}

/// Parameters of the [`Replanner`].
#[derive(Debug, Clone, PartialEq)]
pub struct ReplanConfig {
    /// Reaction latency, seconds: from frame capture to the robot following a new command.
    pub latency: f64,
    /// Which planner re-plans (Lazy PRM keeps its roadmap across frames).
    pub planner: PlannerKind,
    /// Seed of the first plan; later plans use `seed + n`.
    pub seed: u64,
    /// Iteration budget of each planning attempt.
    pub iterations: u64,
    /// Wall-time budget of each planning attempt (`None`: iterations only, deterministic).
    pub time_limit: Option<std::time::Duration>,
    /// RRT-Connect extension range, radians.
    pub rrt_range: f64,
    /// Shortcut attempts on each new path (0: none).
    pub shortcut_attempts: usize,
    /// A motion ending within this joint-space distance of the goal has arrived.
    pub goal_tolerance: f64,
    /// Lazy PRM roadmap parameters.
    pub roadmap: RoadmapConfig,
    /// Wall time every planning attempt keeps before a [`CancelFlag`] set from outside stops
    /// it ([`Replanner::cancel_flag`]): frame sets arriving faster than plans are made must
    /// not starve planning.
    pub min_plan_budget: std::time::Duration,
    /// Shorten a kept motion that takes the long way round once the straight way to the goal
    /// is free from where the robot can next be at rest (at most two motion checks per frame
    /// set; decision `replanned`).
    pub shorten_kept: bool,
    /// Corners of each new path are rounded within this joint-space distance where the frame
    /// set's validity certifies the curve ([`blend_path`](crate::blend::blend_path)), and the motion runs through them
    /// without stopping ([`TimedMotion::along`]), unless resting at every waypoint arrives
    /// sooner. 0: rest at every waypoint.
    pub blend_tolerance: f64,
    /// Every safe stop of a blended motion ends within this many seconds (`None`: the limits'
    /// [`stopping_time`](TimingLimits::stopping_time)); whoever grows the world for motion
    /// between frames must grow it for this long a stop.
    pub stop_budget: Option<f64>,
    /// Creeping (docs/replanning.md, "Creeping out of the growth"): a robot at rest where the
    /// frame set's world refuses it, with no plan, may make a straight move that starts at
    /// the reaction instant and is at rest again within this many seconds, certified against
    /// the world as it can be by then
    /// ([`MotionValidity::is_motion_valid_by`](crate::MotionValidity::is_motion_valid_by)).
    /// The cell's loops set it to the frame period (the ROS 2 node to the period less the frame
    /// jitter, the shortest time between frame sets). `None`: such a robot waits.
    pub creep: Option<f64>,
}

impl Default for ReplanConfig {
    fn default() -> Self {
        ReplanConfig {
            latency: 0.05,
            planner: PlannerKind::LazyPrm,
            seed: 1,
            iterations: 2_000,
            time_limit: None,
            rrt_range: crate::PlanSettings::default().rrt_range,
            // Fewer than a one-off plan's: re-planning happens while the robot waits.
            shortcut_attempts: 10,
            goal_tolerance: 1e-6,
            roadmap: RoadmapConfig::default(),
            min_plan_budget: std::time::Duration::from_millis(20),
            shorten_kept: true,
            blend_tolerance: DEFAULT_BLEND_TOLERANCE,
            stop_budget: None,
            creep: None,
        }
    }
}

/// What the replanner did with one frame set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// The rest of the motion is still valid and is kept.
    Kept,
    /// The rest of the motion was invalid; a new plan replaces it.
    Replanned,
    /// The rest of the motion was invalid and no plan was found: the robot stops safely.
    Stopped,
    /// The robot is (coming to) rest and still has no valid plan.
    Waiting,
    /// The robot was stopped and a plan was found: it moves again.
    Resumed,
    /// The robot rests where this frame set's world refuses it and no plan was found: it
    /// makes a short move, over before the next frame set's decision acts, toward a
    /// configuration nearer the goal that the world accepts ([`ReplanConfig::creep`]).
    Creeping,
    /// The robot is at the goal.
    Arrived,
}

impl Action {
    /// Lower-case name for logs: `kept`, `replanned`, `stopped`, `waiting`, `resumed`,
    /// `creeping`, `arrived`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Action::Kept => "kept",
            Action::Replanned => "replanned",
            Action::Stopped => "stopped",
            Action::Waiting => "waiting",
            Action::Resumed => "resumed",
            Action::Creeping => "creeping",
            Action::Arrived => "arrived",
        }
    }
}

/// The decision for one frame set.
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    /// Capture time of the frame set.
    pub t: f64,
    /// What was done.
    pub action: Action,
    /// Status of the planning attempt, if one was made.
    pub plan_status: Option<PlannerStatus>,
    /// Where and when the new plan (or the attempt) started.
    pub plan_start: Option<(f64, Vec<f64>)>,
    /// The stretch executed before a new command can act is not free in this frame's world
    /// (see the module docs).
    pub unavoidable: bool,
    /// Segments of the remaining path checked (0 when nothing was left).
    pub segments_checked: usize,
}

/// Keeps a robot's commanded motion valid as the world changes (see the module docs).
pub struct Replanner<V> {
    space: JointSpace,
    limits: TimingLimits,
    goal: Vec<f64>,
    config: ReplanConfig,
    motion: TimedMotion,
    /// Lazy PRM's roadmap, kept across frame sets; built on the first (Lazy PRM only).
    roadmap: Option<LazyPrm<V>>,
    attempts: u64,
    moving: bool,
    /// The latest frame time seen: decisions are made in frame time, which never runs back.
    last_t: f64,
    /// Stops the running planning attempt from outside (after its minimum budget).
    cancel: CancelFlag,
}

impl<V: Validity + Sync> Replanner<V> {
    /// A replanner for a robot at rest at `start` at time `t0` that is to reach `goal`. No plan
    /// exists yet: the first frame set's decision makes one (action `resumed`).
    ///
    /// # Errors
    ///
    /// Start or goal outside the space, invalid limits or parameters.
    pub fn new(
        space: JointSpace,
        limits: TimingLimits,
        start: &[f64],
        goal: &[f64],
        t0: f64,
        config: ReplanConfig,
    ) -> Result<Self> {
        space.validate(start)?;
        space.validate(goal)?;
        if !t0.is_finite() {
            return Err(PlannerError::InvalidParameter {
                name: "t0",
                value: t0,
                reason: "must be finite",
            });
        }
        limits.validate(space.dof())?;
        crate::error::require_positive("latency", config.latency)?;
        if let Some(b) = config.stop_budget {
            crate::error::require_positive("stop_budget", b)?;
        }
        if let Some(w) = config.creep {
            crate::error::require_positive("creep", w)?;
        }
        if !(config.blend_tolerance.is_finite() && config.blend_tolerance >= 0.0) {
            return Err(PlannerError::InvalidParameter {
                name: "blend_tolerance",
                value: config.blend_tolerance,
                reason: "must be finite and non-negative",
            });
        }
        Ok(Replanner {
            space,
            limits,
            goal: goal.to_vec(),
            config,
            motion: TimedMotion::stationary(start, t0),
            roadmap: None,
            attempts: 0,
            moving: false,
            last_t: t0,
            cancel: CancelFlag::new(),
        })
    }

    /// A handle on the flag that cancels the running planning attempt: set it (from any
    /// thread) when a newer frame set has arrived and the attempt planning on the older one is
    /// stale. The attempt stops once it has had [`ReplanConfig::min_plan_budget`]; the flag
    /// is cleared when the next [`step`](Self::step) begins.
    pub fn cancel_flag(&self) -> CancelFlag {
        self.cancel.clone()
    }

    /// Sets a new goal, taken from the next frame set on: the robot follows its commanded
    /// motion for the reaction latency, brakes along it (the soonest it can be at rest), and
    /// a plan to the new goal starts there.
    ///
    /// # Errors
    ///
    /// A goal outside the space (the old goal then stays).
    pub fn set_goal(&mut self, goal: &[f64]) -> Result<()> {
        self.space.validate(goal)?;
        self.goal = goal.to_vec();
        Ok(())
    }

    /// The commanded motion (absolute time).
    pub fn motion(&self) -> &TimedMotion {
        &self.motion
    }

    /// The goal.
    pub fn goal(&self) -> &[f64] {
        &self.goal
    }

    /// The configuration.
    pub fn config(&self) -> &ReplanConfig {
        &self.config
    }

    /// Whether the commanded motion ends at the goal.
    pub fn heads_for_goal(&self) -> bool {
        self.space.distance(&self.motion.end(), &self.goal) <= self.config.goal_tolerance
    }

    /// Whether the robot is at the goal at time `t`.
    pub fn arrived(&self, t: f64) -> bool {
        self.heads_for_goal() && t >= self.motion.t_end()
    }

    /// Lazy PRM roadmap size (nodes, edges), when that planner is used and has been built.
    pub fn roadmap_size(&self) -> Option<(usize, usize)> {
        self.roadmap
            .as_ref()
            .map(|l| (l.roadmap_nodes(), l.roadmap_edges()))
    }

    /// Replaces the commanded motion by standing still at `q` from `t` (e.g. when the measured
    /// joint state shows the robot did something else).
    ///
    /// # Errors
    ///
    /// `q` outside the space, `t` not finite or before the latest frame time.
    pub fn reanchor(&mut self, q: &[f64], t: f64) -> Result<()> {
        self.space.validate(q)?;
        self.advance_to(t)?;
        self.motion = TimedMotion::stationary(q, t);
        self.moving = false;
        Ok(())
    }

    /// Replaces the commanded motion by `motion`, what the robot is known to execute instead
    /// (a controller still running an earlier command, say). It is not checked here: the next
    /// [`step`](Self::step) checks what is left of it like any kept motion. The robot counts as
    /// moving only if the motion takes it to the goal.
    pub fn command(&mut self, motion: TimedMotion) {
        self.motion = motion;
        self.moving = self.heads_for_goal();
    }

    /// Commands a safe stop: the robot follows the commanded motion until the reaction latency
    /// after `t` has passed, then brakes along its path and stays at rest. A `t` that is not
    /// finite or lies before the latest frame time stops from that time instead (a stop is
    /// never put off, nor placed where the robot has already been).
    pub fn stop(&mut self, t: f64) {
        let t = if t.is_finite() {
            t.max(self.last_t)
        } else {
            self.last_t
        };
        self.motion = self.motion.brake_at(t + self.config.latency);
        self.moving = false;
    }

    /// Moves the latest frame time to `t`.
    fn advance_to(&mut self, t: f64) -> Result<()> {
        if t.is_finite() && t >= self.last_t {
            self.last_t = t;
            Ok(())
        } else {
            Err(PlannerError::InvalidParameter {
                name: "t",
                value: t,
                reason: "frame times must be finite and must not run back",
            })
        }
    }

    /// Index of the first stretch of `ahead` that `v` does not certify (nothing ahead: the
    /// robot's configuration `here`, as index 0).
    fn first_invalid(v: &V, ahead: &[Ahead], here: &[f64]) -> Option<usize> {
        if ahead.is_empty() {
            return (!v.is_valid(here)).then_some(0);
        }
        ahead.iter().position(|a| !a.stretch.is_valid(v))
    }

    /// Decides what to do with the frame set captured at `t`, whose world `validity` describes.
    ///
    /// # Errors
    ///
    /// A frame time `t` that is not finite or runs back, planner errors (invalid parameters)
    /// and [`PlannerError::Validity`]
    /// when a check met an error; the robot is then commanded to stop (see the module docs). A
    /// failed search is a decision, not an error.
    pub fn step(&mut self, t: f64, validity: V) -> Result<Decision> {
        self.cancel.reset();
        if let Err(e) = self.advance_to(t) {
            self.stop(t);
            return Err(e);
        }
        let decided = if self.config.planner == PlannerKind::LazyPrm {
            self.step_on_roadmap(t, validity)
        } else {
            self.decide(t, &mut Search::Fresh(&validity))
        };
        if decided.is_err() {
            self.stop(t);
        }
        decided
    }

    /// [`step`](Self::step) with Lazy PRM: the roadmap takes the new validity (and forgets its
    /// verdicts), or is built on the first frame set.
    fn step_on_roadmap(&mut self, t: f64, validity: V) -> Result<Decision> {
        let mut lazy = match self.roadmap.take() {
            Some(mut lazy) => {
                lazy.set_validity(validity);
                lazy
            }
            None => LazyPrm::new(
                self.space.clone(),
                validity,
                self.config.roadmap,
                self.config.seed,
            )?,
        };
        let decided = self.decide(t, &mut Search::Roadmap(&mut lazy));
        self.roadmap = Some(lazy);
        decided
    }

    /// The decision for the frame set at `t`, searching with `search`.
    fn decide(&mut self, t: f64, search: &mut Search<'_, V>) -> Result<Decision> {
        let v = search.validity();
        let ahead = self.motion.ahead(t);
        let bad = Self::first_invalid(v, &ahead, &self.motion.state(t).0);
        check_failure(v)?;
        let segments_checked = bad.map_or(ahead.len(), |k| k + 1);
        let mut decision = Decision {
            t,
            action: Action::Kept,
            plan_status: None,
            plan_start: None,
            unavoidable: false,
            segments_checked,
        };
        if self.heads_for_goal() && bad.is_none() {
            decision.action = if self.arrived(t) {
                Action::Arrived
            } else if self.shorten(t, v, &ahead)? {
                decision.plan_status = Some(PlannerStatus::Found);
                Action::Replanned
            } else {
                Action::Kept
            };
            self.moving = !self.arrived(t);
            return Ok(decision);
        }
        let t_react = t + self.config.latency;
        // Where the new plan can start: a rest ahead of the trouble (where the invalid stretch
        // begins) reached after t_react, else (also for a new goal) the end of a safe stop from
        // t_react, the soonest the robot can be at rest.
        let hold = bad.and_then(|k| {
            (k >= 1 && ahead[k - 1].rest_at_exit && ahead[k].t_enter >= t_react)
                .then(|| ahead[k].t_enter)
        });
        let prefix = match hold {
            Some(t_rest) => self.motion.hold_at(t_rest),
            None => self.motion.brake_at(t_react),
        };
        let q_start = prefix.end();
        let t_start = prefix.t_end().max(t_react);
        // The stretch from t to q_start is executed whatever we decide now.
        let forced = prefix.ahead(t);
        decision.unavoidable = Self::first_invalid(v, &forced, &prefix.state(t).0).is_some();
        decision.plan_start = Some((t_start, q_start.clone()));
        let was_moving = self.moving;
        check_failure(search.validity())?;
        let (status, path) = self.plan(search, &q_start)?;
        decision.plan_status = Some(status);
        match path {
            Some(path) => {
                let next = self.time_path(&path, t_start, search.validity())?;
                self.motion = prefix.then(next)?;
                self.moving = true;
                decision.action = if was_moving {
                    Action::Replanned
                } else {
                    Action::Resumed
                };
            }
            None => {
                let step = if status == PlannerStatus::StartInCollision {
                    self.creep(t, &prefix, search.validity())?
                } else {
                    None
                };
                self.moving = false;
                decision.action = match step {
                    Some(_) => Action::Creeping,
                    None if was_moving => Action::Stopped,
                    None => Action::Waiting,
                };
                self.motion = match step {
                    Some(step) => prefix.then(step)?,
                    None => prefix,
                };
            }
        }
        Ok(decision)
    }

    /// A valid motion that takes the long way round (planned while the way was blocked) is
    /// shortened once the way clears: from where the robot can next be at rest — the end of a
    /// safe stop from the reaction latency on, or the first waypoint reached after it — a
    /// straight motion to the goal that is valid in this frame set's world and arrives at
    /// least [`SHORTEN_GAIN`] seconds sooner replaces the rest of the motion (the sooner of the
    /// two). At most two motion checks per frame set; `true` when it shortened.
    fn shorten(&mut self, t: f64, v: &V, ahead: &[Ahead]) -> Result<bool> {
        if !self.config.shorten_kept || ahead.len() < 2 {
            return Ok(false);
        }
        let t_react = t + self.config.latency;
        let mut prefixes = vec![self.motion.brake_at(t_react)];
        if let Some(rest) = ahead.iter().find(|a| a.rest_at_exit && a.t_exit >= t_react) {
            prefixes.push(self.motion.hold_at(rest.t_exit));
        }
        let mut best: Option<TimedMotion> = None;
        let mut arrival = self.motion.t_end() - SHORTEN_GAIN;
        for prefix in prefixes {
            let from = prefix.end();
            if self.space.distance(&from, &self.goal) <= self.config.goal_tolerance {
                continue;
            }
            let next = TimedMotion::rest_to_rest(
                &[from.clone(), self.goal.clone()],
                &self.limits,
                prefix.t_end().max(t_react),
            )?;
            if next.t_end() >= arrival {
                continue;
            }
            let free = v.is_motion_valid(&from, &self.goal);
            check_failure(v)?;
            if free {
                arrival = next.t_end();
                best = Some(prefix.then(next)?);
            }
        }
        match best {
            Some(m) => {
                self.motion = m;
                Ok(true)
            }
            None => Ok(false),
        }
    }

    /// The creep to follow `prefix` (see [`ReplanConfig::creep`]), when the robot is at rest
    /// at the end of `prefix` by the reaction instant and a creep is certified.
    fn creep(&self, t: f64, prefix: &TimedMotion, v: &V) -> Result<Option<TimedMotion>> {
        let Some(window) = self.config.creep else {
            return Ok(None);
        };
        let t_react = t + self.config.latency;
        // From rest only (a hair of rounding aside): a robot still braking creeps next time.
        if prefix.t_end() > t_react + 1e-9 {
            return Ok(None);
        }
        let here = prefix.end();
        let t_start = prefix.t_end().max(t_react);
        let w = CreepWindow {
            here: &here,
            t_start,
            t_end: t_react + window,
            age: t_react + window - t,
        };
        creep(
            w,
            &self.goal,
            &self.space,
            &self.limits,
            self.config.seed,
            v,
        )
    }

    /// The motion along a new `path` from rest at `t0` ([`TimedMotion::through_corners`]).
    fn time_path(&self, path: &[Vec<f64>], t0: f64, v: &V) -> Result<TimedMotion> {
        let budget = self.stop_budget();
        let tolerance = self.config.blend_tolerance;
        TimedMotion::through_corners(path, tolerance, &self.limits, t0, budget, v)
    }

    /// The longest any commanded stop takes, seconds: the limits' stopping time (what a stop
    /// along a line may take), or [`ReplanConfig::stop_budget`] when that is longer.
    pub fn stop_budget(&self) -> f64 {
        let line = self.limits.stopping_time();
        self.config.stop_budget.map_or(line, |b| b.max(line))
    }

    /// One planning attempt from `start` to the goal under the current validity.
    fn plan(
        &mut self,
        search: &mut Search<'_, V>,
        start: &[f64],
    ) -> Result<(PlannerStatus, Option<Vec<Vec<f64>>>)> {
        let seed = self.config.seed.wrapping_add(self.attempts);
        self.attempts += 1;
        let mut term = Termination::iterations(self.config.iterations)
            .with_cancel(self.cancel.clone(), self.config.min_plan_budget);
        if let Some(limit) = self.config.time_limit {
            term = term.with_time(limit);
        }
        let goal = &self.goal;
        let solution = match search {
            Search::Roadmap(lazy) => lazy.solve(start, goal, &term)?,
            Search::Fresh(v) => match self.config.planner {
                PlannerKind::RrtConnect => {
                    RrtConnect::new(self.space.clone(), *v, self.config.rrt_range, seed)?
                        .solve(start, goal, &term)?
                }
                kind => AnyPlanner::new(kind, self.space.clone(), *v, seed)?
                    .solve(start, goal, &term)?,
            },
        };
        if !solution.is_found() {
            return Ok((solution.status, None));
        }
        let v = search.validity();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let path = if self.config.shortcut_attempts > 0 {
            simplify::shortcut_until(
                v,
                &solution.path,
                self.config.shortcut_attempts,
                &mut rng,
                &term,
            )
        } else {
            solution.path
        };
        check_failure(v)?;
        Ok((PlannerStatus::Found, Some(path)))
    }
}

/// How one decision searches: with a new single-query planner over the frame set's validity,
/// or on Lazy PRM's roadmap, which holds the validity itself.
enum Search<'a, V> {
    /// RRT-Connect or PRM, built for this attempt.
    Fresh(&'a V),
    /// Lazy PRM's roadmap, kept across frame sets.
    Roadmap(&'a mut LazyPrm<V>),
}

impl<V: Validity> Search<'_, V> {
    /// The frame set's validity.
    fn validity(&self) -> &V {
        match self {
            Search::Fresh(v) => v,
            Search::Roadmap(lazy) => lazy.validity(),
        }
    }
}
