//! Lens distortion models of ROS `camera_info`: `plumb_bob` (OpenCV's five-coefficient
//! Brown–Conrady model), `rational_polynomial` (OpenCV's eight-coefficient rational model,
//! common on RGB-D sensors) and `equidistant` (OpenCV's fisheye model).
//!
//! All functions work in normalized image coordinates `x = (u - cx) / fx`, `y = (v - cy) / fy`.

/// A lens distortion model with its coefficients.
///
/// With `r² = x² + y²`, the radial–tangential models map an ideal normalized point `(x, y)`
/// to `xd = x R + 2 p1 x y + p2 (r² + 2 x²)`, `yd = y R + p1 (r² + 2 y²) + 2 p2 x y`, where
/// `R = 1 + k1 r² + k2 r⁴ + k3 r⁶` (`plumb_bob`) or that divided by
/// `1 + k4 r² + k5 r⁴ + k6 r⁶` (`rational_polynomial`). The `equidistant` model maps the
/// angle `θ = atan r` from the optical axis to the image radius
/// `θd = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸)`: `(xd, yd) = (θd / r) (x, y)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Distortion {
    /// `plumb_bob`: radial `k1`, `k2`, `k3` and tangential `p1`, `p2` (ROS order
    /// `[k1, k2, p1, p2, k3]`).
    PlumbBob {
        /// Second-order radial coefficient.
        k1: f64,
        /// Fourth-order radial coefficient.
        k2: f64,
        /// First tangential coefficient.
        p1: f64,
        /// Second tangential coefficient.
        p2: f64,
        /// Sixth-order radial coefficient.
        k3: f64,
    },
    /// `rational_polynomial`: ROS order `[k1, k2, p1, p2, k3, k4, k5, k6]`.
    RationalPolynomial {
        /// Numerator, second order.
        k1: f64,
        /// Numerator, fourth order.
        k2: f64,
        /// First tangential coefficient.
        p1: f64,
        /// Second tangential coefficient.
        p2: f64,
        /// Numerator, sixth order.
        k3: f64,
        /// Denominator, second order.
        k4: f64,
        /// Denominator, fourth order.
        k5: f64,
        /// Denominator, sixth order.
        k6: f64,
    },
    /// `equidistant` (fisheye): ROS order `[k1, k2, k3, k4]`.
    Equidistant {
        /// Third-order angle coefficient.
        k1: f64,
        /// Fifth-order angle coefficient.
        k2: f64,
        /// Seventh-order angle coefficient.
        k3: f64,
        /// Ninth-order angle coefficient.
        k4: f64,
    },
}

/// Newton iterations allowed in [`Distortion::undistort`].
const MAX_ITERATIONS: usize = 50;
/// Residual (normalized units) at which [`Distortion::undistort`] stops.
const TOLERANCE: f64 = 1e-12;
/// Below this radius the fisheye Jacobian uses its Taylor expansion (the exact expression
/// cancels catastrophically there).
const SMALL_RADIUS: f64 = 1e-3;

impl Distortion {
    /// The ROS name of the model.
    pub fn model(&self) -> &'static str {
        match self {
            Distortion::PlumbBob { .. } => "plumb_bob",
            Distortion::RationalPolynomial { .. } => "rational_polynomial",
            Distortion::Equidistant { .. } => "equidistant",
        }
    }

    /// The coefficients with their names, in ROS order.
    pub fn coefficients(&self) -> Vec<(&'static str, f64)> {
        const RADIAL_TANGENTIAL: [&str; 8] = ["k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"];
        const FISHEYE: [&str; 4] = ["k1", "k2", "k3", "k4"];
        let (values, n) = self.ros_values();
        let names = match self {
            Distortion::Equidistant { .. } => &FISHEYE[..],
            _ => &RADIAL_TANGENTIAL[..n],
        };
        names.iter().copied().zip(values).collect()
    }

    /// Whether every coefficient is exactly zero (the model is the identity).
    pub fn is_zero(&self) -> bool {
        // θd = θ = atan r is not the identity: a fisheye lens with zero coefficients
        // still bends every ray.
        let (values, n) = self.ros_values();
        !matches!(self, Distortion::Equidistant { .. }) && values[..n].iter().all(|&c| c == 0.0)
    }

    /// The coefficients in ROS order: the first `n` of the eight slots (no allocation).
    fn ros_values(&self) -> ([f64; 8], usize) {
        match *self {
            Distortion::PlumbBob { k1, k2, p1, p2, k3 } => ([k1, k2, p1, p2, k3, 0.0, 0.0, 0.0], 5),
            Distortion::RationalPolynomial {
                k1,
                k2,
                p1,
                p2,
                k3,
                k4,
                k5,
                k6,
            } => ([k1, k2, p1, p2, k3, k4, k5, k6], 8),
            Distortion::Equidistant { k1, k2, k3, k4 } => ([k1, k2, k3, k4, 0.0, 0.0, 0.0, 0.0], 4),
        }
    }

    /// Applies the distortion to the ideal normalized point `(x, y)`.
    #[inline]
    pub fn distort(&self, x: f64, y: f64) -> (f64, f64) {
        self.distort_with_jacobian(x, y).0
    }

    /// The distorted point and the Jacobian `[[dxd/dx, dxd/dy], [dyd/dx, dyd/dy]]`.
    #[inline]
    pub fn distort_with_jacobian(&self, x: f64, y: f64) -> ((f64, f64), [[f64; 2]; 2]) {
        let r2 = x * x + y * y;
        let (p1, p2, radial, d_radial) = match *self {
            Distortion::PlumbBob { k1, k2, p1, p2, k3 } => {
                let (radial, d_radial) = cubic_in_r2(r2, [k1, k2, k3]);
                (p1, p2, radial, d_radial)
            }
            Distortion::RationalPolynomial {
                k1,
                k2,
                p1,
                p2,
                k3,
                k4,
                k5,
                k6,
            } => {
                let (radial, d_radial, _) = rational_radial(r2, [k1, k2, k3, k4, k5, k6]);
                (p1, p2, radial, d_radial)
            }
            Distortion::Equidistant { k1, k2, k3, k4 } => {
                return equidistant(x, y, [k1, k2, k3, k4]);
            }
        };
        // d(radial)/dx = d_radial · 2x (radial is a function of r²).
        let xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
        let yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
        let j = [
            [
                radial + 2.0 * x * x * d_radial + 2.0 * p1 * y + 6.0 * p2 * x,
                2.0 * x * y * d_radial + 2.0 * p1 * x + 2.0 * p2 * y,
            ],
            [
                2.0 * x * y * d_radial + 2.0 * p1 * x + 2.0 * p2 * y,
                radial + 2.0 * y * y * d_radial + 6.0 * p1 * y + 2.0 * p2 * x,
            ],
        ];
        ((xd, yd), j)
    }

    /// The ideal normalized radius up to which the model's radial part is a faithful lens: the
    /// distorted radius grows with the ideal one, the radial scale is positive (no point is
    /// mirrored through the centre) and a rational model's denominator stays positive. Beyond
    /// it (strong barrel distortion folding back, a pole, coefficients no lens has) a source
    /// pixel found by the model is not where the ray images, so callers treat it as none.
    /// Scanned in steps of 1e-3 up to 10 (84° off the axis); `f64::INFINITY` when the model
    /// stays faithful that far.
    pub fn valid_radius(&self) -> f64 {
        const STEP: f64 = 1e-3;
        const LIMIT: f64 = 10.0;
        let faithful = |r: f64| -> bool {
            let r2 = r * r;
            match *self {
                Distortion::Equidistant { k1, k2, k3, k4 } => {
                    let t = r.atan();
                    let (poly, dtd) = angle_poly(t * t, [k1, k2, k3, k4]);
                    (r == 0.0 || t * poly > 0.0) && dtd > 0.0
                }
                Distortion::PlumbBob { k1, k2, k3, .. } => {
                    radial_faithful(r2, [k1, k2, k3, 0.0, 0.0, 0.0])
                }
                Distortion::RationalPolynomial {
                    k1,
                    k2,
                    k3,
                    k4,
                    k5,
                    k6,
                    ..
                } => radial_faithful(r2, [k1, k2, k3, k4, k5, k6]),
            }
        };
        let steps = (LIMIT / STEP) as usize;
        for i in 0..=steps {
            if !faithful(i as f64 * STEP) {
                return (i.saturating_sub(1)) as f64 * STEP;
            }
        }
        f64::INFINITY
    }

    /// Inverts [`Distortion::distort`]: the ideal normalized point that distorts to `(xd, yd)`.
    ///
    /// Newton's method started at `(xd, yd)`, stopping when the residual is below 1e-12 or
    /// after 50 iterations. Where the model has no inverse (beyond the radius where strong
    /// distortion folds back, or past 90° from a fisheye's axis), the iterate with the smallest
    /// residual is returned; callers that care can check the round trip. Non-finite input
    /// gives non-finite output.
    pub fn undistort(&self, xd: f64, yd: f64) -> (f64, f64) {
        if self.is_zero() || !(xd.is_finite() && yd.is_finite()) {
            return (xd, yd);
        }
        let (mut x, mut y) = (xd, yd);
        let mut best = (x, y);
        let mut best_residual = f64::INFINITY;
        for _ in 0..MAX_ITERATIONS {
            let ((fx, fy), j) = self.distort_with_jacobian(x, y);
            let (ex, ey) = (fx - xd, fy - yd);
            let residual = ex.hypot(ey);
            if !residual.is_finite() {
                break;
            }
            if residual < best_residual {
                best_residual = residual;
                best = (x, y);
            }
            if residual < TOLERANCE {
                break;
            }
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det.is_nan() || det.abs() < 1e-300 {
                break;
            }
            let dx = (j[1][1] * ex - j[0][1] * ey) / det;
            let dy = (j[0][0] * ey - j[1][0] * ex) / det;
            x -= dx;
            y -= dy;
        }
        best
    }
}

/// Whether the radial part `R = (1 + k1 s + k2 s² + k3 s³) / (1 + k4 s + k5 s² + k6 s³)` at
/// `s = r²` is a faithful lens there: denominator and scale positive, and the distorted radius
/// `q = r R` growing (`q' = R + 2 r² dR/ds > 0`).
fn radial_faithful(r2: f64, k: [f64; 6]) -> bool {
    let (radial, d_radial, d) = rational_radial(r2, k);
    d > 0.0 && radial > 0.0 && radial + 2.0 * r2 * d_radial > 0.0
}

/// `1 + a s + b s² + c s³` at `s = r²` and its derivative in `s`.
#[inline]
fn cubic_in_r2(r2: f64, [a, b, c]: [f64; 3]) -> (f64, f64) {
    (
        1.0 + r2 * (a + r2 * (b + r2 * c)),
        a + r2 * (2.0 * b + 3.0 * r2 * c),
    )
}

/// The rational radial scale `R = n / d` of `[k1, …, k6]` at `s = r²`, its derivative in
/// `s`, and the denominator `d`.
#[inline]
fn rational_radial(r2: f64, [k1, k2, k3, k4, k5, k6]: [f64; 6]) -> (f64, f64, f64) {
    let (n, dn) = cubic_in_r2(r2, [k1, k2, k3]);
    let (d, dd) = cubic_in_r2(r2, [k4, k5, k6]);
    (n / d, (dn * d - n * dd) / (d * d), d)
}

/// The fisheye's `θd / θ = 1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸` at `t2 = θ²`, and `dθd/dθ`.
#[inline]
fn angle_poly(t2: f64, k: [f64; 4]) -> (f64, f64) {
    (
        1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))),
        1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3]))),
    )
}

/// The fisheye model: `(xd, yd) = F(r) (x, y)` with `F = θd / r`, and its Jacobian
/// `F I + (F'(r) / r) (x, y)ᵀ(x, y)`.
fn equidistant(x: f64, y: f64, k: [f64; 4]) -> ((f64, f64), [[f64; 2]; 2]) {
    let r2 = x * x + y * y;
    let r = r2.sqrt();
    let (f, g) = if r < SMALL_RADIUS {
        // θd / r = 1 + a r² + b r⁴ + O(r⁶), a = k1 − 1/3, b = k2 − k1 + 1/5.
        let a = k[0] - 1.0 / 3.0;
        let b = k[1] - k[0] + 0.2;
        (1.0 + r2 * (a + b * r2), 2.0 * a + 4.0 * b * r2)
    } else {
        let t = r.atan();
        let (poly, d_poly) = angle_poly(t * t, k);
        let td = t * poly;
        // dθd/dr = dθd/dθ · 1/(1 + r²).
        let dtd = d_poly / (1.0 + r2);
        let f = td / r;
        (f, (dtd - f) / r2)
    };
    let j = [[f + g * x * x, g * x * y], [g * x * y, f + g * y * y]];
    ((f * x, f * y), j)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::test_lenses::{barrel, fisheye, rational};

    #[test]
    fn zero_is_identity() {
        let d = Distortion::PlumbBob {
            k1: 0.0,
            k2: 0.0,
            p1: 0.0,
            p2: 0.0,
            k3: 0.0,
        };
        assert!(d.is_zero());
        assert!(!barrel().is_zero());
        assert_eq!(d.distort(0.3, -0.2), (0.3, -0.2));
        assert_eq!(d.undistort(0.3, -0.2), (0.3, -0.2));
        let r = Distortion::RationalPolynomial {
            k1: 0.0,
            k2: 0.0,
            p1: 0.0,
            p2: 0.0,
            k3: 0.0,
            k4: 0.0,
            k5: 0.0,
            k6: 0.0,
        };
        assert!(r.is_zero());
        assert_eq!(r.distort(0.3, -0.2), (0.3, -0.2));
        // An ideal fisheye still maps the angle, not its tangent, to the radius.
        let f = Distortion::Equidistant {
            k1: 0.0,
            k2: 0.0,
            k3: 0.0,
            k4: 0.0,
        };
        assert!(!f.is_zero());
        let (xd, _) = f.distort(1.0, 0.0);
        assert!((xd - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
    }

    #[test]
    fn a_rational_model_without_denominator_is_plumb_bob() {
        let Distortion::PlumbBob { k1, k2, p1, p2, k3 } = barrel() else {
            unreachable!()
        };
        let r = Distortion::RationalPolynomial {
            k1,
            k2,
            p1,
            p2,
            k3,
            k4: 0.0,
            k5: 0.0,
            k6: 0.0,
        };
        for (x, y) in [(0.1, 0.2), (-0.5, 0.3), (0.6, -0.45)] {
            let (a, b) = (r.distort(x, y), barrel().distort(x, y));
            assert!((a.0 - b.0).abs() < 1e-15 && (a.1 - b.1).abs() < 1e-15);
        }
        assert_eq!(r.model(), "rational_polynomial");
        assert_eq!(r.coefficients().len(), 8);
    }

    #[test]
    fn round_trip_over_the_image_for_every_model() {
        // A 640x480 image with fx = fy = 500: normalized coordinates up to (0.64, 0.48); the
        // fisheye with fx = 250 reaches r = 1.28 (52°) at the edges.
        for (d, fx) in [(barrel(), 500.0), (rational(), 500.0), (fisheye(), 250.0)] {
            let (cx, cy) = (319.5, 239.5);
            for v in (0..480).step_by(7) {
                for u in (0..640).step_by(7) {
                    let (x, y) = ((u as f64 - cx) / fx, (v as f64 - cy) / fx);
                    let (xd, yd) = d.distort(x, y);
                    let (xu, yu) = d.undistort(xd, yd);
                    assert!(
                        (xu - x).abs() < 1e-9 && (yu - y).abs() < 1e-9,
                        "{} ({u},{v})",
                        d.model()
                    );
                    // And the other way: raw pixel -> ideal -> raw (for the fisheye, within
                    // 75° of its axis: beyond 90° no pinhole point exists).
                    if matches!(d, Distortion::Equidistant { .. }) && x.hypot(y) > 1.3 {
                        continue;
                    }
                    let (xi, yi) = d.undistort(x, y);
                    let (xr, yr) = d.distort(xi, yi);
                    assert!(
                        (xr - x).abs() < 1e-9 && (yr - y).abs() < 1e-9,
                        "{} raw ({u},{v})",
                        d.model()
                    );
                }
            }
        }
    }

    #[test]
    fn jacobian_matches_finite_differences_for_every_model() {
        let plumb = Distortion::PlumbBob {
            k1: -0.3,
            k2: 0.1,
            p1: 2e-3,
            p2: -1e-3,
            k3: 0.02,
        };
        let h = 1e-6;
        for d in [plumb, rational(), fisheye()] {
            // Points near the axis exercise the fisheye's expansion, the others its closed form.
            for (x, y) in [(0.41, -0.27), (-0.05, 0.33), (2e-4, -3e-4), (1.1, 0.7)] {
                let (_, j) = d.distort_with_jacobian(x, y);
                let (ax, ay) = d.distort(x + h, y);
                let (bx, by) = d.distort(x - h, y);
                let (cx, cy) = d.distort(x, y + h);
                let (ex, ey) = d.distort(x, y - h);
                let num = [
                    [(ax - bx) / (2.0 * h), (cx - ex) / (2.0 * h)],
                    [(ay - by) / (2.0 * h), (cy - ey) / (2.0 * h)],
                ];
                for r in 0..2 {
                    for c in 0..2 {
                        assert!(
                            (j[r][c] - num[r][c]).abs() < 1e-6,
                            "{} J[{r}][{c}] at ({x},{y}): {} vs {}",
                            d.model(),
                            j[r][c],
                            num[r][c]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_fisheye_expansion_meets_the_closed_form() {
        // Either side of the switch radius the scale agrees to the expansion's order.
        let d = fisheye();
        let below = d.distort(SMALL_RADIUS * (1.0 - 1e-9), 0.0).0 / (SMALL_RADIUS * (1.0 - 1e-9));
        let above = d.distort(SMALL_RADIUS * (1.0 + 1e-9), 0.0).0 / (SMALL_RADIUS * (1.0 + 1e-9));
        assert!((below - above).abs() < 1e-11, "{below} vs {above}");
    }

    #[test]
    fn undistort_of_non_finite_input_does_not_panic() {
        for d in [barrel(), rational(), fisheye()] {
            let (x, _) = d.undistort(f64::NAN, 0.0);
            assert!(x.is_nan());
        }
    }
}
