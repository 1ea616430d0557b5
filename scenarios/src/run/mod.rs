//! Runs over time (`argus run`): a synthetic timed scenario rendered frame by frame, or a
//! recorded sequence played back, fed to the [`ImageReplanner`]; the result is an event log per
//! frame set and the executed trajectory, graded against the 3-D ground truth when there is
//! one.

mod baseline;
mod keep;
mod recorded;
mod synthetic;

use std::path::PathBuf;
use std::sync::Arc;

use argus_cell::{FrameReport, ImageReplanner, ObstacleReplanner, ReplanTask, SafetyConfig};
use argus_planner::replan::ReplanConfig;
use argus_planner::timing::{TimingLimits, Trajectory};
use argus_planner::{PlannerKind, RoadmapConfig};

use crate::error::{Result, ScenarioError};
use crate::load::LoadedScenario;
use crate::schema::RunSection;

pub use baseline::Baseline;
pub use keep::{KeepFrames, KeptFrame};
pub use recorded::{RecordedFrameSet, Recording, read_recording};
pub use synthetic::{FrameRenderer, clearance_at, obstacles_at};

/// One frame set of a run, as logged.
#[derive(Debug, Clone)]
pub struct RunEvent {
    /// Frame index.
    pub frame: usize,
    /// What the replanner reported.
    pub report: FrameReport,
    /// Ground-truth smallest distance between the robot and any obstacle from this frame to
    /// the next (synthetic runs), metres; negative never: 0 means touching.
    pub truth_distance: Option<f64>,
}

/// The result of a run.
#[derive(Debug, Clone)]
pub struct RunLog {
    /// One entry per frame set.
    pub events: Vec<RunEvent>,
    /// The executed trajectory (synthetic: the commanded motion; recorded: the recorded joint
    /// states), from time 0.
    pub executed: Trajectory,
    /// When the robot reached the goal, if it did.
    pub arrived_at: Option<f64>,
    /// Time the commanded robot spent at rest (stopped or waiting) before arriving, or until
    /// the last frame set (synthetic runs).
    pub rest_s: Option<f64>,
    /// The truth-knowing baseline (synthetic runs, unless [`RunOptions::no_baseline`]).
    pub baseline: Option<Baseline>,
    /// Ground-truth smallest robot–obstacle distance over the run (synthetic runs).
    pub truth_min_distance: Option<f64>,
    /// Ground truth: first time the robot touched an obstacle (synthetic runs).
    pub truth_collision_at: Option<f64>,
    /// The frame sets [`RunOptions::keep_frames`] asked for, in frame order.
    pub kept: Vec<KeptFrame>,
    /// A recording's `joints.csv` header names that are no joint of the robot (ignored), with
    /// the file; `None` when there were none.
    pub ignored_joints: Option<(PathBuf, Vec<String>)>,
}

/// Options of a run that are not in the scenario file.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Override of the scenario's `[run] duration`.
    pub duration: Option<f64>,
    /// Override of the planner.
    pub planner: Option<PlannerKind>,
    /// Override of the seed.
    pub seed: Option<u64>,
    /// Stop the run this long after the robot arrives (default 0.5 s).
    pub linger: Option<f64>,
    /// Which frame sets to keep with their frames and scene (default: none).
    pub keep_frames: KeepFrames,
    /// Skip the truth-knowing baseline of a synthetic run (default: run it).
    pub no_baseline: bool,
    /// Override of the scenario's `[run] blend_tolerance`.
    pub blend_tolerance: Option<f64>,
}

impl RunLog {
    /// Time to goal over the baseline's: the price of seeing (`None` unless both arrived; 1
    /// when both arrived at once, infinite when only the baseline did).
    pub fn price_of_seeing(&self) -> Option<f64> {
        let b = self.baseline.as_ref()?.arrived_at?;
        let a = self.arrived_at?;
        Some(if b > 0.0 {
            a / b
        } else if a > 0.0 {
            f64::INFINITY
        } else {
            1.0
        })
    }
}

/// The joint limits for trajectories: `[limits]`, else the URDF velocity limits and twice
/// those per second as accelerations.
pub fn joint_limits(loaded: &LoadedScenario) -> Result<TimingLimits> {
    let robot = loaded.checker.robot();
    let urdf: Vec<f64> = (0..robot.dof())
        .map(|k| robot.active_joint(k).limits.velocity)
        .collect();
    let limits = loaded.scenario.limits.clone().unwrap_or_default();
    let velocity = limits.velocity.unwrap_or(urdf);
    let acceleration = limits
        .acceleration
        .unwrap_or_else(|| velocity.iter().map(|v| 2.0 * v).collect());
    TimingLimits::new(velocity, acceleration).map_err(|e| planner_err(loaded, "limits", e))
}

fn planner_err(loaded: &LoadedScenario, field: &str, e: impl std::fmt::Display) -> ScenarioError {
    ScenarioError::Planner {
        path: loaded.path.clone(),
        field: field.into(),
        message: e.to_string(),
    }
}

/// Most frame sets one synthetic run simulates (about 1.9 hours at 30 Hz): a larger
/// `duration × frame_rate` is refused before anything is rendered or allocated.
pub const MAX_RUN_FRAMES: usize = 200_000;

/// Frame sets a synthetic run of `duration` seconds at `rate` Hz simulates (the one at
/// t = 0 included), `None` above [`MAX_RUN_FRAMES`] or for values without meaning.
pub fn frame_count(duration: f64, rate: f64) -> Option<usize> {
    let n = (duration * rate).floor() + 1.0;
    (n.is_finite() && n >= 1.0 && n <= MAX_RUN_FRAMES as f64).then_some(n as usize)
}

/// `x` for a message: as written below a million, in scientific notation above.
pub fn short_number(x: f64) -> String {
    if x.abs() < 1e6 {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

/// The scenario's `[run]` section, or the defaults.
pub fn run_section(loaded: &LoadedScenario) -> RunSection {
    loaded.scenario.run.clone().unwrap_or_default()
}

/// What both re-planning loops of a run share: the task (start and goal from `[plan]`,
/// limits), the replanner's parameters (`[run]`, `[safety]`, the options) and the safety
/// parameters.
fn replan_setup(
    loaded: &LoadedScenario,
    opts: &RunOptions,
) -> Result<(ReplanTask, ReplanConfig, SafetyConfig)> {
    let plan = loaded
        .scenario
        .plan
        .as_ref()
        .ok_or_else(|| ScenarioError::Invalid {
            path: loaded.path.clone(),
            field: "plan".into(),
            reason: "argus run needs a [plan] section with start = [..] and goal = [..]".into(),
        })?;
    let (config, safety) = replan_parameters(loaded, opts);
    let task = ReplanTask {
        limits: joint_limits(loaded)?,
        start: plan.start.to_vec(),
        goal: plan.goal.to_vec(),
        t0: 0.0,
    };
    Ok((task, config, safety))
}

/// The re-planning and safety parameters of a cell (`[run]`, `[safety]`, `[plan]`'s planner
/// and seed when there is one, the options): what a run and the ROS 2 node share.
pub fn replan_parameters(
    loaded: &LoadedScenario,
    opts: &RunOptions,
) -> (ReplanConfig, SafetyConfig) {
    let plan = loaded.scenario.plan.as_ref();
    let run = run_section(loaded);
    let safety = loaded.scenario.safety.unwrap_or_default();
    // Runs re-plan with Lazy PRM unless told otherwise: its roadmap is kept between frame
    // sets.
    let planner = opts.planner.unwrap_or_else(|| {
        run.planner
            .or(plan.and_then(|p| p.planner))
            .map_or(PlannerKind::LazyPrm, Into::into)
    });
    let config = ReplanConfig {
        latency: safety.latency,
        planner,
        seed: opts.seed.or(plan.and_then(|p| p.seed)).unwrap_or(1),
        iterations: run.iterations,
        // A finite limit too large for a Duration is as good as none.
        time_limit: run
            .time_limit
            .map(|t| std::time::Duration::try_from_secs_f64(t).unwrap_or(std::time::Duration::MAX)),
        shortcut_attempts: run.shortcut,
        roadmap: RoadmapConfig::default(),
        blend_tolerance: opts
            .blend_tolerance
            .or(run.blend_tolerance)
            .unwrap_or(argus_planner::replan::DEFAULT_BLEND_TOLERANCE),
        ..ReplanConfig::default()
    };
    let health = argus_checker::HealthConfig {
        max_frame_age: safety.max_frame_age,
        blinded_fraction: safety.blinded_fraction,
        ..argus_checker::HealthConfig::default()
    };
    let safety = SafetyConfig {
        v_max: safety.v_max,
        frame_period: 1.0 / run.frame_rate,
        health,
        ..SafetyConfig::default()
    };
    (config, safety)
}

/// The replanner for a loaded scenario: start and goal from `[plan]`, parameters from `[run]`
/// and `[safety]`.
pub fn replanner(loaded: &LoadedScenario, opts: &RunOptions) -> Result<ImageReplanner> {
    let (task, config, safety) = replan_setup(loaded, opts)?;
    let known = Arc::new(loaded.known_geometry()?);
    ImageReplanner::new(
        Arc::new(loaded.checker.clone()),
        known,
        task,
        config,
        safety,
    )
    .map_err(|e| planner_err(loaded, "plan", e))
}

/// The truth-knowing baseline of a synthetic run: the same replanner, planner, seed, limits,
/// latency and growth rule as [`replanner`], fed the obstacles' true geometry.
pub fn baseline_replanner(loaded: &LoadedScenario, opts: &RunOptions) -> Result<ObstacleReplanner> {
    let (task, config, safety) = replan_setup(loaded, opts)?;
    let known = Arc::new(loaded.known_geometry()?);
    ObstacleReplanner::new(known, task, config, safety).map_err(|e| planner_err(loaded, "plan", e))
}

/// A run's goal schedule (`[[goal]]`): the goals still to be given, in time order.
#[derive(Debug, Clone)]
pub(super) struct GoalSchedule {
    goals: Vec<(f64, Vec<f64>)>,
    next: usize,
}

impl GoalSchedule {
    pub(super) fn new(loaded: &LoadedScenario) -> Self {
        GoalSchedule {
            goals: loaded
                .scenario
                .goal
                .iter()
                .map(|g| (g.t, g.q.to_vec()))
                .collect(),
            next: 0,
        }
    }

    /// The latest goal due at `t` that was not given yet (`None`: no new goal).
    pub(super) fn due(&mut self, t: f64) -> Option<&[f64]> {
        let start = self.next;
        while self.next < self.goals.len() && self.goals[self.next].0 <= t {
            self.next += 1;
        }
        (self.next > start).then(|| self.goals[self.next - 1].1.as_slice())
    }

    /// Whether every goal has been given (an arrival before then is not the run's end).
    pub(super) fn all_given(&self) -> bool {
        self.next == self.goals.len()
    }
}

/// Runs a loaded scenario: its recording when `[run] recording` is set, else the synthetic
/// sequence. `progress(done, total)` is called after every frame set.
pub fn run(
    loaded: &LoadedScenario,
    opts: &RunOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<RunLog> {
    match &run_section(loaded).recording {
        Some(dir) => {
            let rec = read_recording(loaded, &loaded.scenario.resolve(&loaded.dir, dir))?;
            recorded::play(loaded, &rec, opts, progress)
        }
        None => synthetic::simulate(loaded, opts, progress),
    }
}
