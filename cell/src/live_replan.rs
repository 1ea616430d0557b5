//! [`ImageReplanner`]: the [`Replanner`] fed by live camera frames.
//!
//! Per frame set: the commanded motion gives the joint state at capture (or a measured one is
//! given); the live scene is built with frame health and growth for the distance a person
//! moving at `v_max` covers until the robot can have reacted to the *next* frame and stopped,
//! `v_max · (frame period + latency + stopping time)`. The stopping time is the longest safe
//! stop of any motion within the limits, `max_j vmax_j / amax_j` (a straight segment's path
//! limits satisfy `V/A ≤ max_j vmax_j/amax_j`), the same for every frame: a bound that depended
//! on the commanded motion would validate a new plan with less growth than the next frame
//! needs for it, and the robot would start and stop on alternate frames. Validity = the image
//! predicate over that scene ∧ known geometry (limits, self-collision, static objects).

use std::sync::Arc;
use std::time::Instant;

use argus_checker::{CameraHealth, Checker, HealthConfig, HealthMonitor, LiveFrame, LiveScene};

use argus_planner::replan::{Decision, ReplanConfig, Replanner, blend_stop_budget};
use argus_planner::{And, TimingLimits, require_positive as positive};

use crate::error::Result;
use crate::image_validity::SharedImageValidity;
use crate::known_geometry::KnownGeometry;

/// The validity of one frame set: the image predicate ∧ known geometry (image side first, see
/// [`And`]).
pub type FrameValidity = And<SharedImageValidity, Arc<KnownGeometry>>;

/// Safety parameters of re-planning on live frames.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyConfig {
    /// Assumed top speed of people, m/s.
    pub v_max: f64,
    /// Time between frame sets, seconds.
    pub frame_period: f64,
    /// Frame health thresholds.
    pub health: HealthConfig,
    /// A measured joint state farther than this (joint-space norm) from the commanded one
    /// re-anchors the plan at the measured state.
    pub tracking_tolerance: f64,
}

impl SafetyConfig {
    /// The distance a person covers until the robot can have reacted to the next frame set
    /// and stopped: `v_max · (frame_period + latency + stop_time)`, metres.
    pub fn reach_m(&self, latency: f64, stop_time: f64) -> f64 {
        self.v_max * (self.frame_period + latency + stop_time)
    }
}

/// The longest safe stop of any motion within `limits`, seconds: `max_j vmax_j / amax_j` (see
/// the module docs).
pub fn stopping_time(limits: &TimingLimits) -> f64 {
    limits.stopping_time()
}

/// What both re-planning loops set up alike: the safety parameters checked, the replanner over
/// `robot`'s joints doing `task`, and the longest safe stop within its limits.
pub(crate) fn replanner_core<V: argus_planner::Validity + Sync>(
    robot: &argus_checker::RobotModel,
    task: ReplanTask,
    config: ReplanConfig,
    safety: &SafetyConfig,
) -> Result<(Replanner<V>, f64)> {
    positive("v_max", safety.v_max)?;
    positive("frame_period", safety.frame_period)?;
    let space = crate::joint_space(robot)?;
    // A blended motion's stops may take longer than a line's: the reach covers them.
    let mut config = config;
    if config.blend_tolerance > 0.0 && config.stop_budget.is_none() {
        config.stop_budget = Some(blend_stop_budget(&task.limits));
    }
    // A creep is over before the next frame set's decision acts.
    if config.creep.is_none() {
        config.creep = Some(safety.frame_period);
    }
    let core = Replanner::new(space, task.limits, &task.start, &task.goal, task.t0, config)?;
    let stop_time = core.stop_budget();
    Ok((core, stop_time))
}

impl Default for SafetyConfig {
    fn default() -> Self {
        SafetyConfig {
            v_max: 2.0,
            frame_period: 1.0 / 30.0,
            health: HealthConfig::default(),
            tracking_tolerance: 1e-3,
        }
    }
}

/// The robot's task: its joint limits and where it starts (at rest, at time `t0`) and goes.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplanTask {
    /// Joint velocity and acceleration limits of the trajectories.
    pub limits: TimingLimits,
    /// Start configuration (at rest).
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
    /// Time the robot is at `start`, seconds.
    pub t0: f64,
}

/// What happened with one frame set.
#[derive(Debug, Clone)]
pub struct FrameReport {
    /// The replanner's decision.
    pub decision: Decision,
    /// Health of each camera's frame.
    pub health: Vec<CameraHealth>,
    /// Distance a person may cover before the robot can be at rest, metres.
    pub reach_m: f64,
    /// Growth applied per camera, pixels (`None`: unbounded).
    pub growth_px: Vec<Option<u32>>,
    /// Joint state the scene was built at.
    pub q_capture: Vec<f64>,
    /// Wall time of the scene update, seconds.
    pub scene_s: f64,
    /// Wall time of validation and (re-)planning, seconds.
    pub decide_s: f64,
}

impl FrameReport {
    /// Frame arrival to decision, seconds (scene update + decision).
    pub fn latency_s(&self) -> f64 {
        self.scene_s + self.decide_s
    }
}

/// The replanner over live frames (see the module docs).
pub struct ImageReplanner {
    checker: Arc<Checker>,
    known: Arc<KnownGeometry>,
    core: Replanner<FrameValidity>,
    monitor: HealthMonitor,
    safety: SafetyConfig,
    stop_time: f64,
    last: Option<FrameValidity>,
}

impl ImageReplanner {
    /// A replanner for the robot of `checker` doing `task`.
    ///
    /// # Errors
    ///
    /// Invalid start, goal, limits or parameters.
    pub fn new(
        checker: Arc<Checker>,
        known: Arc<KnownGeometry>,
        task: ReplanTask,
        config: ReplanConfig,
        safety: SafetyConfig,
    ) -> Result<Self> {
        let (core, stop_time) = replanner_core(checker.robot(), task, config, &safety)?;
        safety.health.validate()?;
        let cameras = checker.cameras().len();
        Ok(ImageReplanner {
            checker,
            known,
            core,
            monitor: HealthMonitor::new(cameras),
            safety,
            stop_time,
            last: None,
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
    /// [`Replanner::cancel_flag`]). It is cleared when the decision step begins, after the
    /// live scene is built: set it while [`on_frames`](Self::on_frames) is planning.
    pub fn cancel_flag(&self) -> argus_planner::CancelFlag {
        self.core.cancel_flag()
    }

    /// The underlying replanner (its commanded motion, goal, roadmap).
    pub fn replanner(&self) -> &Replanner<FrameValidity> {
        &self.core
    }

    /// Replaces the checker by `checker` (the same robot and cameras with new references, a
    /// captured background): frame sets from now on are judged with it.
    ///
    /// # Errors
    ///
    /// A checker for another number of cameras or another robot.
    pub fn set_checker(&mut self, checker: Arc<Checker>) -> Result<()> {
        if checker.cameras().len() != self.checker.cameras().len()
            || checker.robot().dof() != self.checker.robot().dof()
        {
            return Err(argus_checker::CheckerError::CameraCountMismatch {
                what: "replacement checker".into(),
                given: checker.cameras().len(),
                cameras: self.checker.cameras().len(),
            }
            .into());
        }
        self.checker = checker;
        self.last = None;
        Ok(())
    }

    /// Commands a safe stop from `t` plus the latency (see [`Replanner::stop`]).
    pub fn stop(&mut self, t: f64) {
        self.core.stop(t);
    }

    /// The robot executes `motion` instead of the commanded one (see [`Replanner::command`]).
    pub fn command(&mut self, motion: argus_planner::replan::TimedMotion) {
        self.core.command(motion);
    }

    /// The validity of the last frame set, if any.
    pub fn last_validity(&self) -> Option<&FrameValidity> {
        self.last.as_ref()
    }

    /// The longest safe stop, seconds (see the module docs).
    pub fn stopping_time(&self) -> f64 {
        self.stop_time
    }

    /// The checker.
    pub fn checker(&self) -> &Arc<Checker> {
        &self.checker
    }

    /// Handles the frame set captured at `t` (one entry per camera). `measured` is the robot's
    /// joint state at capture when known (recorded runs); otherwise the commanded motion's.
    ///
    /// # Errors
    ///
    /// Frames of the wrong number or size, a camera without reference, an invalid measured
    /// state, planner parameter errors, a check that met an error. On every error the
    /// commanded motion ([`Replanner::motion`] of [`replanner`](Self::replanner)) is already a
    /// safe stop from `t` plus the latency: an error means "not free: stop", never "keep the
    /// trajectory".
    pub fn on_frames(
        &mut self,
        t: f64,
        frames: &[LiveFrame<'_>],
        measured: Option<&[f64]>,
    ) -> Result<FrameReport> {
        let t_scene = Instant::now();
        let (live, q_capture, reach_m) = match self.live_world(t, frames, measured) {
            Ok(world) => world,
            Err(e) => {
                // Nothing certified the rest of the motion in this frame set's world: stop.
                self.core.stop(t);
                return Err(e);
            }
        };
        let scene_s = t_scene.elapsed().as_secs_f64();
        let t_decide = Instant::now();
        let validity = And(
            SharedImageValidity::new(self.checker.clone(), Arc::new(live.scene))
                .with_people_speed(self.safety.v_max),
            self.known.clone(),
        );
        self.last = Some(validity.clone());
        // The replanner stops the robot itself when its step fails.
        let decision = self.core.step(t, validity)?;
        Ok(FrameReport {
            decision,
            health: live.health,
            reach_m,
            growth_px: live.growth_px,
            q_capture,
            scene_s,
            decide_s: t_decide.elapsed().as_secs_f64(),
        })
    }

    /// The live scene of the frame set at `t` (the joint state at capture re-anchoring the
    /// commanded motion when the measured one is off), with the joint state and the reach.
    fn live_world(
        &mut self,
        t: f64,
        frames: &[LiveFrame<'_>],
        measured: Option<&[f64]>,
    ) -> Result<(LiveScene, Vec<f64>, f64)> {
        let commanded = self.core.motion().state(t).0;
        let q_capture = match measured {
            Some(q) => {
                let off: f64 = q
                    .iter()
                    .zip(&commanded)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
                    .sqrt();
                if q.len() != commanded.len() || off > self.safety.tracking_tolerance {
                    self.core.reanchor(q, t)?;
                }
                q.to_vec()
            }
            None => commanded,
        };
        let reach_m = self
            .safety
            .reach_m(self.core.config().latency, self.stop_time);
        let live = self.checker.live_scene(
            frames,
            t,
            &q_capture,
            argus_checker::PeopleMotion {
                reach: reach_m,
                speed: self.safety.v_max,
            },
            &self.safety.health,
            &mut self.monitor,
        )?;
        Ok((live, q_capture, reach_m))
    }
}
