//! The θ-hull point by point: the brute-force reference every fast path is tested against.

use nalgebra::Point3;

use crate::Checker;
use crate::scene::{Scene, SceneCamera};

/// Where a 3-D point's image lies in one camera.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PixelSet {
    /// An obstacle pixel (O), or the camera is untrusted (an obstacle everywhere).
    Obstacle,
    /// A robot pixel (R) that is not an obstacle pixel.
    Robot,
    /// Outside the image, behind the near plane, an invalid or noise-removed pixel, or hidden
    /// by static geometry (U).
    Unseen,
    /// A pixel the camera vouches is empty at this point.
    Free,
}

impl PixelSet {
    /// `"O"`, `"R"`, `"U"` or `"free"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            PixelSet::Obstacle => "O",
            PixelSet::Robot => "R",
            PixelSet::Unseen => "U",
            PixelSet::Free => "free",
        }
    }
}

/// Whether camera `sc` counts as seeing an obstacle everywhere (its obstacle pixels fill it).
pub(crate) fn everywhere(sc: &SceneCamera) -> bool {
    sc.obstacle.count() == sc.obstacle.width() as usize * sc.obstacle.height() as usize
}

impl Checker {
    /// Where `x`'s image lies in each camera of `scene` (exact: the pixel `x` projects to, and
    /// the exact static-occlusion test).
    pub fn pixel_sets(&self, scene: &Scene, x: &Point3<f64>) -> Vec<PixelSet> {
        self.cameras
            .iter()
            .zip(&scene.cameras)
            .map(|(cam, sc)| {
                if everywhere(sc) {
                    return PixelSet::Obstacle;
                }
                let Some(p) = cam.project(x) else {
                    return PixelSet::Unseen;
                };
                let (u, v) = ((p.x + 0.5).floor(), (p.y + 0.5).floor());
                let (w, h) = (f64::from(cam.width()), f64::from(cam.height()));
                if !(u >= 0.0 && v >= 0.0 && u < w && v < h) {
                    return PixelSet::Unseen;
                }
                let (u, v) = (u as u32, v as u32);
                if sc.obstacle.get(u, v) {
                    PixelSet::Obstacle
                } else if sc.robot.get(u, v) {
                    PixelSet::Robot
                } else if sc.pseudo_or_unseen.get(u, v) || self.statics.hides(&cam.center(), x) {
                    PixelSet::Unseen
                } else {
                    PixelSet::Free
                }
            })
            .collect()
    }

    /// Whether `x` lies in the θ-hull of `scene` by its definition (no voxels, no tolerance):
    /// inside the grown workspace box, no camera vouches it empty, and at least C − θ cameras
    /// see an obstacle pixel there. The reference the voxel hull is tested against.
    pub fn in_theta_hull(&self, scene: &Scene, x: &Point3<f64>) -> bool {
        if !self.workspace.contains_grown(x, 0.0) {
            return false;
        }
        let sets = self.pixel_sets(scene, x);
        let needed = self.config.needed(self.cameras.len());
        !sets.contains(&PixelSet::Free)
            && sets.iter().filter(|s| **s == PixelSet::Obstacle).count() >= needed
    }
}
