//! Scene building (**masks become the scene**): from raw frames or foreground masks and the
//! joint state, the per-camera robot images, obstacle pixels and (paper's method)
//! pseudo-obstacles, then the θ-hull.

use image::RgbImage;
use rayon::prelude::*;

use crate::config::Method;
use crate::mask::Mask;
use crate::scene::{Scene, SceneCamera};
use crate::{CheckerError, Result};

use super::Checker;

impl Checker {
    /// Builds the scene images from raw current frames (one per camera, in camera order) taken
    /// at joint state `current`.
    pub fn scene(&self, frames: &[RgbImage], current: &[f64]) -> Result<Scene> {
        if frames.len() != self.cameras().len() {
            return Err(CheckerError::CameraCountMismatch {
                what: "current frames".into(),
                given: frames.len(),
                cameras: self.cameras().len(),
            });
        }
        let (fg, removed): (Vec<Mask>, Vec<Mask>) = (0..frames.len())
            .into_par_iter()
            .map(|k| self.foreground_and_removed(k, &frames[k]))
            .collect::<Result<Vec<_>>>()?
            .into_iter()
            .unzip();
        let mut scene = self.scene_from_parts(fg, Some(removed), current, &[], &[])?;
        self.rebuild_hull(&mut scene)?;
        Ok(scene)
    }

    /// Builds the scene images from foreground masks (one per camera) at joint state `current`.
    pub fn scene_from_foreground(&self, foreground: Vec<Mask>, current: &[f64]) -> Result<Scene> {
        let mut scene = self.scene_from_parts(foreground, None, current, &[], &[])?;
        self.rebuild_hull(&mut scene)?;
        Ok(scene)
    }

    /// The scene from foreground masks and, optionally, the pixels noise suppression removed,
    /// without its θ-hull (callers edit the images, then [`Checker::rebuild_hull`]).
    /// Camera `k`'s robot image is drawn at `joints[k]` (its capture's joint state; missing
    /// entries: `current`). Cameras flagged in `untrusted` (missing entries: trusted) vouch for
    /// nothing: their objects count as everywhere in the reconstruction and every pixel as
    /// obstacle and pseudo-obstacle in the scene.
    pub(crate) fn scene_from_parts(
        &self,
        foreground: Vec<Mask>,
        removed: Option<Vec<Mask>>,
        current: &[f64],
        joints: &[&[f64]],
        untrusted: &[bool],
    ) -> Result<Scene> {
        let untrusted_at = |k: usize| untrusted.get(k).copied().unwrap_or(false);
        if foreground.len() != self.cameras().len() {
            return Err(CheckerError::CameraCountMismatch {
                what: "foreground masks".into(),
                given: foreground.len(),
                cameras: self.cameras().len(),
            });
        }
        for (f, c) in foreground.iter().zip(self.cameras()) {
            c.check_size("foreground mask", (f.width(), f.height()))?;
        }
        self.robot.validate_config(current)?;
        let at = |k: usize| joints.get(k).copied().unwrap_or(current);
        for k in 0..self.cameras().len() {
            self.robot.validate_config(at(k))?;
        }
        let robot: Vec<Mask> = (0..self.cameras().len())
            .into_par_iter()
            .map(|k| self.robot_image_unchecked(k, at(k)))
            .collect();
        // The θ-hull needs no reconstruction: every robot pixel counts as possibly hiding an
        // obstacle (the trivially conservative pseudo-obstacle set, which is also what growth
        // between frames spreads).
        let pseudo = if self.config.method == Method::Hull {
            robot.clone()
        } else {
            let objects: Vec<Mask> = foreground
                .iter()
                .zip(&robot)
                .enumerate()
                .map(|(k, (f, r))| {
                    if untrusted_at(k) {
                        return Mask::full(f.width(), f.height());
                    }
                    let mut o = f.clone();
                    o.and_not_assign(r);
                    o
                })
                .collect();
            self.reconstructor().pseudo_obstacles(
                self.cameras(),
                self.depth_maps(),
                &robot,
                &objects,
                self.config.min_obstacle_cameras(self.cameras().len()),
            )
        };
        let cameras = foreground
            .into_iter()
            .zip(robot)
            .zip(pseudo)
            .enumerate()
            .map(|(k, ((f, r), p))| {
                if untrusted_at(k) {
                    return SceneCamera::untrusted(r);
                }
                match removed
                    .as_ref()
                    .map(|m| &m[k])
                    .filter(|m| m.bbox().is_some())
                {
                    None => SceneCamera::new(f, r, p, self.rig.unseen(k)),
                    Some(gone) => {
                        let mut unseen = self.rig.unseen(k).clone();
                        unseen.or_assign(gone);
                        SceneCamera::new(f, r, p, &unseen)
                    }
                }
            })
            .collect();
        Ok(Scene::new(cameras, current.to_vec()))
    }

    /// The robot image of camera `cam` at `q`, dilated by the robot margin.
    pub fn robot_image(&self, cam: usize, q: &[f64]) -> Result<Mask> {
        self.robot.validate_config(q)?;
        Ok(self.robot_image_unchecked(cam, q))
    }

    fn robot_image_unchecked(&self, cam: usize, q: &[f64]) -> Mask {
        let mut poses = Vec::new();
        self.robot.link_poses(q, &mut poses);
        let mut s = self.image_geometry.scratch();
        let half = self.config.robot_half_px();
        // Exact hulls: a larger image would turn obstacle pixels next to the robot into robot
        // pixels (masked) and weaken the θ assumption.
        self.image_geometry
            .mask(&self.cameras()[cam], &poses, half, &mut s)
            .0
    }
}
