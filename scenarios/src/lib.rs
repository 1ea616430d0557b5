//! # argus-scenarios
//!
//! Scenario files, synthetic camera frames, 3-D ground truth and the regression suite.
#![warn(missing_docs)]

pub mod render;
