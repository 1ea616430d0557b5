//! # argus-cell
//!
//! A camera-supervised work cell as a planning problem: this crate joins the generic planner
//! (`argus-planner`, which knows no robot and no camera) to the argus image checker
//! (`argus-checker`, which knows no planner). It holds what only a cell needs:
//!
//! * [`joint_space`] — a robot's active joints as a planner [`JointSpace`](argus_planner::JointSpace);
//! * [`known_geometry`] — what is modelled and checked exactly: joint limits, self-collision
//!   and static objects ([`KnownGeometry`]);
//! * [`image_validity`] — the image checker's predicate as a planner validity
//!   ([`ImageValidity`], [`SharedImageValidity`]);
//! * [`frame_set`] — frame sets from cameras streaming on their own: each camera's newest
//!   frame within a window ([`FrameCollector`]);
//! * [`joint_history`] — measured joint states, interpolated (never extrapolated) at each
//!   camera's capture instant ([`JointHistory`]);
//! * [`live_replan`] — the live re-planning loop with its one safety configuration (growth by
//!   the distance a person covers, reach, frame health): [`ImageReplanner`];
//! * [`obstacle_replan`] — the same loop fed the obstacles' true geometry instead of frames,
//!   the baseline that prices seeing only through cameras: [`ObstacleReplanner`].
//!
//! Dependence runs one way: `argus-checker` and `argus-planner` → `argus-cell` → the scenario
//! suite, the pictures and the command-line tool.
#![warn(unreachable_pub, clippy::unwrap_used)]
#![cfg_attr(test, allow(clippy::unwrap_used))]

mod blend_piece;
mod error;
pub mod frame_set;
pub mod image_validity;
pub mod joint_history;
pub mod known_geometry;
pub mod live_replan;
pub mod obstacle_replan;
mod space;

pub use error::{CellError, Result, SharedCheckerError};
pub use frame_set::{FrameCollector, FrameSet, FrameSetError};
pub use image_validity::{ImageValidity, SharedImageValidity};
pub use joint_history::{JointHistory, JointHistoryError};
pub use known_geometry::{KnownGeometry, SelfCollision, StaticGeometry};
pub use live_replan::{
    FrameReport, FrameValidity, ImageReplanner, ReplanTask, SafetyConfig, stopping_time,
};
pub use obstacle_replan::{ObstacleReplanner, ObstacleValidity, ObstacleWorld, PlacedObstacle};
pub use space::joint_space;
