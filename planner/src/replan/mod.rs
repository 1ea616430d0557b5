//! Re-planning as frames arrive: the commanded [`TimedMotion`], and the [`Replanner`] that
//! keeps, re-plans or safely stops it on every new frame set.

mod along;
mod creep;
mod motion;
mod piece;
mod replanner;

pub use creep::{CREEP_DIRECTIONS, CREEP_RADII};
pub use motion::{Ahead, CURVE_SAMPLES, Stretch, TimedMotion};
pub use replanner::{
    Action, BLEND_STOP_ALLOWANCE, DEFAULT_BLEND_TOLERANCE, Decision, ReplanConfig, Replanner,
    SHORTEN_GAIN, blend_stop_budget,
};
