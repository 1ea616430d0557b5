//! placeholder
#![warn(missing_docs)]

mod error;
pub mod nn;
pub mod space;
pub mod status;
pub mod termination;
pub mod validity;

pub use error::{PlannerError, Result};
pub use nn::KdTree;
pub use space::JointSpace;
pub use status::{PlannerStatus, Solution};
pub use termination::Termination;
pub use validity::{Counted, DiscreteMotion, FnValidity, MotionValidity, StateValidity, Validity};
