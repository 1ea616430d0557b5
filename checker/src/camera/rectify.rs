//! Undistortion of raw camera images into the rectified pinhole image.
//!
//! The rectified image has the camera's size and camera matrix `K` and no distortion, so all
//! downstream geometry uses [`Camera::project`] and [`Camera::pixel_ray`] directly.

use image::{Rgb, RgbImage};

use nalgebra::Vector3;

use super::pinhole::{Camera, RawSource};
use crate::mask::Mask;

/// Largest round-trip error (pixels) for a source to count as valid; beyond the radius where
/// strong distortion folds back the round trip fails and the pixel has no faithful source.
const ROUND_TRIP_TOLERANCE: f64 = 1e-3;

/// A precomputed per-pixel map from rectified output pixels to raw source pixels.
#[derive(Clone, Debug)]
pub struct Rectifier {
    width: u32,
    height: u32,
    /// Source `(u, v)` per output pixel, row-major; empty for the identity.
    map: Vec<[f32; 2]>,
    valid: Mask,
}

/// The pixels of a rectified stream that had a raw source: the ray through the pixel, turned
/// back into the raw optical frame (`Rᵀ`), in front of the camera, within the lens model's
/// faithful radius, and imaged inside the raw image.
fn rectified_stream_valid(camera: &Camera, source: &RawSource) -> Mask {
    let (width, height) = (camera.width(), camera.height());
    let k = camera.intrinsics();
    let raw = &source.intrinsics;
    let (max_u, max_v) = (raw.width as f64 - 1.0, raw.height as f64 - 1.0);
    let back = source.rotation.inverse();
    let faithful = source
        .distortion
        .as_ref()
        .map_or(f64::INFINITY, |d| d.valid_radius());
    let mut valid = Mask::new(width, height);
    for v in 0..height {
        for u in 0..width {
            let (x, y) = k.normalize(u as f64, v as f64);
            let ray = back * Vector3::new(x, y, 1.0);
            if ray.z.is_nan() || ray.z <= 0.0 {
                continue;
            }
            let (xr, yr) = (ray.x / ray.z, ray.y / ray.z);
            let radius = xr.hypot(yr);
            if radius.is_nan() || radius >= faithful {
                continue;
            }
            let (xd, yd) = match &source.distortion {
                Some(d) => d.distort(xr, yr),
                None => (xr, yr),
            };
            let src = raw.denormalize(xd, yd);
            if src.x >= 0.0 && src.x <= max_u && src.y >= 0.0 && src.y <= max_v {
                valid.set(u, v, true);
            }
        }
    }
    valid.update_bbox();
    valid
}

impl Rectifier {
    /// Builds the map for `camera`: output pixel `(u, v)` samples the raw image at
    /// `camera.distorted_pixel(u, v)`.
    ///
    /// An output pixel is valid when its source's bilinear 2x2 neighbourhood lies inside the
    /// raw image (`0 <= u <= width - 1`, `0 <= v <= height - 1`) and the distortion is
    /// invertible there (undistorting the source gives back the output pixel; this excludes
    /// the region where strong barrel distortion folds back on itself).
    pub fn new(camera: &Camera) -> Self {
        let (width, height) = (camera.width(), camera.height());
        if let Some(source) = camera.raw_source() {
            return Rectifier {
                width,
                height,
                map: Vec::new(),
                valid: rectified_stream_valid(camera, source),
            };
        }
        let Some(d) = camera.distortion().filter(|d| !d.is_zero()) else {
            return Rectifier {
                width,
                height,
                map: Vec::new(),
                valid: Mask::full(width, height),
            };
        };
        let k = camera.intrinsics();
        let (max_u, max_v) = (width as f64 - 1.0, height as f64 - 1.0);
        let faithful = d.valid_radius();
        let mut map = Vec::with_capacity(width as usize * height as usize);
        let mut valid = Mask::new(width, height);
        for v in 0..height {
            for u in 0..width {
                let (x, y) = k.normalize(u as f64, v as f64);
                let ((xd, yd), j) = d.distort_with_jacobian(x, y);
                let src = k.denormalize(xd, yd);
                map.push([src.x as f32, src.y as f32]);
                let inside = src.x >= 0.0 && src.x <= max_u && src.y >= 0.0 && src.y <= max_v;
                let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
                let radius = x.hypot(y);
                let folded = det.is_nan() || det <= 0.0 || radius.is_nan() || radius >= faithful;
                if !inside || folded {
                    continue;
                }
                let (xb, yb) = d.undistort(xd, yd);
                let back = k.denormalize(xb, yb);
                let err = (back.x - u as f64).hypot(back.y - v as f64);
                if err <= ROUND_TRIP_TOLERANCE {
                    valid.set(u, v, true);
                }
            }
        }
        valid.update_bbox();
        Rectifier {
            width,
            height,
            map,
            valid,
        }
    }

    /// Whether the camera had no (or zero) distortion, so rectification is a copy.
    pub fn is_identity(&self) -> bool {
        self.map.is_empty()
    }

    /// The output pixels that have a source (all of them for the identity); its bounding box
    /// is up to date.
    pub fn valid(&self) -> &Mask {
        &self.valid
    }

    /// Output width in pixels (the camera's width).
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Output height in pixels (the camera's height).
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The raw source pixel of output pixel `(u, v)` (itself for the identity); `None` out of
    /// range.
    pub fn source(&self, u: u32, v: u32) -> Option<[f32; 2]> {
        if u >= self.width || v >= self.height {
            return None;
        }
        if self.is_identity() {
            return Some([u as f32, v as f32]);
        }
        self.map
            .get(v as usize * self.width as usize + u as usize)
            .copied()
    }

    /// The rectified image: bilinear interpolation of `raw`, invalid pixels black; a clone for
    /// the identity.
    ///
    /// `raw` must have the camera's size; checking that (and reporting
    /// [`crate::CheckerError::ImageSize`]) is the caller's job. A smaller image is sampled
    /// safely (sources outside it read black); a larger one is read in its top-left part.
    pub fn rectify(&self, raw: &RgbImage) -> RgbImage {
        if self.is_identity() {
            return raw.clone();
        }
        let mut out = RgbImage::new(self.width, self.height);
        let (rw, rh) = (raw.width(), raw.height());
        let texel = |x: i64, y: i64| -> [f64; 3] {
            if x < 0 || y < 0 || x >= rw as i64 || y >= rh as i64 {
                return [0.0; 3];
            }
            let p = raw.get_pixel(x as u32, y as u32).0;
            [p[0] as f64, p[1] as f64, p[2] as f64]
        };
        for (u, v) in self.valid.iter_ones() {
            let [sx, sy] = self.map[v as usize * self.width as usize + u as usize];
            let (sx, sy) = (sx as f64, sy as f64);
            let (x0, y0) = (sx.floor(), sy.floor());
            let (ax, ay) = (sx - x0, sy - y0);
            let (x0, y0) = (x0 as i64, y0 as i64);
            let (p00, p10) = (texel(x0, y0), texel(x0 + 1, y0));
            let (p01, p11) = (texel(x0, y0 + 1), texel(x0 + 1, y0 + 1));
            let mut px = [0u8; 3];
            for (c, out_c) in px.iter_mut().enumerate() {
                let top = p00[c] + ax * (p10[c] - p00[c]);
                let bottom = p01[c] + ax * (p11[c] - p01[c]);
                *out_c = (top + ay * (bottom - top)).round().clamp(0.0, 255.0) as u8;
            }
            out.put_pixel(u, v, Rgb(px));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Isometry3;

    use super::*;
    use crate::camera::test_lenses::{barrel, second_order_rational};
    use crate::camera::{Distortion, Intrinsics};

    fn camera(distortion: Option<Distortion>, fx: f64) -> Camera {
        let k = Intrinsics::centred(fx, 320, 240);
        Camera::new("cam", k, distortion, Isometry3::identity()).unwrap()
    }

    /// A smooth pattern of rectified pixel coordinates, different per channel.
    fn pattern(u: f64, v: f64) -> [f64; 3] {
        [
            127.5 + 100.0 * (u / 9.0).sin() * (v / 11.0).cos(),
            127.5 + 100.0 * ((u + v) / 13.0).sin(),
            127.5 + 100.0 * ((u - 2.0 * v) / 17.0).cos(),
        ]
    }

    /// The raw image the camera would record of `pattern`.
    fn raw_image(cam: &Camera) -> RgbImage {
        RgbImage::from_fn(cam.width(), cam.height(), |u, v| {
            let p = cam.undistorted_pixel(u as f64, v as f64);
            Rgb(pattern(p.x, p.y).map(|c| c.round() as u8))
        })
    }

    #[test]
    fn no_valid_pixel_reads_a_source_mirrored_or_past_a_pole() {
        use rand::{RngExt, SeedableRng};
        // The reviewer's models: a rational lens whose scale turns negative (sources mirrored
        // through the centre), one past its denominator's zero, a folding fisheye; then random
        // coefficients on a wide field of view.
        let mut models = vec![
            second_order_rational(-4.0, -2.0),
            second_order_rational(-2.2, -2.0),
            Distortion::Equidistant {
                k1: -1.0,
                k2: 0.0,
                k3: 0.0,
                k4: 0.0,
            },
        ];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut c = || rng.random_range(-1.0..1.0);
        for _ in 0..30 {
            models.push(Distortion::RationalPolynomial {
                k1: c(),
                k2: c(),
                p1: 0.01 * c(),
                p2: 0.01 * c(),
                k3: c(),
                k4: c(),
                k5: c(),
                k6: c(),
            });
            models.push(Distortion::Equidistant {
                k1: c(),
                k2: c(),
                k3: c(),
                k4: c(),
            });
        }
        let k = Intrinsics::centred(100.0, 320, 240);
        for (m, d) in models.iter().enumerate() {
            let cam = Camera::new("cam", k, Some(*d), Isometry3::identity()).unwrap();
            let r = Rectifier::new(&cam);
            let faithful = d.valid_radius();
            for (u, v) in r.valid().iter_ones() {
                let (x, y) = k.normalize(u as f64, v as f64);
                let (xd, yd) = d.distort(x, y);
                // The source lies on the pixel's side of the centre, the lens is faithful out
                // to the pixel's radius, and a rational denominator is positive there.
                assert!(
                    x * xd + y * yd > 0.0,
                    "model {m} ({d:?}): ({u},{v}) mirrored"
                );
                assert!(x.hypot(y) < faithful, "model {m}: ({u},{v})");
                if let Distortion::RationalPolynomial { k4, k5, k6, .. } = *d {
                    let s = x * x + y * y;
                    assert!(
                        1.0 + s * (k4 + s * (k5 + s * k6)) > 0.0,
                        "model {m}: ({u},{v})"
                    );
                }
            }
        }
        // The first model keeps its faithful centre.
        let cam = Camera::new("cam", k, Some(models[0]), Isometry3::identity()).unwrap();
        let r = Rectifier::new(&cam);
        assert!(r.valid().get(160, 120) && !r.valid().get(151, 59));
    }

    #[test]
    fn identity_copies_and_is_all_valid() {
        for d in [
            None,
            Some(Distortion::PlumbBob {
                k1: 0.0,
                k2: 0.0,
                p1: 0.0,
                p2: 0.0,
                k3: 0.0,
            }),
        ] {
            let cam = camera(d, 300.0);
            let r = Rectifier::new(&cam);
            assert!(r.is_identity());
            assert_eq!(r.valid().count(), 320 * 240);
            assert!(r.valid().bbox().is_some());
            let raw = raw_image(&cam);
            assert_eq!(r.rectify(&raw), raw);
            assert_eq!(r.source(5, 7), Some([5.0, 7.0]));
        }
    }

    #[test]
    fn distorted_pattern_rectifies_back() {
        let cam = camera(Some(barrel()), 250.0);
        let r = Rectifier::new(&cam);
        assert!(!r.is_identity());
        let out = r.rectify(&raw_image(&cam));
        let (mut total, mut n, mut worst) = (0.0, 0usize, 0.0_f64);
        for v in 8..232 {
            for u in 8..312 {
                if !r.valid().get(u, v) {
                    continue;
                }
                let want = pattern(u as f64, v as f64);
                let got = out.get_pixel(u, v).0;
                for c in 0..3 {
                    let e = (got[c] as f64 - want[c]).abs();
                    total += e;
                    worst = worst.max(e);
                    n += 1;
                }
            }
        }
        assert!(n > 3 * 250 * 200, "too few valid pixels: {n}");
        assert!(total / (n as f64) < 1.0, "mean error {}", total / n as f64);
        assert!(worst < 6.0, "worst error {worst}");
        // Invalid pixels are black.
        for (u, v) in r.valid().complement().iter_ones() {
            assert_eq!(out.get_pixel(u, v).0, [0, 0, 0]);
        }
    }

    #[test]
    fn strong_distortion_invalidates_corners() {
        // Strong barrel distortion folds back beyond r ≈ 0.75: corners have no faithful source.
        let barrel = Distortion::PlumbBob {
            k1: -0.6,
            k2: 0.0,
            p1: 0.0,
            p2: 0.0,
            k3: 0.0,
        };
        let r = Rectifier::new(&camera(Some(barrel), 150.0));
        for (u, v) in [(0, 0), (319, 0), (0, 239), (319, 239)] {
            assert!(!r.valid().get(u, v), "corner ({u},{v})");
        }
        assert!(r.valid().get(160, 120));
        assert!(r.valid().count() < 320 * 240);
        // Pincushion distortion pushes the corners' sources out of the raw image.
        let pincushion = Distortion::PlumbBob {
            k1: 0.3,
            k2: 0.0,
            p1: 0.0,
            p2: 0.0,
            k3: 0.0,
        };
        let r = Rectifier::new(&camera(Some(pincushion), 250.0));
        assert!(!r.valid().get(0, 0) && !r.valid().get(319, 239));
        assert!(r.valid().get(160, 120));
        let src = r.source(0, 0).unwrap();
        assert!(src[0] < 0.0 && src[1] < 0.0);
    }

    #[test]
    fn small_raw_image_is_sampled_safely() {
        let d = Distortion::PlumbBob {
            k1: -0.28,
            k2: 0.07,
            p1: 0.0,
            p2: 0.0,
            k3: 0.0,
        };
        let r = Rectifier::new(&camera(Some(d), 250.0));
        let out = r.rectify(&RgbImage::new(10, 10));
        assert_eq!(out.dimensions(), (320, 240));
    }
}
