//! The θ-hull of a scene: per-camera pixel tables, then the voxel refinement.

use std::sync::Arc;

use rayon::prelude::*;

use super::ThetaHull;
use super::area::AreaTable;
use super::build::{CameraSets, build};
use super::grid::VoxelGrid;
use super::point::everywhere;
use crate::Checker;
use crate::scene::Scene;

impl Checker {
    /// Builds the θ-hull of `scene`'s images over the grown workspace box (see [`crate::hull`]),
    /// whatever the checker's method.
    pub fn theta_hull(&self, scene: &Scene) -> ThetaHull {
        let tables: Vec<(AreaTable, AreaTable, bool)> = scene
            .cameras
            .par_iter()
            .map(|sc| {
                let mut masked = sc.obstacle.clone();
                masked.or_assign(&sc.robot);
                masked.or_assign(&sc.pseudo_or_unseen);
                (
                    AreaTable::new(&sc.obstacle),
                    AreaTable::new(&masked),
                    everywhere(sc),
                )
            })
            .collect();
        let cams: Vec<CameraSets<'_>> = tables
            .into_iter()
            .enumerate()
            .map(|(k, (obstacle, masked, everywhere))| CameraSets {
                camera: &self.cameras[k],
                obstacle,
                masked,
                everywhere,
                hidden: self.hidden[k].as_deref(),
            })
            .collect();
        let mut grid = self.empty_hull_grid();
        let tolerance_px = self.config.hull_tolerance();
        let needed = self.config.needed(self.cameras.len());
        let stats = build(&mut grid, &cams, needed, tolerance_px);
        ThetaHull {
            grid,
            tolerance_px,
            stats,
        }
    }

    /// An empty voxel grid over the grown workspace box at the configured leaf size.
    pub(crate) fn empty_hull_grid(&self) -> VoxelGrid {
        VoxelGrid::new(
            self.workspace.grown_min(),
            self.workspace.grown_max(),
            self.config.hull_voxel_m,
        )
    }

    /// Rebuilds `scene.hull` from its images (after they were edited, e.g. grown), when the
    /// checker's method is the θ-hull.
    pub fn rebuild_hull(&self, scene: &mut Scene) {
        scene.hull =
            (self.config.method == crate::Method::Hull).then(|| Arc::new(self.theta_hull(scene)));
    }
}

impl Checker {
    /// This checker with another collision method (the same robot, cameras, references and
    /// static geometry). Scenes are built per method: build them with the returned checker.
    pub fn with_method(&self, method: crate::Method) -> Checker {
        let mut c = self.clone();
        c.config.method = method;
        c
    }
}
