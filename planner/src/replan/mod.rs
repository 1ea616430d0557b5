//! Re-planning as frames arrive: the commanded [`TimedMotion`], and the [`Replanner`] that
//! keeps, re-plans or safely stops it on every new frame set.

mod motion;
mod replanner;

pub use motion::TimedMotion;
pub use replanner::{Action, Decision, ReplanConfig, Replanner, SHORTEN_GAIN};
