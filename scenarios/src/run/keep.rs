//! Frame sets kept for pictures ([`KeepFrames`]): their camera frames, scene and the path
//! still ahead, for the few frame sets a report shows. Everything else is dropped as the run
//! goes, so a long run does not hold every frame in memory.

use std::sync::Arc;

use argus_cell::FrameReport;
use argus_checker::Scene;
use argus_planner::replan::Action;
use image::RgbImage;

/// Which frame sets a run keeps (in [`RunLog::kept`](super::RunLog::kept)).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum KeepFrames {
    /// None (the default).
    #[default]
    None,
    /// The first frame set, every one whose action or camera health differs from the previous
    /// frame set's (the earliest `max` of those), and the last one.
    Changes {
        /// At most this many changes besides the first and the last.
        max: usize,
    },
}

/// A frame set kept for pictures.
#[derive(Debug, Clone)]
pub struct KeptFrame {
    /// Frame index.
    pub frame: usize,
    /// Capture time, seconds.
    pub t: f64,
    /// What the replanner did with it.
    pub action: Action,
    /// Per camera, the frame as captured (`None`: no frame arrived).
    pub images: Vec<Option<RgbImage>>,
    /// The scene the checker built from it.
    pub scene: Arc<Scene>,
    /// The commanded path still ahead after the decision: the configuration at `t`, then the
    /// waypoints not yet reached.
    pub ahead: Vec<Vec<f64>>,
}

/// Chooses the frame sets to keep as they arrive.
#[derive(Debug, Default)]
pub(super) struct Keeper {
    policy: KeepFrames,
    kept: Vec<KeptFrame>,
    changes: usize,
    previous: Option<(Action, Vec<bool>)>,
    /// The newest frame set, unless it is already in `kept`.
    latest: Option<KeptFrame>,
}

impl Keeper {
    /// A keeper for `policy`.
    pub(super) fn new(policy: KeepFrames) -> Self {
        Keeper {
            policy,
            ..Keeper::default()
        }
    }

    /// Whether anything is kept at all (callers can skip building the arguments otherwise).
    pub(super) fn active(&self) -> bool {
        self.policy != KeepFrames::None
    }

    /// Offers frame set `frame`; `images` and `scene` are only asked for when it is kept or
    /// may be the last one.
    pub(super) fn offer(
        &mut self,
        frame: usize,
        report: &FrameReport,
        images: impl FnOnce() -> Vec<Option<RgbImage>>,
        scene: Option<Arc<Scene>>,
        ahead: impl FnOnce() -> Vec<Vec<f64>>,
    ) {
        let KeepFrames::Changes { max } = self.policy else {
            return;
        };
        let Some(scene) = scene else {
            return;
        };
        let key = (
            report.decision.action,
            report.health.iter().map(|h| h.is_ok()).collect::<Vec<_>>(),
        );
        let first = self.previous.is_none();
        let changed = self.previous.as_ref().is_some_and(|p| *p != key);
        self.previous = Some(key);
        let kf = KeptFrame {
            frame,
            t: report.decision.t,
            action: report.decision.action,
            images: images(),
            scene,
            ahead: ahead(),
        };
        if first || (changed && self.changes < max) {
            if changed {
                self.changes += 1;
            }
            self.kept.push(kf);
            self.latest = None;
        } else {
            self.latest = Some(kf);
        }
    }

    /// The kept frame sets in frame order, the last one included.
    pub(super) fn finish(mut self) -> Vec<KeptFrame> {
        self.kept.extend(self.latest.take());
        self.kept
    }
}
