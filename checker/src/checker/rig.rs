//! The camera rig: each camera with what is derived from it once — its rectifier, the pixels
//! it cannot vouch for (no raw source after rectification), what it sees of the workspace box
//! and (built on first use, for the paper's method) its per-pixel depth range of the box.
//!
//! Built in one constructor, so index `k` of every part is camera `k`; shared (`Arc`) between
//! checkers that differ only in their background.

use std::sync::OnceLock;

use rayon::prelude::*;

use crate::camera::{Camera, Rectifier, WorkspaceView};
use crate::geometry::WorkspaceBox;
use crate::mask::Mask;
use crate::reconstruct::DepthMap;

/// The cameras of a cell and what is derived from each (see the module docs).
#[derive(Clone, Debug)]
pub struct CameraRig {
    cameras: Vec<Camera>,
    rectifiers: Vec<Rectifier>,
    unseen: Vec<Mask>,
    views: Vec<WorkspaceView>,
    workspace: WorkspaceBox,
    depth: OnceLock<Vec<DepthMap>>,
}

impl CameraRig {
    /// The rig of `cameras` watching `workspace`. What a camera sees counts only where its
    /// rectified image has a raw source.
    pub fn new(cameras: Vec<Camera>, workspace: &WorkspaceBox) -> Self {
        let (rectifiers, views): (Vec<Rectifier>, Vec<WorkspaceView>) = cameras
            .par_iter()
            .map(|c| {
                let r = Rectifier::new(c);
                let v = c.workspace_view_within(workspace, Some(r.valid()));
                (r, v)
            })
            .unzip();
        let unseen = rectifiers.iter().map(|r| r.valid().complement()).collect();
        CameraRig {
            cameras,
            rectifiers,
            unseen,
            views,
            workspace: *workspace,
            depth: OnceLock::new(),
        }
    }

    /// The cameras, in order.
    pub fn cameras(&self) -> &[Camera] {
        &self.cameras
    }

    /// Number of cameras.
    pub fn len(&self) -> usize {
        self.cameras.len()
    }

    /// Whether the rig has no camera.
    pub fn is_empty(&self) -> bool {
        self.cameras.is_empty()
    }

    /// Camera `k`'s rectifier.
    pub fn rectifier(&self, k: usize) -> &Rectifier {
        &self.rectifiers[k]
    }

    /// Pixels of camera `k` without a raw source after rectification.
    pub fn unseen(&self, k: usize) -> &Mask {
        &self.unseen[k]
    }

    /// The workspace box the views and depth ranges are of.
    pub fn workspace(&self) -> &WorkspaceBox {
        &self.workspace
    }

    /// What each camera sees of the workspace box.
    pub fn views(&self) -> &[WorkspaceView] {
        &self.views
    }

    /// Per-pixel depth ranges of the grown workspace box, per camera (built on first use).
    pub fn depth_maps(&self) -> &[DepthMap] {
        self.depth.get_or_init(|| {
            self.cameras
                .par_iter()
                .map(|c| DepthMap::new(c, &self.workspace))
                .collect()
        })
    }
}
