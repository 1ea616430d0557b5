//! The θ-hull point by point: the brute-force reference every fast path is tested against.

use nalgebra::Point3;

use crate::Checker;
use crate::camera::Camera;
use crate::mask::Mask;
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
    sc.obstacle().count() == sc.obstacle().width() as usize * sc.obstacle().height() as usize
}

impl Checker {
    /// Per camera of `scene`: [`PixelSet::Obstacle`] where it sees an obstacle everywhere,
    /// else the first of O, R, U that the footprint touches (`touches(mask)`; `unseen()` adds
    /// points the camera cannot vouch for beyond the pseudo-obstacle/unseen pixels), or
    /// [`PixelSet::Free`]. `None` from `footprint` (not in front, say) is unseen.
    fn sets_by_priority<F, T, U>(&self, scene: &Scene, mut footprint: F) -> Vec<PixelSet>
    where
        F: FnMut(usize, &Camera) -> Option<(T, U)>,
        T: Fn(&Mask) -> bool,
        U: FnOnce() -> bool,
    {
        self.cameras()
            .iter()
            .zip(scene.cameras())
            .enumerate()
            .map(|(k, (cam, sc))| {
                if everywhere(sc) {
                    return PixelSet::Obstacle;
                }
                let Some((touches, unseen)) = footprint(k, cam) else {
                    return PixelSet::Unseen;
                };
                if touches(sc.obstacle()) {
                    PixelSet::Obstacle
                } else if touches(sc.robot()) {
                    PixelSet::Robot
                } else if touches(sc.pseudo_or_unseen()) || unseen() {
                    PixelSet::Unseen
                } else {
                    PixelSet::Free
                }
            })
            .collect()
    }
}

impl Checker {
    /// Where `x`'s image lies in each camera of `scene` (exact: the pixel `x` projects to, and
    /// the exact static-occlusion test). A point inside static geometry is not hidden by it:
    /// no obstacle can be there (scenarios refuse obstacles reaching into static objects), and
    /// the static-occlusion bound is proven only for points outside them.
    pub fn pixel_sets(&self, scene: &Scene, x: &Point3<f64>) -> Vec<PixelSet> {
        self.sets_by_priority(scene, |_, cam| {
            let p = cam.project(x)?;
            let (u, v) = ((p.x + 0.5).floor(), (p.y + 0.5).floor());
            let (w, h) = (f64::from(cam.width()), f64::from(cam.height()));
            if !(u >= 0.0 && v >= 0.0 && u < w && v < h) {
                return None;
            }
            let (u, v) = (u as u32, v as u32);
            let centre = cam.center();
            let hidden = move || self.statics.hides(&centre, x) && !self.statics.is_solid(x);
            Some((move |m: &Mask| m.get(u, v), hidden))
        })
    }

    /// Whether `x` lies in the θ-hull of `scene` by its definition (no voxels, no tolerance):
    /// inside the grown workspace box, no camera vouches it empty, and at least C − θ cameras
    /// see an obstacle pixel there. The reference the voxel hull is tested against.
    pub fn in_theta_hull(&self, scene: &Scene, x: &Point3<f64>) -> bool {
        if !self.workspace().contains_grown(x, 0.0) {
            return false;
        }
        let sets = self.pixel_sets(scene, x);
        let needed = self.config.min_obstacle_cameras(self.cameras().len());
        !sets.contains(&PixelSet::Free)
            && sets.iter().filter(|s| **s == PixelSet::Obstacle).count() >= needed
    }
}

impl Checker {
    /// Whether `x` lies in the θ-hull with the pixel tolerance, point by point: inside the
    /// grown box, every camera's footprint of the point (its pixel grown by the hull tolerance)
    /// touches O, R or U, or static geometry hides the point there, and at least C − θ touch O.
    /// What the voxels, refined or not, must keep (the reference of the refined queries).
    pub fn in_tolerance_hull(&self, scene: &Scene, x: &Point3<f64>) -> bool {
        if !self.workspace().contains_grown(x, 0.0) {
            return false;
        }
        let exact = self.pixel_sets(scene, x);
        let mut obstacle = 0;
        for (g, e) in self.footprint_sets(scene, x, x).iter().zip(&exact) {
            match (g, e) {
                (PixelSet::Free, PixelSet::Unseen) => {}
                (PixelSet::Free, _) => return false,
                (PixelSet::Obstacle, _) => obstacle += 1,
                _ => {}
            }
        }
        obstacle >= self.config.min_obstacle_cameras(self.cameras().len())
    }
}

/// The pixels `x0, y0, x1, y1` (inclusive, not clipped to the image) touched by the rectangle
/// of the images of the corners of the box `[lo, hi]` grown by `grow` pixels; `None` when a
/// corner is not in front of the near plane.
fn pixel_rect(cam: &Camera, lo: &Point3<f64>, hi: &Point3<f64>, grow: f64) -> Option<[f64; 4]> {
    let mut r = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for s in 0..8u32 {
        let c = Point3::new(
            if s & 1 == 1 { hi.x } else { lo.x },
            if s & 2 == 2 { hi.y } else { lo.y },
            if s & 4 == 4 { hi.z } else { lo.z },
        );
        let p = cam.project(&c)?;
        r = [r[0].min(p.x), r[1].min(p.y), r[2].max(p.x), r[3].max(p.y)];
    }
    let px = |u: f64| (u + 0.5).floor();
    Some([
        px(r[0] - grow),
        px(r[1] - grow),
        px(r[2] + grow),
        px(r[3] + grow),
    ])
}

impl Checker {
    /// Per camera, what the footprint of the box `[lo, hi]` (its corners' image rectangle grown
    /// by the hull tolerance and by the camera's lag, [`Scene::lags`]) touches, by priority:
    /// an obstacle pixel, a robot pixel, a pixel or point the camera cannot vouch for, or
    /// nothing; an obstacle for a camera whose lag has no finite image bound. For a hull voxel
    /// this says why it is kept: every camera touches one of the first three, at least C − θ
    /// an obstacle pixel.
    pub fn footprint_sets(
        &self,
        scene: &Scene,
        lo: &Point3<f64>,
        hi: &Point3<f64>,
    ) -> Vec<PixelSet> {
        let tol = self.config.hull_tolerance() + 1e-6;
        let lag_px: Vec<Option<f64>> = (0..self.cameras().len())
            .map(|k| self.lag_px(k, scene.lags()[k], scene.reach()))
            .collect();
        let mut sets = self.sets_by_priority(scene, |k, cam| {
            let tol = tol + lag_px[k]?;
            let [x0, y0, x1, y1] = pixel_rect(cam, lo, hi, tol)?;
            let (w, h) = (f64::from(cam.width()), f64::from(cam.height()));
            let outside = !(x0 >= 0.0 && y0 >= 0.0 && x1 <= w - 1.0 && y1 <= h - 1.0);
            let (x0, x1) = (x0.max(0.0) as u32, x1.min(w - 1.0).max(0.0) as u32);
            let (y0, y1) = (y0.max(0.0) as u32, y1.min(h - 1.0).max(0.0) as u32);
            let any = move |m: &Mask| (y0..=y1).any(|y| m.any_in_span(y, x0, x1));
            Some((any, move || outside))
        });
        for (s, l) in sets.iter_mut().zip(&lag_px) {
            if l.is_none() {
                *s = PixelSet::Obstacle;
            }
        }
        sets
    }
}

impl Checker {
    /// The image of the scene's θ-hull in camera `cam`, dilated by its reach: every pixel the
    /// rectangle of some occupied voxel's corner images (the voxel grown by the reach) touches,
    /// clipped to the image — what argus believes may be occupied, as that camera sees it.
    /// `None` without a hull; voxels reaching the near plane are left out of the picture.
    pub fn hull_image(&self, scene: &Scene, cam: usize) -> Option<crate::mask::Mask> {
        let hull = scene.hull()?;
        let c = self.cameras().get(cam)?;
        let (w, h) = (c.width(), c.height());
        let mut m = crate::mask::Mask::new(w, h);
        let g = nalgebra::Vector3::repeat(hull.reach());
        for leaf in hull.grid().leaves() {
            let (lo, hi) = hull.grid().leaf_box(leaf);
            let Some([x0, y0, x1, y1]) = pixel_rect(c, &(lo - g), &(hi + g), 0.0) else {
                continue;
            };
            let (x0, y0) = (x0.max(0.0), y0.max(0.0));
            let (x1, y1) = (x1.min(f64::from(w) - 1.0), y1.min(f64::from(h) - 1.0));
            if x0 > x1 || y0 > y1 {
                continue;
            }
            for y in y0 as u32..=y1 as u32 {
                m.set_span(y, x0 as u32, x1 as u32);
            }
        }
        m.update_bbox();
        Some(m)
    }
}
