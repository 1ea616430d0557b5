//! [`PlanSetup`]: one planning set-up (OMPL's SimpleSetup in this crate's terms) — the joint
//! space, the validity, the planner and its settings, path simplification and timing — so
//! that every user (the CLI, the scenario suite, the re-planner, embedding code) plans with
//! the same defaults, held in one place ([`PlanSettings::default`]).
//!
//! [`PlanSetup::solve`] runs every stage and reports the status, the planner's solution, the
//! simplified path, its timing, the validity checks and the time of each stage. The stages are
//! also callable one by one ([`PlanSetup::plan`], [`PlanSetup::simplify`],
//! [`PlanSetup::time`]) for callers that show progress between them.

use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::Result;
use crate::planner::{AnyPlanner, Planner, PlannerKind};
use crate::replan::{DEFAULT_BLEND_TOLERANCE, TimedMotion, blend_stop_budget};
use crate::rrt_connect::RrtConnect;
use crate::space::JointSpace;
use crate::status::{PlannerStatus, Solution};
use crate::termination::Termination;
use crate::timing::TimingLimits;
use crate::validity::{Counted, Validity, check_failure};

/// The planner and post-processing settings of a [`PlanSetup`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanSettings {
    /// Which planner.
    pub planner: PlannerKind,
    /// Seed of the planner and of shortcutting.
    pub seed: u64,
    /// RRT-Connect's extension range, radians (short extensions: every one is a motion check
    /// whose cost grows with its length and which fails more often the longer it is).
    pub rrt_range: f64,
    /// Random shortcut attempts after planning (0: no simplification).
    pub shortcut_attempts: usize,
    /// Smoothing passes after shortcutting.
    pub smooth_passes: usize,
    /// Corners of the simplified path are rounded within this joint-space distance where the
    /// validity certifies the curve, and the motion passes them without stopping
    /// ([`TimedMotion::through_corners`]); 0 rests at every waypoint.
    pub blend_tolerance: f64,
}

impl Default for PlanSettings {
    /// RRT-Connect, seed 1, range 0.5 rad, 30 shortcut attempts, 2 smoothing passes, and the
    /// replanner's blend tolerance ([`DEFAULT_BLEND_TOLERANCE`]).
    fn default() -> Self {
        PlanSettings {
            planner: PlannerKind::RrtConnect,
            seed: 1,
            rrt_range: 0.5,
            shortcut_attempts: 30,
            smooth_passes: 2,
            blend_tolerance: DEFAULT_BLEND_TOLERANCE,
        }
    }
}

/// Wall time of each stage of [`PlanSetup::solve`], milliseconds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// The planner.
    pub plan_ms: f64,
    /// Shortcutting and smoothing.
    pub shortcut_ms: f64,
    /// Timing the path.
    pub time_parametrize_ms: f64,
}

/// What [`PlanSetup::solve`] found.
#[derive(Debug, Clone)]
pub struct PlanReport {
    /// How the query ended (a found path that timing refused is an error, not a status).
    pub status: PlannerStatus,
    /// The planner's own solution (its path before simplification).
    pub solution: Solution,
    /// The simplified path (empty without a solution).
    pub path: Vec<Vec<f64>>,
    /// The timed motion along `path` ([`PlanSetup::time`]), when the set-up has joint limits
    /// and a path was found.
    pub motion: Option<TimedMotion>,
    /// State checks made.
    pub state_checks: u64,
    /// Motion checks made.
    pub motion_checks: u64,
    /// Wall time per stage.
    pub times: StageTimes,
}

/// One planning set-up; see the [module documentation](self).
#[derive(Debug)]
pub struct PlanSetup<V> {
    space: JointSpace,
    validity: Counted<V>,
    settings: PlanSettings,
    limits: Option<TimingLimits>,
}

impl<V: Validity + Sync> PlanSetup<V> {
    /// A set-up planning in `space` against `validity` with `settings`.
    pub fn new(space: JointSpace, validity: V, settings: PlanSettings) -> Self {
        PlanSetup {
            space,
            validity: Counted::new(validity),
            settings,
            limits: None,
        }
    }

    /// The same set-up timing its paths with `limits`.
    pub fn with_limits(mut self, limits: TimingLimits) -> Self {
        self.limits = Some(limits);
        self
    }

    /// The joint space.
    pub fn space(&self) -> &JointSpace {
        &self.space
    }

    /// The validity, with its check counters.
    pub fn validity(&self) -> &Counted<V> {
        &self.validity
    }

    /// The settings.
    pub fn settings(&self) -> &PlanSettings {
        &self.settings
    }

    /// The configured planner over this set-up's validity.
    pub fn planner(&self) -> Result<AnyPlanner<&Counted<V>>> {
        let (space, v, s) = (self.space.clone(), &self.validity, &self.settings);
        Ok(match s.planner {
            PlannerKind::RrtConnect => {
                AnyPlanner::RrtConnect(RrtConnect::new(space, v, s.rrt_range, s.seed)?)
            }
            kind => AnyPlanner::new(kind, space, v, s.seed)?,
        })
    }

    /// The planning stage: a new configured planner's solution from `start` to `goal`.
    pub fn plan(&self, start: &[f64], goal: &[f64], term: &Termination) -> Result<Solution> {
        self.planner()?.solve(start, goal, term)
    }

    /// The simplification stage: `path` shortcut and smoothed (seeded by the settings' seed),
    /// stopping where `term` says.
    ///
    /// # Errors
    ///
    /// [`PlannerError::Validity`](crate::PlannerError::Validity) when a check met an error.
    pub fn simplify(&self, path: &[Vec<f64>], term: &Termination) -> Result<Vec<Vec<f64>>> {
        let s = &self.settings;
        let mut rng = ChaCha8Rng::seed_from_u64(s.seed);
        let path = crate::simplify::simplify_until(
            &self.space,
            &self.validity,
            path,
            s.shortcut_attempts,
            s.smooth_passes,
            &mut rng,
            term,
        );
        check_failure(&self.validity)?;
        Ok(path)
    }

    /// The timing stage: `path` under the set-up's limits, through its corners where they are
    /// rounded ([`PlanSettings::blend_tolerance`]), else at rest at every waypoint (`None`
    /// without limits).
    ///
    /// # Errors
    ///
    /// Invalid waypoints or limits, and
    /// [`PlannerError::Validity`](crate::PlannerError::Validity) when a check met an error.
    pub fn time(&self, path: &[Vec<f64>]) -> Result<Option<TimedMotion>> {
        self.time_with(path, &self.validity)
    }

    /// [`PlanSetup::time`] with the corners' curves checked by `validity` (e.g. the set-up's
    /// own without the planning deadline, which may have passed by then).
    ///
    /// # Errors
    ///
    /// As [`PlanSetup::time`].
    pub fn time_with<W: Validity + ?Sized>(
        &self,
        path: &[Vec<f64>],
        validity: &W,
    ) -> Result<Option<TimedMotion>> {
        let tolerance = self.settings.blend_tolerance;
        self.limits
            .as_ref()
            .map(|l| {
                // The stops a re-planning loop allows a blended motion.
                let budget = blend_stop_budget(l);
                TimedMotion::through_corners(path, tolerance, l, 0.0, budget, validity)
            })
            .transpose()
    }

    /// Every stage: plan, simplify a found path, time it.
    pub fn solve(&self, start: &[f64], goal: &[f64], term: &Termination) -> Result<PlanReport> {
        let ms = |t: Instant| t.elapsed().as_secs_f64() * 1e3;
        let mut times = StageTimes::default();
        let t = Instant::now();
        let solution = self.plan(start, goal, term)?;
        times.plan_ms = ms(t);
        let (path, motion) = if solution.is_found() {
            let t = Instant::now();
            let path = self.simplify(&solution.path, term)?;
            times.shortcut_ms = ms(t);
            let t = Instant::now();
            let motion = self.time(&path)?;
            times.time_parametrize_ms = ms(t);
            (path, motion)
        } else {
            (Vec::new(), None)
        };
        Ok(PlanReport {
            status: solution.status,
            solution,
            path,
            motion,
            state_checks: self.validity.state_checks(),
            motion_checks: self.validity.motion_checks(),
            times,
        })
    }
}
