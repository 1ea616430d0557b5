//! Pinhole intrinsics, the calibrated [`Camera`], projection, back-projection and poses.
//!
//! Conventions: SI units; the world is right-handed with z up; pixels follow OpenCV (origin
//! top-left, u right, v down, pixel centres at integer coordinates). A camera's pose is the
//! `world_from_optical` isometry; the optical frame has z forward, x right and y down.
//!
//! All geometry downstream of image rectification uses the *rectified* pinhole camera: the same
//! intrinsics without distortion. Distortion is only used to map between raw and rectified
//! pixels ([`Camera::distorted_pixel`], [`Camera::undistorted_pixel`]).

use nalgebra::{
    Isometry3, Matrix3, Point2, Point3, Quaternion, Rotation3, Translation3, UnitQuaternion,
    Vector3,
};

use super::distortion::Distortion;
use crate::{CheckerError, Result};

/// Metres: points whose optical z is below this are "behind or at" the camera.
pub const NEAR_PLANE: f64 = 0.01;

/// Pinhole intrinsics (no skew) and image size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Intrinsics {
    /// Focal length along u, pixels.
    pub fx: f64,
    /// Focal length along v, pixels.
    pub fy: f64,
    /// Principal point u, pixels.
    pub cx: f64,
    /// Principal point v, pixels.
    pub cy: f64,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
}

impl Intrinsics {
    /// Square pixels of focal length `f` (pixels) with the principal point at the image
    /// centre, `((width − 1) / 2, (height − 1) / 2)`.
    pub fn centred(f: f64, width: u32, height: u32) -> Self {
        Intrinsics {
            fx: f,
            fy: f,
            cx: (f64::from(width) - 1.0) / 2.0,
            cy: (f64::from(height) - 1.0) / 2.0,
            width,
            height,
        }
    }

    /// The camera matrix `K`.
    pub fn k(&self) -> Matrix3<f64> {
        Matrix3::new(self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0)
    }

    /// The inverse camera matrix `K⁻¹` (closed form).
    pub fn k_inverse(&self) -> Matrix3<f64> {
        Matrix3::new(
            1.0 / self.fx,
            0.0,
            -self.cx / self.fx,
            0.0,
            1.0 / self.fy,
            -self.cy / self.fy,
            0.0,
            0.0,
            1.0,
        )
    }

    /// Pixel `(u, v)` to normalized coordinates `((u - cx) / fx, (v - cy) / fy)`.
    #[inline]
    pub fn normalize(&self, u: f64, v: f64) -> (f64, f64) {
        ((u - self.cx) / self.fx, (v - self.cy) / self.fy)
    }

    /// Normalized coordinates to the pixel `(fx x + cx, fy y + cy)`.
    #[inline]
    pub fn denormalize(&self, x: f64, y: f64) -> Point2<f64> {
        Point2::new(self.fx * x + self.cx, self.fy * y + self.cy)
    }

    /// Whether `(u, v)` lies on the image: `[-0.5, width - 0.5] x [-0.5, height - 0.5]`.
    #[inline]
    pub fn contains(&self, u: f64, v: f64) -> bool {
        u >= -0.5 && u <= self.width as f64 - 0.5 && v >= -0.5 && v <= self.height as f64 - 0.5
    }
}

/// A calibrated camera: name, intrinsics, optional lens distortion and pose.
///
/// Build it with [`Camera::new`], which validates the parameters. Both pose directions are
/// cached.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// The camera's name, used in error messages.
    pub name: String,
    /// Pinhole intrinsics of the raw and of the rectified image (they share `K`).
    pub intrinsics: Intrinsics,
    /// Lens distortion of the raw image; `None` for an ideal pinhole camera.
    pub distortion: Option<Distortion>,
    world_from_optical: Isometry3<f64>,
    optical_from_world: Isometry3<f64>,
    rectified_from: Option<RawSource>,
}

/// The raw camera a rectified stream was made from (ROS `image_proc`): which rectified pixels
/// had a raw source, and so show the scene rather than the black fill.
#[derive(Clone, Debug, PartialEq)]
pub struct RawSource {
    /// Intrinsics (and size) of the raw images.
    pub intrinsics: Intrinsics,
    /// Their distortion.
    pub distortion: Option<Distortion>,
    /// `R`: rectified-frame coordinates of a raw optical-frame vector (`X_rect = R X_raw`).
    pub rotation: Rotation3<f64>,
}

fn invalid(what: String, value: impl std::fmt::Display, reason: &str) -> CheckerError {
    CheckerError::InvalidParameter {
        what,
        value: value.to_string(),
        reason: reason.into(),
    }
}

fn finite3(what: &str, v: [f64; 3]) -> Result<()> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(invalid(what.into(), format!("{v:?}"), "must be finite"))
    }
}

impl Camera {
    /// Widest or tallest image a camera may have, pixels (real cameras: up to about 14 000).
    pub const MAX_SIDE: u32 = 16_384;

    /// Most pixels a camera may have (64 MP; real cameras: 12 MP and more fit). Every image
    /// of a camera (rectification maps, masks, tables) is allocated at this size.
    pub const MAX_PIXELS: u64 = 64_000_000;

    /// Validates and builds a camera.
    ///
    /// `fx`, `fy` must be finite and positive, `cx`, `cy` finite, `width`, `height` positive
    /// and within [`Camera::MAX_SIDE`] and [`Camera::MAX_PIXELS`], distortion coefficients finite and the pose finite; otherwise
    /// [`CheckerError::InvalidParameter`] names the parameter, e.g. `camera 'cam0' fx`.
    pub fn new(
        name: impl Into<String>,
        intrinsics: Intrinsics,
        distortion: Option<Distortion>,
        world_from_optical: Isometry3<f64>,
    ) -> Result<Self> {
        let name = name.into();
        let what = |p: &str| format!("camera '{name}' {p}");
        let i = &intrinsics;
        for (p, value) in [("fx", i.fx), ("fy", i.fy)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(invalid(
                    what(p),
                    format!("{value:?}"),
                    "must be finite and > 0",
                ));
            }
        }
        for (p, value) in [("cx", i.cx), ("cy", i.cy)] {
            if !value.is_finite() {
                return Err(invalid(what(p), format!("{value:?}"), "must be finite"));
            }
        }
        for (p, value) in [("width", i.width), ("height", i.height)] {
            if value == 0 {
                return Err(invalid(what(p), value, "must be > 0"));
            }
            if value > Self::MAX_SIDE {
                return Err(invalid(
                    what(p),
                    value,
                    &format!("at most {} pixels", Self::MAX_SIDE),
                ));
            }
        }
        let pixels = u64::from(i.width) * u64::from(i.height);
        if pixels > Self::MAX_PIXELS {
            return Err(invalid(
                what("width × height"),
                pixels,
                &format!("at most {} pixels (64 MP)", Self::MAX_PIXELS),
            ));
        }
        if let Some(d) = &distortion {
            for (p, value) in d.coefficients() {
                if !value.is_finite() {
                    return Err(invalid(what(p), format!("{value:?}"), "must be finite"));
                }
            }
        }
        let q = world_from_optical.rotation.quaternion();
        let t = world_from_optical.translation.vector;
        let finite = q.coords.iter().chain(t.iter()).all(|c| c.is_finite());
        if !finite || (q.norm() - 1.0).abs() > 1e-6 {
            return Err(invalid(
                what("pose"),
                format!("{world_from_optical:?}"),
                "must be finite with a unit quaternion",
            ));
        }
        Ok(Camera {
            name,
            intrinsics,
            distortion,
            optical_from_world: world_from_optical.inverse(),
            world_from_optical,
            rectified_from: None,
        })
    }

    /// This camera (a rectified stream: no distortion of its own) as made from the raw camera
    /// `source`: its rectifier then counts the pixels without a raw source as unseen.
    pub fn rectified_from(mut self, source: RawSource) -> Result<Self> {
        let what = |p: &str| format!("camera '{}' {p}", self.name);
        if self.distortion.is_some() {
            return Err(invalid(
                what("distortion"),
                "given",
                "a rectified stream has no distortion of its own",
            ));
        }
        // The source must itself be a valid camera.
        Camera::new(
            self.name.clone(),
            source.intrinsics,
            source.distortion,
            Isometry3::identity(),
        )?;
        if !source.rotation.matrix().iter().all(|c| c.is_finite()) {
            return Err(invalid(
                what("R"),
                format!("{:?}", source.rotation),
                "must be finite",
            ));
        }
        self.rectified_from = Some(source);
        Ok(self)
    }

    /// The raw camera a rectified stream was made from, if this is one.
    pub fn raw_source(&self) -> Option<&RawSource> {
        self.rectified_from.as_ref()
    }

    /// The pose at `position` with rotation `q = [qx, qy, qz, qw]` (ROS order) rotating
    /// optical-frame vectors into the world. The quaternion is normalized; a zero or
    /// non-finite quaternion or position is an error.
    pub fn pose_from_position_quaternion(
        position: [f64; 3],
        q: [f64; 4],
    ) -> Result<Isometry3<f64>> {
        finite3("camera position", position)?;
        // Only the direction matters: scaled to its largest entry, no square overflows.
        let m = q.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let quat = Quaternion::new(q[3], q[0], q[1], q[2]) / if m > 0.0 { m } else { 1.0 };
        let norm = quat.norm();
        if !(norm.is_finite() && norm > 1e-12) {
            return Err(invalid(
                "camera quaternion [qx, qy, qz, qw]".into(),
                format!("{q:?}"),
                "must be finite and non-zero",
            ));
        }
        let rotation = UnitQuaternion::from_quaternion(quat);
        Ok(Isometry3::from_parts(
            Translation3::from(Vector3::from(position)),
            rotation,
        ))
    }

    /// The pose at `position` looking at `target`: optical z points at the target, optical y
    /// is as close to `-up` as possible (image "down" is world down), and x = y × z.
    ///
    /// Errors if any input is non-finite, `target == position`, or `up` is zero or parallel to
    /// the viewing direction.
    pub fn pose_look_at(
        position: [f64; 3],
        target: [f64; 3],
        up: [f64; 3],
    ) -> Result<Isometry3<f64>> {
        finite3("camera position", position)?;
        finite3("camera look-at target", target)?;
        finite3("camera up vector", up)?;
        // `up` is a direction: scaled to its largest entry, no square overflows.
        let m = up.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let (p, t, up_v) = (
            Vector3::from(position),
            Vector3::from(target),
            Vector3::from(up) / if m > 0.0 { m } else { 1.0 },
        );
        let view = t - p;
        let dist = view.norm();
        if dist <= 1e-12 * (1.0 + p.norm()) {
            return Err(invalid(
                "camera look-at target".into(),
                format!("{target:?}"),
                "must differ from the camera position",
            ));
        }
        let z = view / dist;
        let up_norm = up_v.norm();
        let down_perp = -(up_v - z * up_v.dot(&z));
        if up_norm == 0.0 || down_perp.norm() <= 1e-9 * up_norm {
            return Err(invalid(
                "camera up vector".into(),
                format!("{up:?}"),
                "must be non-zero and not parallel to the viewing direction",
            ));
        }
        let y = down_perp.normalize();
        let x = y.cross(&z);
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
        Ok(Isometry3::from_parts(
            Translation3::from(p),
            UnitQuaternion::from_rotation_matrix(&r),
        ))
    }

    /// The camera's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// `Ok` when `size` (width, height) is this camera's image size, else
    /// [`CheckerError::ImageSize`] naming `what` and the camera.
    pub fn check_size(&self, what: &str, size: (u32, u32)) -> Result<()> {
        let expected = (self.width(), self.height());
        if size == expected {
            Ok(())
        } else {
            Err(CheckerError::image_size(what, self.name(), size, expected))
        }
    }

    /// The pinhole intrinsics.
    pub fn intrinsics(&self) -> &Intrinsics {
        &self.intrinsics
    }

    /// The lens distortion of the raw image, if any.
    pub fn distortion(&self) -> Option<&Distortion> {
        self.distortion.as_ref()
    }

    /// Image width in pixels.
    pub fn width(&self) -> u32 {
        self.intrinsics.width
    }

    /// Image height in pixels.
    pub fn height(&self) -> u32 {
        self.intrinsics.height
    }

    /// The pose: optical-frame coordinates to world coordinates.
    pub fn world_from_optical(&self) -> &Isometry3<f64> {
        &self.world_from_optical
    }

    /// The inverse pose: world coordinates to optical-frame coordinates.
    pub fn optical_from_world(&self) -> &Isometry3<f64> {
        &self.optical_from_world
    }

    /// The optical centre in world coordinates.
    pub fn center(&self) -> Point3<f64> {
        Point3::from(self.world_from_optical.translation.vector)
    }

    /// Pinhole projection (no distortion) of an optical-frame point; the caller ensures
    /// `p.z > 0` (see [`NEAR_PLANE`]).
    #[inline]
    pub fn project_optical(&self, p: &Point3<f64>) -> Point2<f64> {
        self.intrinsics.denormalize(p.x / p.z, p.y / p.z)
    }

    /// Projects a world point into the rectified image; `None` if its optical z is below
    /// [`NEAR_PLANE`] (or not a number). The pixel may lie outside the image.
    #[inline]
    pub fn project(&self, p_world: &Point3<f64>) -> Option<Point2<f64>> {
        let p = self.optical_from_world * p_world;
        if p.z >= NEAR_PLANE {
            Some(self.project_optical(&p))
        } else {
            None
        }
    }

    /// World direction of the ray through rectified pixel `(u, v)`, scaled so that its
    /// optical-frame z component is 1: `center() + z * ray` is the point at depth `z`.
    #[inline]
    pub fn pixel_ray(&self, u: f64, v: f64) -> Vector3<f64> {
        let (x, y) = self.intrinsics.normalize(u, v);
        self.world_from_optical.rotation * Vector3::new(x, y, 1.0)
    }

    /// Rectified (pinhole) pixel to raw (distorted) pixel; the identity without distortion.
    #[inline]
    pub fn distorted_pixel(&self, u: f64, v: f64) -> Point2<f64> {
        match &self.distortion {
            Some(d) if !d.is_zero() => {
                let (x, y) = self.intrinsics.normalize(u, v);
                let (xd, yd) = d.distort(x, y);
                self.intrinsics.denormalize(xd, yd)
            }
            _ => Point2::new(u, v),
        }
    }

    /// Raw (distorted) pixel to rectified (pinhole) pixel; the identity without distortion.
    /// See [`Distortion::undistort`] for points where the model has no inverse.
    #[inline]
    pub fn undistorted_pixel(&self, u: f64, v: f64) -> Point2<f64> {
        match &self.distortion {
            Some(d) if !d.is_zero() => {
                let (xd, yd) = self.intrinsics.normalize(u, v);
                let (x, y) = d.undistort(xd, yd);
                self.intrinsics.denormalize(x, y)
            }
            _ => Point2::new(u, v),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::FRAC_1_SQRT_2;

    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::camera::test_lenses::barrel;

    fn intrinsics() -> Intrinsics {
        Intrinsics {
            fx: 520.0,
            fy: 515.0,
            cx: 321.3,
            cy: 238.7,
            width: 640,
            height: 480,
        }
    }

    #[test]
    fn huge_quaternions_and_up_vectors_are_directions() {
        let a = Camera::pose_from_position_quaternion([0.0; 3], [1e200, 1e200, 0.0, 0.0]).unwrap();
        let b = Camera::pose_from_position_quaternion([0.0; 3], [1.0, 1.0, 0.0, 0.0]).unwrap();
        assert!(a.rotation.angle_to(&b.rotation) < 1e-12);
        let c = Camera::pose_look_at([2.0, 0.0, 1.0], [0.0; 3], [0.0, 0.0, 1e300]).unwrap();
        let d = Camera::pose_look_at([2.0, 0.0, 1.0], [0.0; 3], [0.0, 0.0, 1.0]).unwrap();
        assert!(c.rotation.angle_to(&d.rotation) < 1e-12);
        assert!(Camera::pose_from_position_quaternion([0.0; 3], [0.0; 4]).is_err());
    }

    #[test]
    fn image_sizes_are_capped_but_admit_real_cameras() {
        let with = |width: u32, height: u32| {
            let i = Intrinsics {
                width,
                height,
                ..intrinsics()
            };
            Camera::new("cam", i, None, Isometry3::identity())
        };
        // 12 MP and a 61 MP sensor load.
        assert!(with(4000, 3000).is_ok());
        assert!(with(9504, 6336).is_ok());
        for (w, h) in [(1_000_000_000, 480), (640, 20_000), (16_000, 16_000)] {
            match with(w, h) {
                Err(CheckerError::InvalidParameter { what, .. }) => {
                    assert!(what.starts_with("camera 'cam'"), "{what}");
                }
                other => panic!("{w}x{h}: {other:?}"),
            }
        }
    }

    fn camera_at(pose: Isometry3<f64>, distortion: Option<Distortion>) -> Camera {
        Camera::new("cam", intrinsics(), distortion, pose).unwrap()
    }

    fn close(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
        (a - b).norm() < 1e-12
    }

    #[test]
    fn project_and_pixel_ray_round_trip() {
        let pose =
            Camera::pose_from_position_quaternion([0.3, -1.2, 1.8], [0.61, -0.21, 0.13, 0.75])
                .unwrap();
        let cam = camera_at(pose, None);
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let mut tested = 0;
        while tested < 1000 {
            let p = Point3::new(
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(-1.0..3.0),
            );
            let depth = (cam.optical_from_world() * p).z;
            let Some(px) = cam.project(&p) else {
                assert!(depth < NEAR_PLANE);
                continue;
            };
            let ray = cam.pixel_ray(px.x, px.y);
            // The ray's optical z is 1, so the depth scales it back to the point.
            assert!(((cam.optical_from_world().rotation * ray).z - 1.0).abs() < 1e-12);
            let back = cam.center() + ray * depth;
            assert!((back - p).norm() < 1e-9, "{p:?} -> {back:?}");
            tested += 1;
        }
        // Behind the camera: no projection.
        let behind = cam.center() - cam.pixel_ray(320.0, 240.0);
        assert_eq!(cam.project(&behind), None);
        assert_eq!(cam.project(&cam.center()), None);
    }

    #[test]
    fn quaternion_identity_and_quarter_turns() {
        let pose =
            Camera::pose_from_position_quaternion([1.0, 2.0, 3.0], [0.0, 0.0, 0.0, 2.0]).unwrap();
        assert!(close(&(pose.rotation * Vector3::z()), &Vector3::z()));
        assert!(close(
            &pose.translation.vector,
            &Vector3::new(1.0, 2.0, 3.0)
        ));
        // 90° about world z: optical x goes to world y.
        let s = FRAC_1_SQRT_2;
        let pose = Camera::pose_from_position_quaternion([0.0; 3], [0.0, 0.0, s, s]).unwrap();
        assert!(close(&(pose.rotation * Vector3::x()), &Vector3::y()));
        // 90° about x: optical y (down) goes to world z... and optical z goes to world -y.
        let pose = Camera::pose_from_position_quaternion([0.0; 3], [s, 0.0, 0.0, s]).unwrap();
        assert!(close(&(pose.rotation * Vector3::y()), &Vector3::z()));
        assert!(close(&(pose.rotation * Vector3::z()), &-Vector3::y()));
        for bad in [[0.0; 4], [f64::NAN, 0.0, 0.0, 1.0]] {
            assert!(Camera::pose_from_position_quaternion([0.0; 3], bad).is_err());
        }
        assert!(
            Camera::pose_from_position_quaternion([f64::INFINITY, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0])
                .is_err()
        );
    }

    #[test]
    fn look_at_centres_the_target_with_world_up_at_the_top() {
        let target = Point3::new(0.2, 0.4, 0.5);
        let pose = Camera::pose_look_at([2.0, -1.5, 1.7], target.into(), [0.0, 0.0, 1.0]).unwrap();
        let cam = camera_at(pose, None);
        let k = intrinsics();
        let px = cam.project(&target).unwrap();
        assert!((px.x - k.cx).abs() < 1e-9 && (px.y - k.cy).abs() < 1e-9);
        // A point above the target appears above it (smaller v), at about the same u.
        let above = cam
            .project(&(target + Vector3::new(0.0, 0.0, 0.1)))
            .unwrap();
        assert!(above.y < px.y - 1.0 && (above.x - px.x).abs() < 1e-6);
        // The rotation is proper.
        let r = pose.rotation.to_rotation_matrix();
        assert!((r.matrix().determinant() - 1.0).abs() < 1e-12);
        // Degenerate inputs.
        assert!(Camera::pose_look_at([1.0; 3], [1.0; 3], [0.0, 0.0, 1.0]).is_err());
        assert!(Camera::pose_look_at([0.0; 3], [0.0, 0.0, -2.0], [0.0, 0.0, 1.0]).is_err());
        assert!(Camera::pose_look_at([0.0; 3], [1.0, 0.0, 0.0], [0.0; 3]).is_err());
    }

    #[test]
    fn new_validates_parameters() {
        let pose = Isometry3::identity();
        let mut k = intrinsics();
        k.fx = 0.0;
        let err = Camera::new("cam0", k, None, pose).unwrap_err();
        match err {
            CheckerError::InvalidParameter { what, .. } => assert_eq!(what, "camera 'cam0' fx"),
            e => panic!("{e}"),
        }
        let mut k = intrinsics();
        k.cy = f64::NAN;
        assert!(Camera::new("c", k, None, pose).is_err());
        let mut k = intrinsics();
        k.height = 0;
        assert!(Camera::new("c", k, None, pose).is_err());
        let d = Distortion::PlumbBob {
            k1: f64::NAN,
            k2: 0.0,
            p1: 0.0,
            p2: 0.0,
            k3: 0.0,
        };
        assert!(Camera::new("c", intrinsics(), Some(d), pose).is_err());
        let cam = Camera::new("c", intrinsics(), None, pose).unwrap();
        assert_eq!((cam.name(), cam.width(), cam.height()), ("c", 640, 480));
        assert!(
            (cam.intrinsics().k() * cam.intrinsics().k_inverse() - Matrix3::identity()).norm()
                < 1e-12
        );
    }

    #[test]
    fn distorted_and_undistorted_pixels_are_inverse() {
        let cam = camera_at(Isometry3::identity(), Some(barrel()));
        for (u, v) in [(0.0, 0.0), (639.0, 479.0), (100.5, 400.25), (321.3, 238.7)] {
            let raw = cam.distorted_pixel(u, v);
            let back = cam.undistorted_pixel(raw.x, raw.y);
            assert!((back.x - u).abs() < 1e-6 && (back.y - v).abs() < 1e-6);
        }
        // Barrel distortion pulls the corner towards the centre.
        assert!(cam.distorted_pixel(0.0, 0.0).x > 0.0);
        let plain = camera_at(Isometry3::identity(), None);
        assert_eq!(plain.distorted_pixel(3.0, 4.0), Point2::new(3.0, 4.0));
        assert_eq!(plain.undistorted_pixel(3.0, 4.0), Point2::new(3.0, 4.0));
    }
}
