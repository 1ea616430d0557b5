//! Two-view geometry of rectified pinhole cameras: fundamental matrix and epipoles.

use nalgebra::{Matrix3, Vector3};

use super::pinhole::Camera;

/// The fundamental matrix `F` with `x_toᵀ F x_from = 0` for homogeneous rectified pixels
/// `x = (u, v, 1)` of the same world point in `from` and `to`.
///
/// `F x_from` is the epipolar line `(a, b, c)` in `to` (`a u + b v + c = 0`). `F` is not
/// normalized: it is `K_to⁻ᵀ [t]ₓ R K_from⁻¹` with the baseline `t` in metres, so it is (nearly)
/// zero when both cameras share their optical centre (there is no epipolar geometry then).
/// Point-to-line distances `|x_toᵀ F x_from| / |(a, b)|` do not depend on the scale.
pub fn fundamental_matrix(from: &Camera, to: &Camera) -> Matrix3<f64> {
    // to_from_from maps `from` optical coordinates to `to` optical coordinates: x_t = R x_f + t.
    let rel = to.optical_from_world() * from.world_from_optical();
    let r = rel.rotation.to_rotation_matrix().into_inner();
    let t = rel.translation.vector;
    let essential = t.cross_matrix() * r;
    to.intrinsics().k_inverse().transpose() * essential * from.intrinsics().k_inverse()
}

/// The epipole in `to`: the homogeneous image `K_to (R, t)_to C_from` of `from`'s optical
/// centre. Its third component is the centre's optical depth in `to`; it may be `<= 0` (the
/// centre is behind `to`) or close to zero (epipole at infinity), so divide with care.
pub fn epipole(from: &Camera, to: &Camera) -> Vector3<f64> {
    let c = to.optical_from_world() * from.center();
    to.intrinsics().k() * c.coords
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point3, Vector3};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::camera::{Distortion, Intrinsics};

    fn camera(name: &str, position: [f64; 3], target: [f64; 3], fx: f64) -> Camera {
        let k = Intrinsics {
            fx,
            fy: fx * 1.01,
            cx: 330.0,
            cy: 236.0,
            width: 640,
            height: 480,
        };
        let pose = Camera::pose_look_at(position, target, [0.0, 0.0, 1.0]).unwrap();
        let d = Distortion::PlumbBob {
            k1: -0.2,
            k2: 0.05,
            p1: 0.0,
            p2: 0.0,
            k3: 0.0,
        };
        Camera::new(name, k, Some(d), pose).unwrap()
    }

    fn pair() -> (Camera, Camera) {
        (
            camera("a", [3.0, -2.5, 2.0], [0.0, 0.0, 0.6], 520.0),
            camera("b", [-2.0, -3.0, 1.5], [0.2, 0.1, 0.4], 610.0),
        )
    }

    /// Distance from pixel `x` to the line `l`.
    fn distance(l: &Vector3<f64>, x: &Vector3<f64>) -> f64 {
        l.dot(x).abs() / (l.x * l.x + l.y * l.y).sqrt()
    }

    #[test]
    fn epipolar_constraint_holds_for_random_points() {
        let (a, b) = pair();
        let f = fundamental_matrix(&a, &b);
        let ft = fundamental_matrix(&b, &a);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut tested = 0;
        for _ in 0..500 {
            let p = Point3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(0.0..1.5),
            );
            let (Some(pa), Some(pb)) = (a.project(&p), b.project(&p)) else {
                continue;
            };
            let xa = Vector3::new(pa.x, pa.y, 1.0);
            let xb = Vector3::new(pb.x, pb.y, 1.0);
            assert!(distance(&(f * xa), &xb) < 1e-6, "point {p:?}");
            assert!(distance(&(ft * xb), &xa) < 1e-6, "point {p:?} reversed");
            tested += 1;
        }
        assert!(tested > 400);
        // F(b, a) is F(a, b) transposed, up to sign.
        assert!((ft - f.transpose()).norm() < 1e-9 || (ft + f.transpose()).norm() < 1e-9);
    }

    #[test]
    fn epipole_lies_on_every_epipolar_line() {
        let (a, b) = pair();
        let f = fundamental_matrix(&a, &b);
        let e = epipole(&a, &b);
        let e_px = e / e.z;
        // The epipole is the image of a's centre.
        let projected = b.project(&a.center()).unwrap();
        assert!((projected.x - e_px.x).abs() < 1e-9 && (projected.y - e_px.y).abs() < 1e-9);
        for v in (0..480).step_by(60) {
            for u in (0..640).step_by(80) {
                let l = f * Vector3::new(u as f64, v as f64, 1.0);
                assert!(distance(&l, &e_px) < 1e-6, "pixel ({u},{v})");
            }
        }
        // Also when the epipole is behind the camera (w < 0): still on the line, homogeneously.
        let c = camera("c", [0.0, 3.0, 1.0], [0.0, 6.0, 1.0], 500.0);
        let e = epipole(&a, &c);
        assert!(e.z < 0.0);
        let f = fundamental_matrix(&a, &c);
        for (u, v) in [(0.0, 0.0), (320.0, 240.0), (600.0, 50.0)] {
            let l = f * Vector3::new(u, v, 1.0);
            assert!(l.dot(&e).abs() < 1e-9 * e.norm() * l.norm());
        }
    }

    #[test]
    fn shared_centre_gives_zero_matrix() {
        let a = camera("a", [1.0, 1.0, 1.0], [0.0, 0.0, 0.0], 500.0);
        let b = camera("b", [1.0, 1.0, 1.0], [0.0, 1.0, 0.0], 500.0);
        assert!(fundamental_matrix(&a, &b).norm() < 1e-9);
    }
}
