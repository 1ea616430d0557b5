//! Camera poses from `/tf_static`: wait, a bounded time, until every asked-for frame's pose in
//! the world frame can be composed from the static transforms published.
//!
//! The reader is reliable and transient-local with a deep history (as tf2's static listener),
//! so transforms broadcast before argus started arrive too. Once every frame is placed the
//! transforms are read for 0.3 s more, and the newest word on each frame is used (a
//! transform that replaces a different one is logged). Only static transforms are read:
//! argus's cameras are stationary, and a camera moved while argus runs would need a new
//! reference anyway.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration as StdDuration, Instant};

use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::{Name, QosProfile};
use thiserror::Error;

use super::dds::{DdsError, join, subscribe};
use crate::msgs::TfMessage;
use crate::tf::{FramePose, StaticTransforms, TfError};

/// How long the transforms keep being read once every frame is placed.
const SETTLE: StdDuration = StdDuration::from_millis(300);

/// Why the frames' poses were not all found.
#[derive(Debug, Error)]
pub enum TfWaitError {
    /// The participant, node or reader could not be created.
    #[error(transparent)]
    Dds(#[from] DdsError),
    /// Some frames were still not joined to the world frame when the time ran out.
    #[error("after {waited:.1} s on /tf_static: {}", missing.iter().map(|(f, e)| format!("{f}: {e}")).collect::<Vec<_>>().join("; "))]
    Timeout {
        /// Seconds waited.
        waited: f64,
        /// Each frame not found, with why.
        missing: Vec<(String, TfError)>,
    },
    /// Asked to stop while waiting.
    #[error("interrupted while waiting for /tf_static")]
    Interrupted,
}

/// Where and how long to wait.
#[derive(Clone, Debug, PartialEq)]
pub struct TfWait {
    /// DDS domain.
    pub domain: u16,
    /// The frame the poses are wanted in (the cell's world).
    pub world: String,
    /// The frames wanted.
    pub frames: Vec<String>,
    /// How long to wait for them.
    pub timeout: StdDuration,
}

/// What was found on `/tf_static`.
#[derive(Clone, Debug)]
pub struct TfFound {
    /// The pose of every frame asked for, in the order asked.
    pub poses: Vec<FramePose>,
    /// Every transform received, for looking up other frames (the robot's base, say).
    pub transforms: StaticTransforms,
}

/// The pose of every frame of `wait.frames` in `wait.world`, in that order, with a line for
/// each transform refused or replaced on the way (`log`).
///
/// # Errors
///
/// DDS could not be joined, a frame was not joined to the world frame in time, or `shutdown`
/// was set.
pub fn wait_for_static_transforms(
    wait: &TfWait,
    shutdown: &AtomicBool,
    log: &mut dyn FnMut(&str),
) -> Result<TfFound, TfWaitError> {
    let mut node = join(wait.domain, "/", "argus_tf_static")?;
    let qos = QosProfile::subscription_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: 100 });
    let topic_name = Name::parse("/tf_static").map_err(|e| DdsError::Name {
        name: "/tf_static".into(),
        reason: format!("{e:?}"),
    })?;
    let reader = subscribe::<TfMessage>(&mut node, &topic_name, "/tf_static", qos)?;
    let start = Instant::now();
    let mut tf = StaticTransforms::new();
    let mut resolved: Option<Instant> = None;
    loop {
        while let Ok(Some((msg, _))) = reader.take() {
            for line in tf.add(&msg) {
                log(&line);
            }
        }
        let poses: Vec<Result<FramePose, TfError>> = wait
            .frames
            .iter()
            .map(|f| tf.pose(&wait.world, f))
            .collect();
        if poses.iter().all(Result::is_ok) {
            // Every frame is placed: take what else comes for a moment (other broadcasters'
            // samples, a correction), so that the newest word on each frame is the one used.
            let since = *resolved.get_or_insert_with(Instant::now);
            if since.elapsed() >= SETTLE {
                return Ok(TfFound {
                    poses: poses.into_iter().flatten().collect(),
                    transforms: tf,
                });
            }
        } else {
            resolved = None;
        }
        if shutdown.load(Ordering::Acquire) {
            return Err(TfWaitError::Interrupted);
        }
        if resolved.is_none() && start.elapsed() >= wait.timeout {
            let missing = wait
                .frames
                .iter()
                .zip(poses)
                .filter_map(|(f, p)| p.err().map(|e| (f.clone(), e)))
                .collect();
            return Err(TfWaitError::Timeout {
                waited: start.elapsed().as_secs_f64(),
                missing,
            });
        }
        std::thread::sleep(StdDuration::from_millis(5));
    }
}
