//! Camera coverage of the workspace box: which cameras see each voxel centre, and where the
//! predicate's guarantee holds.
//!
//! A point is *seen* by a camera when it lies at optical depth `>=` [`NEAR_PLANE`], projects
//! onto the image (`[-0.5, w − 0.5] × [-0.5, h − 0.5]`) onto a pixel that has a source after
//! rectification, and the segment from the optical centre to it meets no known static geometry
//! ([`StaticGeometry::hides`], the same definition the predicate's static-occlusion bound is
//! tested against).
//! A camera that does not see a point is, for an obstacle there, as good as occluded: it uses
//! up one of the θ cameras an obstacle may be masked in. So the guarantee ("a configuration
//! reported free does not intersect an obstacle masked in at most θ cameras") covers an
//! obstacle at a point only if at least C − θ cameras see it, and then the robot may hide it
//! in at most θ − (C − seen) further cameras. Where every camera sees a point the whole θ
//! budget is left for the robot.
//!
//! Voxel centres inside static geometry are *solid*: nothing can stand there, and they are left
//! out of every fraction.

use nalgebra::{Point3, Vector3};

use crate::camera::{Camera, NEAR_PLANE, Rectifier};
use crate::geometry::{PlacedShape, WorkspaceBox, box_corners};
use crate::occlusion::StaticGeometry;
use crate::{CheckerError, Result};

/// What one camera sees of the workspace.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraCoverage {
    /// The camera's name.
    pub name: String,
    /// Fraction of the (non-solid) voxel centres it sees.
    pub fraction: f64,
    /// Largest optical depth of a point of the workspace it sees (voxel centres and box
    /// corners), metres; 0 when it sees nothing.
    pub far_depth: f64,
    /// Size of one pixel at `far_depth` (fronto-parallel, the larger of `z / fx`, `z / fy`),
    /// metres.
    pub far_metres_per_pixel: f64,
}

/// The smallest object the cell is sure to detect, from the weakest camera's far side.
#[derive(Clone, Debug, PartialEq)]
pub struct SmallestObject {
    /// The weakest camera: the largest pixel footprint at its far side.
    pub camera: String,
    /// Its far depth, metres.
    pub far_depth: f64,
    /// One pixel at that depth, metres.
    pub metres_per_pixel: f64,
    /// Pixels across the object must span so that it covers whole pixels surviving noise
    /// suppression wherever it lies on the pixel grid.
    pub pixels: u32,
    /// `pixels × metres_per_pixel`, metres.
    pub size: f64,
}

/// Per-voxel camera coverage of the workspace box.
#[derive(Clone, Debug)]
pub struct Coverage {
    /// Lower corner of the (non-grown) workspace box.
    pub origin: Point3<f64>,
    /// Voxels along x, y, z.
    pub dims: [usize; 3],
    /// Voxel edge lengths along x, y, z (the box is tiled exactly).
    pub cell: Vector3<f64>,
    /// θ.
    pub theta: usize,
    /// Per camera, in camera order.
    pub cameras: Vec<CameraCoverage>,
    seen: Vec<u64>,
    solid: Vec<bool>,
    statics: Vec<bool>,
}

impl Coverage {
    /// Most cameras a coverage can describe (one bit each).
    pub const MAX_CAMERAS: usize = 64;

    /// Most voxels a coverage computes (2²⁴).
    pub const MAX_VOXELS: usize = 1 << 24;

    /// How many voxels of about `voxel` metres tile `workspace` (in floating point: the
    /// product of three large counts overflows an integer).
    pub fn voxel_count(workspace: &WorkspaceBox, voxel: f64) -> f64 {
        let extent = workspace.max - workspace.min;
        (0..3)
            .map(|k| (extent[k] / voxel).ceil().max(1.0))
            .product()
    }

    /// Voxel tests between two progress calls of [`compute_with_progress`](Self::compute_with_progress).
    pub const PROGRESS_STEP: usize = 1 << 14;

    /// Computes the coverage of `workspace` by `cameras` on voxels of about `voxel` metres
    /// (each axis tiled by `ceil(extent / voxel)` equal cells), with `occluders` the known
    /// static geometry. Errors: an invalid static shape, `voxel` not finite and positive, more than
    /// [`Coverage::MAX_CAMERAS`] or no cameras, θ ≥ C, or more than [`Coverage::MAX_VOXELS`].
    pub fn compute(
        cameras: &[Camera],
        workspace: &WorkspaceBox,
        theta: usize,
        voxel: f64,
        occluders: &[PlacedShape],
    ) -> Result<Coverage> {
        Self::compute_with_progress(cameras, workspace, theta, voxel, occluders, &mut |_, _| {})
    }

    /// [`compute`](Self::compute), calling `progress(done, total)` now and then (every
    /// [`Coverage::PROGRESS_STEP`] voxel tests and at the end; `total` is the number of voxels
    /// times one more than the cameras: the static-geometry pass, then one pass per camera).
    pub fn compute_with_progress(
        cameras: &[Camera],
        workspace: &WorkspaceBox,
        theta: usize,
        voxel: f64,
        occluders: &[PlacedShape],
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<Coverage> {
        if !(voxel.is_finite() && voxel > 0.0) {
            return Err(CheckerError::InvalidParameter {
                what: "voxel".into(),
                value: format!("{voxel:?}"),
                reason: "must be finite and > 0".into(),
            });
        }
        if cameras.is_empty() || cameras.len() > Self::MAX_CAMERAS {
            return Err(CheckerError::InvalidParameter {
                what: "cameras".into(),
                value: cameras.len().to_string(),
                reason: format!("coverage needs 1 to {} cameras", Self::MAX_CAMERAS),
            });
        }
        if theta >= cameras.len() {
            return Err(CheckerError::ThetaTooLarge {
                theta,
                cameras: cameras.len(),
            });
        }
        let extent = workspace.max - workspace.min;
        let dims: [usize; 3] =
            std::array::from_fn(|k| ((extent[k] / voxel).ceil() as usize).max(1));
        let count = Self::voxel_count(workspace, voxel);
        if count > Self::MAX_VOXELS as f64 {
            return Err(CheckerError::InvalidParameter {
                what: "voxel".into(),
                value: format!("{voxel:e}"),
                reason: format!(
                    "{count:.3e} voxels, at most {}; choose a larger voxel",
                    Self::MAX_VOXELS
                ),
            });
        }
        let total = dims.iter().product::<usize>();
        let cell = Vector3::new(
            extent.x / dims[0] as f64,
            extent.y / dims[1] as f64,
            extent.z / dims[2] as f64,
        );
        let statics = StaticGeometry::new(occluders)?;
        let mut cov = Coverage {
            origin: workspace.min,
            dims,
            cell,
            theta,
            cameras: Vec::with_capacity(cameras.len()),
            seen: vec![0; total],
            solid: vec![false; total],
            statics: vec![false; total],
        };
        let half = cell / 2.0;
        let steps = total * (cameras.len() + 1);
        let mut tick = |done: usize| {
            if done.is_multiple_of(Self::PROGRESS_STEP) || done == steps {
                progress(done, steps);
            }
        };
        for idx in 0..total {
            let p = cov.centre_of(idx);
            cov.solid[idx] = statics.is_solid(&p);
            cov.statics[idx] = cov.solid[idx] || statics.may_meet_box(&p, &half);
            tick(idx + 1);
        }
        let open = cov.solid.iter().filter(|s| !**s).count().max(1);
        for (bit, cam) in cameras.iter().enumerate() {
            let valid = Rectifier::new(cam);
            let centre = cam.center();
            let k = cam.intrinsics();
            let sees = |p: &Point3<f64>| -> Option<f64> {
                let z = (cam.optical_from_world() * p).z;
                let px = cam.project(p)?;
                if !k.contains(px.x, px.y) {
                    return None;
                }
                let (u, v) = (px.x.round().max(0.0) as u32, px.y.round().max(0.0) as u32);
                let (u, v) = (u.min(cam.width() - 1), v.min(cam.height() - 1));
                if !valid.valid().get(u, v) {
                    return None;
                }
                (!statics.hides(&centre, p)).then_some(z)
            };
            let mut far: f64 = 0.0;
            let mut count = 0usize;
            for idx in 0..total {
                tick((bit + 1) * total + idx + 1);
                if cov.solid[idx] {
                    continue;
                }
                if let Some(z) = sees(&cov.centre_of(idx)) {
                    cov.seen[idx] |= 1 << bit;
                    count += 1;
                    far = far.max(z);
                }
            }
            for c in box_corners(workspace.min, workspace.max) {
                let z = (cam.optical_from_world() * c).z;
                if z >= NEAR_PLANE && cam.project(&c).is_some_and(|px| k.contains(px.x, px.y)) {
                    far = far.max(z);
                }
            }
            cov.cameras.push(CameraCoverage {
                name: cam.name().into(),
                fraction: count as f64 / open as f64,
                far_depth: far,
                far_metres_per_pixel: far / k.fx.min(k.fy),
            });
        }
        Ok(cov)
    }

    /// Number of voxels.
    pub fn len(&self) -> usize {
        self.seen.len()
    }

    /// Whether there are no voxels (never, for a computed coverage).
    pub fn is_empty(&self) -> bool {
        self.seen.is_empty()
    }

    /// Flat index of voxel `(i, j, k)` (x fastest).
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        (k * self.dims[1] + j) * self.dims[0] + i
    }

    fn centre_of(&self, idx: usize) -> Point3<f64> {
        let i = idx % self.dims[0];
        let j = idx / self.dims[0] % self.dims[1];
        let k = idx / (self.dims[0] * self.dims[1]);
        self.centre(i, j, k)
    }

    /// World centre of voxel `(i, j, k)`.
    pub fn centre(&self, i: usize, j: usize, k: usize) -> Point3<f64> {
        self.origin
            + Vector3::new(
                (i as f64 + 0.5) * self.cell.x,
                (j as f64 + 0.5) * self.cell.y,
                (k as f64 + 0.5) * self.cell.z,
            )
    }

    /// The voxel containing world point `p`, if it lies in the box.
    pub fn voxel_of(&self, p: &Point3<f64>) -> Option<[usize; 3]> {
        let mut out = [0; 3];
        for a in 0..3 {
            let t = (p[a] - self.origin[a]) / self.cell[a];
            if !(t >= 0.0 && t <= self.dims[a] as f64) {
                return None;
            }
            out[a] = (t as usize).min(self.dims[a] - 1);
        }
        Some(out)
    }

    /// Whether voxel `idx`'s centre lies inside static geometry.
    pub fn is_solid(&self, idx: usize) -> bool {
        self.solid[idx]
    }

    /// Whether voxel `idx` may meet a static object (its convex container; for pictures that
    /// outline the objects: a voxel that does is always marked, one near an object's edge may
    /// be too).
    pub fn meets_static(&self, idx: usize) -> bool {
        self.statics[idx]
    }

    /// Whether camera `cam` sees voxel `idx`'s centre.
    pub fn is_seen_by(&self, idx: usize, cam: usize) -> bool {
        self.seen[idx] >> cam & 1 == 1
    }

    /// How many cameras see voxel `idx`'s centre.
    pub fn count(&self, idx: usize) -> usize {
        self.seen[idx].count_ones() as usize
    }

    /// C − θ: cameras that must see a point for the guarantee to cover it.
    pub fn needed(&self) -> usize {
        self.cameras.len() - self.theta
    }

    /// Whether the guarantee covers voxel `idx` (solid voxels count as covered: nothing can be
    /// there).
    pub fn guaranteed(&self, idx: usize) -> bool {
        self.solid[idx] || self.count(idx) >= self.needed()
    }

    /// Fraction of the non-solid voxels the guarantee covers.
    pub fn guaranteed_fraction(&self) -> f64 {
        self.open_fraction(|c| c >= self.needed())
    }

    /// Fraction of the non-solid voxels every camera sees (θ left whole for the robot).
    pub fn full_fraction(&self) -> f64 {
        self.open_fraction(|c| c == self.cameras.len())
    }

    fn open_fraction(&self, f: impl Fn(usize) -> bool) -> f64 {
        let (mut n, mut hit) = (0usize, 0usize);
        for idx in 0..self.len() {
            if !self.solid[idx] {
                n += 1;
                hit += usize::from(f(self.count(idx)));
            }
        }
        if n == 0 { 1.0 } else { hit as f64 / n as f64 }
    }

    /// Number of non-solid voxels seen by exactly 0, 1, …, C cameras.
    pub fn histogram(&self) -> Vec<usize> {
        let mut h = vec![0; self.cameras.len() + 1];
        for idx in 0..self.len() {
            if !self.solid[idx] {
                h[self.count(idx)] += 1;
            }
        }
        h
    }

    /// Number of non-solid voxels where the guarantee fails.
    pub fn failing(&self) -> usize {
        (0..self.len()).filter(|&i| !self.guaranteed(i)).count()
    }

    /// The world box spanned by the voxels where the guarantee fails (their cells, not just
    /// centres); `None` when it holds everywhere.
    pub fn failing_bounds(&self) -> Option<(Point3<f64>, Point3<f64>)> {
        let mut lo = [usize::MAX; 3];
        let mut hi = [0usize; 3];
        let mut any = false;
        for idx in (0..self.len()).filter(|&i| !self.guaranteed(i)) {
            let v = [
                idx % self.dims[0],
                idx / self.dims[0] % self.dims[1],
                idx / (self.dims[0] * self.dims[1]),
            ];
            for a in 0..3 {
                lo[a] = lo[a].min(v[a]);
                hi[a] = hi[a].max(v[a] + 1);
            }
            any = true;
        }
        any.then(|| {
            let at = |v: [usize; 3]| {
                Point3::new(
                    self.origin.x + v[0] as f64 * self.cell.x,
                    self.origin.y + v[1] as f64 * self.cell.y,
                    self.origin.z + v[2] as f64 * self.cell.z,
                )
            };
            (at(lo), at(hi))
        })
    }

    /// The smallest object every camera is sure to see, judged in the weakest camera (largest
    /// pixel at its far side): it must span `2 + 2 · opening_px` pixels (any span of `s`
    /// pixel widths covers at least `⌊s⌋ − 1` whole pixels wherever it lies, and an opening
    /// of radius r keeps only blobs containing a (2r+1)² square), and enough that the whole
    /// pixels it covers reach `min_blob_px`. `None` when no camera sees anything.
    pub fn smallest_object(&self, opening_px: u32, min_blob_px: u32) -> Option<SmallestObject> {
        // The first of equally weak cameras, in camera order.
        let weakest = self.cameras.iter().filter(|c| c.far_depth > 0.0).fold(
            None,
            |best: Option<&CameraCoverage>, c| match best {
                Some(b) if b.far_metres_per_pixel >= c.far_metres_per_pixel => Some(b),
                _ => Some(c),
            },
        )?;
        let blob_side = (min_blob_px as f64).sqrt().ceil() as u32 + 1;
        let pixels = (2 + 2 * opening_px).max(blob_side);
        Some(SmallestObject {
            camera: weakest.name.clone(),
            far_depth: weakest.far_depth,
            metres_per_pixel: weakest.far_metres_per_pixel,
            pixels,
            size: pixels as f64 * weakest.far_metres_per_pixel,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Intrinsics;
    use crate::geometry::{Shape, unit_box};
    use nalgebra::Isometry3;

    fn camera(name: &str, position: [f64; 3], target: [f64; 3]) -> Camera {
        let pose = Camera::pose_look_at(position, target, [0.0, 0.0, 1.0]).unwrap();
        Camera::new(name, Intrinsics::centred(300.0, 320, 240), None, pose).unwrap()
    }

    #[test]
    fn voxel_counts_too_large_to_multiply_are_refused() {
        let cams = [
            camera("a", [4.0, 0.0, 2.0], [0.0, 0.0, 0.5]),
            camera("b", [0.0, 4.0, 2.0], [0.0, 0.0, 0.5]),
        ];
        // 2²² voxels per axis: 2⁶⁶ in all, which wraps to 0 as a 64-bit product.
        let voxel = 1.0 / (1u64 << 22) as f64;
        match Coverage::compute(&cams, &unit_box(), 1, voxel, &[]) {
            Err(CheckerError::InvalidParameter { what, reason, .. }) => {
                assert_eq!(what, "voxel");
                assert!(reason.contains("e19"), "{reason}");
            }
            other => panic!("{:?}", other.map(|c| c.dims)),
        }
    }

    #[test]
    fn two_cameras_seeing_everything() {
        let cams = [
            camera("a", [4.0, 0.0, 2.0], [0.0, 0.0, 0.5]),
            camera("b", [0.0, 4.0, 2.0], [0.0, 0.0, 0.5]),
        ];
        let c = Coverage::compute(&cams, &unit_box(), 1, 0.1, &[]).unwrap();
        assert_eq!(c.dims, [10, 10, 10]);
        assert_eq!(c.histogram(), vec![0, 0, 1000]);
        assert_eq!(c.guaranteed_fraction(), 1.0);
        assert_eq!(c.full_fraction(), 1.0);
        assert!(c.failing_bounds().is_none());
        // Far side of camera a: the corners (-0.5, ±0.5, 0) at optical depth 21 / √18.25 ≈ 4.92 m.
        let a = &c.cameras[0];
        assert!(a.far_depth > 4.8 && a.far_depth < 5.0, "{a:?}");
        assert!((a.far_metres_per_pixel - a.far_depth / 300.0).abs() < 1e-12);
        let s = c.smallest_object(0, 0).unwrap();
        assert_eq!(s.pixels, 2);
        // The weakest camera is the one with the larger far-side pixel.
        let weak = if c.cameras[0].far_metres_per_pixel >= c.cameras[1].far_metres_per_pixel {
            "a"
        } else {
            "b"
        };
        assert_eq!(s.camera, weak);
        assert!((s.size - 2.0 * s.metres_per_pixel).abs() < 1e-12);
        assert_eq!(c.smallest_object(1, 0).unwrap().pixels, 4);
        assert_eq!(c.smallest_object(0, 20).unwrap().pixels, 6);
    }

    #[test]
    fn progress_counts_every_pass_to_the_end() {
        let cams = [
            camera("a", [4.0, 0.0, 2.0], [0.0, 0.0, 0.5]),
            camera("b", [0.0, 4.0, 2.0], [0.0, 0.0, 0.5]),
        ];
        let mut calls = Vec::new();
        // About 40 x 40 x 40 voxels, three passes.
        let c = Coverage::compute_with_progress(&cams, &unit_box(), 1, 0.025, &[], &mut |d, n| {
            calls.push((d, n))
        })
        .unwrap();
        let steps = 3 * c.len();
        assert_eq!(calls.last(), Some(&(steps, steps)));
        assert_eq!(calls.len(), steps.div_ceil(Coverage::PROGRESS_STEP));
        assert!(calls.windows(2).all(|w| w[0].0 < w[1].0));
        let plain = Coverage::compute(&cams, &unit_box(), 1, 0.025, &[]).unwrap();
        assert_eq!(c.seen, plain.seen);
    }

    #[test]
    fn a_camera_turned_away_leaves_the_guarantee_where_the_other_sees_alone() {
        // θ = 0: both cameras must see a point. Camera b looks past the box's +x side.
        let cams = [
            camera("a", [4.0, 0.0, 2.0], [0.0, 0.0, 0.5]),
            camera("b", [0.0, 4.0, 2.0], [2.5, 0.0, 0.5]),
        ];
        let c = Coverage::compute(&cams, &unit_box(), 0, 0.1, &[]).unwrap();
        let b = &c.cameras[1];
        assert!(b.fraction > 0.05 && b.fraction < 0.95, "{b:?}");
        assert_eq!(c.cameras[0].fraction, 1.0);
        assert!((c.guaranteed_fraction() - b.fraction).abs() < 1e-12);
        for idx in 0..c.len() {
            let p = c.centre_of(idx);
            let px = cams[1].project(&p);
            let inside = px.is_some_and(|px| cams[1].intrinsics().contains(px.x, px.y));
            assert_eq!(c.is_seen_by(idx, 1), inside, "{p:?}");
            assert_eq!(c.guaranteed(idx), inside);
        }
        let (lo, hi) = c.failing_bounds().unwrap();
        // The unseen part is towards -x (the camera looks towards +x).
        assert!((lo.x + 0.5).abs() < 1e-9 && hi.x < 0.5, "{lo:?} {hi:?}");
        // With θ = 1 one camera is enough.
        let c1 = Coverage::compute(&cams, &unit_box(), 1, 0.1, &[]).unwrap();
        assert_eq!(c1.guaranteed_fraction(), 1.0);
        assert!(c1.full_fraction() < 1.0);
    }

    #[test]
    fn static_geometry_occludes_and_is_solid() {
        let cams = [
            camera("a", [4.0, 0.0, 0.5], [0.0, 0.0, 0.5]),
            camera("b", [0.0, 4.0, 2.0], [0.0, 0.0, 0.5]),
        ];
        // A wall between camera a and the box's -x half.
        let wall = PlacedShape {
            shape: Shape::Box {
                size: Vector3::new(0.05, 2.0, 2.0),
            },
            origin: Isometry3::translation(0.35, 0.0, 0.5),
        };
        let c = Coverage::compute(&cams, &unit_box(), 1, 0.1, &[wall]).unwrap();
        let behind = c.voxel_of(&Point3::new(-0.25, 0.05, 0.45)).unwrap();
        let front = c.voxel_of(&Point3::new(0.45, 0.05, 0.45)).unwrap();
        let inside = c.voxel_of(&Point3::new(0.35, 0.05, 0.45)).unwrap();
        let [b, f, s] = [behind, front, inside].map(|[i, j, k]| c.index(i, j, k));
        assert!(!c.is_seen_by(b, 0) && c.is_seen_by(b, 1));
        assert!(c.is_seen_by(f, 0));
        assert!(c.is_solid(s) && c.guaranteed(s));
        assert_eq!(c.histogram().iter().sum::<usize>(), c.len() - 10 * 10);
        assert!(c.cameras[0].fraction < 0.9);
    }

    #[test]
    fn bad_parameters_are_errors() {
        let cams = [camera("a", [4.0, 0.0, 2.0], [0.0, 0.0, 0.5])];
        assert!(Coverage::compute(&cams, &unit_box(), 0, 0.0, &[]).is_err());
        assert!(Coverage::compute(&cams, &unit_box(), 1, 0.1, &[]).is_err());
        assert!(Coverage::compute(&[], &unit_box(), 0, 0.1, &[]).is_err());
        assert!(Coverage::compute(&cams, &unit_box(), 0, 1e-4, &[]).is_err());
    }
}
