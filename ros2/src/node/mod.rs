//! The node's logic without DDS ([`NodeCore`]): messages in, messages out, the clock given by
//! the caller, so that it runs the same in a test as over DDS.
//!
//! **Frame sets.** Each camera's newest frame is kept ([`argus_cell::FrameCollector`]); a set
//! is decided on once every camera has sent a frame newer than the last set, or once the
//! first newer frame has waited a window (a camera that stopped publishing then has no frame
//! in the set, or a stale one, and vouches for nothing). The set's time `t` is its newest
//! capture; each camera's robot image is drawn at the joint state interpolated at its own
//! capture (never extrapolated: the set waits up to the joint gap for a joint state after
//! `t`, then leaves out the cameras it cannot place).
//!
//! **Dead-man rule.** After each set the node publishes the commanded motion up to the
//! instant the next set's decision can act, `h = t + latency + frame_period`, then a safe stop
//! along the path ([`argus_planner::replan::TimedMotion::brake_at`]). That is what the reach
//! of this set's scene covers (a person walks `v_max · (frame_period + latency + stop)` before
//! the arm is at rest), so if argus stalls or dies the arm stops on a certified path. When a
//! set comes later than `frame_period` after the previous one, or its decision would reach the
//! controller after `t + latency`, the arm has begun (or will begin) that stop: the replanner
//! is told so ([`argus_cell::ImageReplanner::command`]) and the late decision is not published.
//!
//! **Recording.** With a [`Recorder`], every frame set decided on (its frames, its time and
//! the joint state then) and every goal is written in the format `argus run` plays back.
//!
//! **Tracking.** A measured joint state farther from the published motion than the tolerance
//! plus the controller's interpolation bound stops the arm where it is and re-anchors the plan
//! there.

mod core;
mod dds;
mod outputs;
mod record;
mod tf_static;

pub use core::{CellParts, NodeCore, NodeError, NodeSettings};
pub use dds::{CameraTopics, DdsConfig, DdsError, RunCounts, run, wall_seconds};
pub use outputs::{Output, hold_trajectory};
pub use record::{RecordError, Recorder};
pub use tf_static::{TfFound, TfWait, TfWaitError, wait_for_static_transforms};
