//! # argus-planner
//!
//! Joint-space motion planning over any validity checker, modelled on OMPL's `base`
//! split: a [`JointSpace`] (bounds, metric, sampling), validity traits ([`StateValidity`],
//! [`MotionValidity`]) that any checker can implement, a [`Termination`] budget, and planners
//! behind one [`Planner`] trait:
//!
//! * [`RrtConnect`] — bidirectional RRT, single query;
//! * [`Prm`] — probabilistic roadmap, multi-query, parallel deterministic construction;
//! * [`LazyPrm`] — lazy roadmap that survives world changes: verdicts are keyed by a
//!   generation the caller bumps when new camera frames arrive, and only edges on candidate
//!   paths are re-checked.
//!
//! Two checkers combine with [`And`]. The crate knows nothing of cameras or robots: the
//! `argus-cell` crate joins it to the argus image checker and to the robot's known geometry.
//!
//! Paths can be post-processed with [`simplify`](mod@simplify) (shortcutting, smoothing) and
//! turned into time-optimal trajectories under joint velocity and acceleration limits with
//! [`time_optimal`] (see [`timing`]), resting at every waypoint, or, with their corners rounded
//! by [`blend_path`] where the validity accepts the curve, with [`time_optimal_blended`].
//! Nearest neighbours come from an incremental k-d tree ([`KdTree`]).
//!
//! ```
//! use argus_planner::{
//!     DiscreteMotion, FnValidity, JointSpace, Planner, PlannerStatus, RrtConnect, Termination,
//! };
//!
//! // The unit square with a disc obstacle of radius 0.25 in the middle.
//! let space = JointSpace::uniform(2, 0.0, 1.0)?;
//! let free = FnValidity(|q: &[f64]| (q[0] - 0.5).hypot(q[1] - 0.5) > 0.25);
//! let validity = DiscreteMotion::new(space.clone(), free, 0.01)?;
//! let mut planner = RrtConnect::new(space, validity, 0.1, 7)?;
//! let solution = planner.solve(&[0.1, 0.5], &[0.9, 0.5], &Termination::iterations(10_000))?;
//! assert_eq!(solution.status, PlannerStatus::Found);
//! assert_eq!(solution.path.first().map(Vec::as_slice), Some(&[0.1, 0.5][..]));
//! assert_eq!(solution.path.last().map(Vec::as_slice), Some(&[0.9, 0.5][..]));
//! # Ok::<(), argus_planner::PlannerError>(())
//! ```
#![warn(unreachable_pub, clippy::unwrap_used)]
#![cfg_attr(test, allow(clippy::unwrap_used))]

pub mod blend;
pub mod curve;
mod error;
pub mod lazy_prm;
pub mod nn;
pub mod planner;
pub mod prm;
pub mod replan;
mod roadmap;
pub mod rrt_connect;
pub mod setup;
pub mod simplify;
pub mod space;
pub mod status;
pub mod termination;
pub mod timing;
pub mod validity;

pub use blend::{BlendedPath, PathPiece, blend_path};
pub use curve::Blend;
pub use error::{PlannerError, Result, ValidityError, require_positive};
pub use lazy_prm::{LazyPrm, LazyPrmStats};
pub use nn::KdTree;
pub use planner::{AnyPlanner, Planner, PlannerKind};
pub use prm::{Prm, RoadmapConfig};
pub use roadmap::{CheckState, Connection};
pub use rrt_connect::RrtConnect;
pub use setup::{PlanReport, PlanSettings, PlanSetup, StageTimes};
pub use space::JointSpace;
pub use status::{PlannerStatus, Solution};
pub use termination::{CancelFlag, Termination};
pub use timing::{
    TimingLimits, TimingOptions, TimingStats, Trajectory, time_optimal, time_optimal_blended,
    time_optimal_blended_with_stats, time_optimal_with_stats,
};
pub use validity::{
    And, Counted, DiscreteMotion, FnValidity, MotionValidity, StateValidity, Validity,
    check_failure,
};
