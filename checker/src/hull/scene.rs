//! The θ-hull of a scene: per-camera pixel tables, then the voxel refinement.

use std::sync::Arc;

use rayon::prelude::*;

use super::ThetaHull;
use super::area::AreaTable;
use super::build::{CameraSets, Lag, build};
use super::grid::VoxelGrid;
use super::point::everywhere;
use super::refine::Refiner;
use crate::scene::Scene;
use crate::{Checker, CheckerError, Result};

impl Checker {
    /// Builds the θ-hull of `scene`'s images over the grown workspace box (see [`crate::hull`]),
    /// whatever the checker's method.
    ///
    /// # Errors
    ///
    /// A scene for another number of cameras or other image sizes.
    pub fn theta_hull(&self, scene: &Scene) -> Result<ThetaHull> {
        self.theta_hull_with_reach(scene, 0.0)
    }

    /// [`Checker::theta_hull`] dilated by `reach` metres (built over the box grown by it too):
    /// what a robot must avoid when anything may move `reach` before it can have stopped.
    ///
    /// # Errors
    ///
    /// A scene for other cameras, a reach that is negative or not finite, or a box grown so
    /// much that the voxels exceed [`ThetaHull::MAX_LEAVES`].
    pub fn theta_hull_with_reach(&self, scene: &Scene, reach: f64) -> Result<ThetaHull> {
        self.theta_hull_built(scene, reach, true)
    }

    /// [`Checker::theta_hull_with_reach`]; `reorder`: whether the build asks the camera
    /// that dropped the last node first (`false`: each camera in turn, the reference).
    pub(crate) fn theta_hull_built(
        &self,
        scene: &Scene,
        reach: f64,
        reorder: bool,
    ) -> Result<ThetaHull> {
        self.validate_scene(scene)?;
        if !(reach.is_finite() && reach >= 0.0) {
            return Err(CheckerError::InvalidParameter {
                what: "hull reach".into(),
                value: format!("{reach:?}"),
                reason: "must be finite and >= 0".into(),
            });
        }
        let mut grid = self.empty_hull_grid(reach)?;
        let tables: Vec<(AreaTable, bool)> = scene
            .cameras()
            .par_iter()
            .map(|sc| {
                let rest = [sc.robot(), sc.pseudo_or_unseen()];
                (AreaTable::new(sc.obstacle(), &rest), everywhere(sc))
            })
            .collect();
        let cams: Vec<CameraSets> = tables
            .into_iter()
            .enumerate()
            .map(|(k, (areas, everywhere))| {
                let lag = scene.lags()[k];
                let lag_px = self.lag_px(k, lag, reach);
                CameraSets::new(
                    &self.cameras()[k],
                    areas,
                    // A lag without a finite image bound: the camera vouches for nothing.
                    everywhere || lag_px.is_none(),
                    self.hidden_blocks[k].clone(),
                    Lag {
                        px: lag_px.unwrap_or(0.0),
                        m: lag,
                    },
                )
            })
            .collect();
        let tolerance_px = self.config.hull_tolerance();
        let needed = self.config.min_obstacle_cameras(self.cameras().len());
        let stats = build(&mut grid, &cams, needed, tolerance_px, reorder);
        let partial = grid.partial_count();
        Ok(ThetaHull {
            grid: std::sync::Arc::new(grid),
            tolerance_px,
            stats,
            reach,
            refiner: Some(std::sync::Arc::new(Refiner::new(
                cams,
                needed,
                tolerance_px,
                partial,
            ))),
        })
    }

    /// How far (pixels) camera `k`'s image of a point can move while the point moves `lag`
    /// metres anywhere within the hull's box (reach `reach`) grown by `lag`:
    /// `lag · image_speed / z_min` (docs/motion-bounds.md), with `z_min` the nearest depth of
    /// that box (depth is affine, so a corner's) and the image speed bounded over the image
    /// and that box's normalised extent (the point may pass outside the image on the way). `Some(0)`
    /// for no lag; `None` when that box reaches the camera's near plane, the bound is not
    /// finite, or it exceeds the image diagonal.
    pub(crate) fn lag_px(&self, k: usize, lag: f64, reach: f64) -> Option<f64> {
        if lag == 0.0 {
            return Some(0.0);
        }
        let cam = &self.cameras()[k];
        let (lo, hi) = self.hull_grid_box(reach).ok()?;
        let g = nalgebra::Vector3::repeat(lag);
        let (lo, hi) = (lo - g, hi + g);
        let iso = cam.optical_from_world();
        let corners: Vec<nalgebra::Point3<f64>> = (0..8u32)
            .map(|s| {
                iso * nalgebra::Point3::new(
                    if s & 1 == 1 { hi.x } else { lo.x },
                    if s & 2 == 2 { hi.y } else { lo.y },
                    if s & 4 == 4 { hi.z } else { lo.z },
                )
            })
            .collect();
        let z_min = corners.iter().map(|c| c.z).fold(f64::INFINITY, |a, z| {
            if z.is_nan() || z < a { z } else { a }
        });
        if z_min.is_nan() || z_min < crate::camera::NEAR_PLANE {
            return None;
        }
        // The normalised coordinates along the way: within the image's, or the box's (a
        // point may pass outside the image between its two positions; over a box in front of
        // the camera |X/Z| and |Y/Z| are largest at a corner).
        let (ix, iy) = cam.image_corner_extent();
        let (bx, by) = corners.iter().fold((0.0f64, 0.0f64), |(x, y), c| {
            (x.max((c.x / c.z).abs()), y.max((c.y / c.z).abs()))
        });
        let (x_bar, y_bar) = (ix.max(bx), iy.max(by));
        let px = lag * cam.image_speed(x_bar, y_bar) / z_min;
        let diagonal = f64::from(cam.width()).hypot(f64::from(cam.height()));
        (px.is_finite() && px <= diagonal).then_some(px)
    }

    /// An empty voxel grid over the grown workspace box, grown by `reach` more, at the
    /// configured leaf size.
    pub(crate) fn empty_hull_grid(&self, reach: f64) -> Result<VoxelGrid> {
        let (lo, hi) = self.hull_grid_box(reach)?;
        Ok(VoxelGrid::new(lo, hi, self.config.hull_voxel_m))
    }

    /// The box of [`Checker::empty_hull_grid`], checked to hold at most
    /// [`ThetaHull::MAX_LEAVES`] voxels (without allocating them).
    pub(crate) fn hull_grid_box(
        &self,
        reach: f64,
    ) -> Result<(nalgebra::Point3<f64>, nalgebra::Point3<f64>)> {
        let g = nalgebra::Vector3::repeat(reach);
        let (lo, hi) = (
            self.workspace().grown_min() - g,
            self.workspace().grown_max() + g,
        );
        let size = self.config.hull_voxel_m;
        let leaves: f64 = (0..3)
            .map(|a| ((hi[a] - lo[a]) / size).ceil().max(1.0) + 1.0)
            .product();
        if leaves.is_nan() || leaves > ThetaHull::MAX_LEAVES {
            return Err(CheckerError::HullTooLarge {
                leaves,
                voxel_m: size,
                max: ThetaHull::MAX_LEAVES,
            });
        }
        Ok((lo, hi))
    }

    /// Rebuilds `scene.hull` from its images (after they were edited) with the same reach,
    /// when the checker's method is the θ-hull; removes it otherwise.
    ///
    /// # Errors
    ///
    /// As [`Checker::theta_hull_with_reach`].
    pub fn rebuild_hull(&self, scene: &mut Scene) -> Result<()> {
        let reach = scene.reach();
        let hull = match self.config.method {
            crate::Method::Hull => Some(Arc::new(self.theta_hull_with_reach(scene, reach)?)),
            crate::Method::Paper => None,
        };
        scene.set_hull(hull, reach);
        Ok(())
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

impl Checker {
    /// [`Checker::explain`] under the θ-hull: the links whose cover meets it, and the cameras
    /// in which the witness voxel's footprint touches obstacle pixels.
    pub(crate) fn explain_hull(
        &self,
        scene: &Scene,
        hull: &ThetaHull,
        verdict: crate::Verdict,
        scratch: &mut crate::QueryScratch,
    ) -> crate::CollisionReport {
        let Some(witness) = verdict.hull else {
            return crate::CollisionReport {
                verdict,
                cameras: Vec::new(),
                links: Vec::new(),
            };
        };
        let (lo, hi) = hull.grid().leaf_box(witness.voxel);
        let cameras = self
            .cameras()
            .iter()
            .zip(self.footprint_sets(scene, &lo, &hi))
            .filter(|(_, s)| *s == super::PixelSet::Obstacle)
            .map(|(c, _)| c.name().to_string())
            .collect();
        // The witness's link first, then every other link whose pieces meet the hull.
        let mut links = vec![witness.link];
        for k in 0..self.geometry.pieces().len() {
            let link = self.geometry.pieces()[k].link;
            if links.contains(&link) {
                continue;
            }
            let mut one = [k];
            if super::query::cover_hit(
                &self.cover,
                hull,
                &scratch.poses,
                None,
                &mut one,
                &mut scratch.hull,
            )
            .is_some()
            {
                links.push(link);
            }
        }
        crate::CollisionReport {
            verdict,
            cameras,
            links: links
                .into_iter()
                .map(|l| self.robot.links()[l].name.clone())
                .collect(),
        }
    }
}
