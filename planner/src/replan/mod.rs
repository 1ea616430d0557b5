//! Re-planning as frames arrive: the commanded [`TimedMotion`], and the [`Replanner`] that
//! keeps, re-plans or safely stops it on every new frame set.

mod image;
mod motion;
mod replanner;

pub use image::{FrameReport, FrameValidity, ImageReplanner, ReplanTask, SafetyConfig};
pub use motion::TimedMotion;
pub use replanner::{Action, Decision, ReplanConfig, Replanner};
