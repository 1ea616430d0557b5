//! The `plumb_bob` lens distortion model (OpenCV's five-coefficient Brown–Conrady model).
//!
//! All functions work in normalized image coordinates `x = (u - cx) / fx`, `y = (v - cy) / fy`.

/// Radial (`k1`, `k2`, `k3`) and tangential (`p1`, `p2`) coefficients of the `plumb_bob` model.
///
/// With `r² = x² + y²` and `R = 1 + k1 r² + k2 r⁴ + k3 r⁶` the model maps an ideal normalized
/// point `(x, y)` to the distorted point
/// `xd = x R + 2 p1 x y + p2 (r² + 2 x²)`, `yd = y R + p1 (r² + 2 y²) + 2 p2 x y`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Distortion {
    /// Second-order radial coefficient.
    pub k1: f64,
    /// Fourth-order radial coefficient.
    pub k2: f64,
    /// First tangential coefficient.
    pub p1: f64,
    /// Second tangential coefficient.
    pub p2: f64,
    /// Sixth-order radial coefficient.
    pub k3: f64,
}

/// Newton iterations allowed in [`Distortion::undistort`].
const MAX_ITERATIONS: usize = 50;
/// Residual (normalized units) at which [`Distortion::undistort`] stops.
const TOLERANCE: f64 = 1e-12;

impl Distortion {
    /// The coefficients in OpenCV order `[k1, k2, p1, p2, k3]`.
    pub fn coefficients(&self) -> [f64; 5] {
        [self.k1, self.k2, self.p1, self.p2, self.k3]
    }

    /// Whether every coefficient is exactly zero (the model is the identity).
    pub fn is_zero(&self) -> bool {
        self.coefficients().iter().all(|&c| c == 0.0)
    }

    /// Applies the distortion to the ideal normalized point `(x, y)`.
    #[inline]
    pub fn distort(&self, x: f64, y: f64) -> (f64, f64) {
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (self.k1 + r2 * (self.k2 + r2 * self.k3));
        let xd = x * radial + 2.0 * self.p1 * x * y + self.p2 * (r2 + 2.0 * x * x);
        let yd = y * radial + self.p1 * (r2 + 2.0 * y * y) + 2.0 * self.p2 * x * y;
        (xd, yd)
    }

    /// The distorted point and the Jacobian `[[dxd/dx, dxd/dy], [dyd/dx, dyd/dy]]`.
    #[inline]
    pub fn distort_with_jacobian(&self, x: f64, y: f64) -> ((f64, f64), [[f64; 2]; 2]) {
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (self.k1 + r2 * (self.k2 + r2 * self.k3));
        let d_radial = self.k1 + r2 * (2.0 * self.k2 + 3.0 * r2 * self.k3);
        let (p1, p2) = (self.p1, self.p2);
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
        (self.distort(x, y), j)
    }

    /// Inverts [`Distortion::distort`]: the ideal normalized point that distorts to `(xd, yd)`.
    ///
    /// Newton's method started at `(xd, yd)`, stopping when the residual is below 1e-12 or
    /// after 50 iterations. Where the model has no inverse (beyond the radius where strong
    /// distortion folds back), the iterate with the smallest residual is returned; callers that
    /// care can check the round trip. Non-finite input gives non-finite output.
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
            if det.abs() < 1e-300 {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn realistic() -> Distortion {
        Distortion {
            k1: -0.28,
            k2: 0.07,
            p1: 1e-4,
            p2: -2e-4,
            k3: 0.0,
        }
    }

    #[test]
    fn zero_is_identity() {
        let d = Distortion {
            k1: 0.0,
            k2: 0.0,
            p1: 0.0,
            p2: 0.0,
            k3: 0.0,
        };
        assert!(d.is_zero());
        assert!(!realistic().is_zero());
        assert_eq!(d.distort(0.3, -0.2), (0.3, -0.2));
        assert_eq!(d.undistort(0.3, -0.2), (0.3, -0.2));
    }

    #[test]
    fn round_trip_over_the_image() {
        // A 640x480 image with fx = fy = 500: normalized coordinates up to (0.64, 0.48).
        let d = realistic();
        let (fx, cx, cy) = (500.0, 319.5, 239.5);
        for v in (0..480).step_by(7) {
            for u in (0..640).step_by(7) {
                let (x, y) = ((u as f64 - cx) / fx, (v as f64 - cy) / fx);
                let (xd, yd) = d.distort(x, y);
                let (xu, yu) = d.undistort(xd, yd);
                assert!((xu - x).abs() < 1e-9 && (yu - y).abs() < 1e-9, "({u},{v})");
                // And the other way: raw pixel -> ideal -> raw.
                let (xi, yi) = d.undistort(x, y);
                let (xr, yr) = d.distort(xi, yi);
                assert!(
                    (xr - x).abs() < 1e-9 && (yr - y).abs() < 1e-9,
                    "raw ({u},{v})"
                );
            }
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let d = Distortion {
            k1: -0.3,
            k2: 0.1,
            p1: 2e-3,
            p2: -1e-3,
            k3: 0.02,
        };
        let (x, y, h) = (0.41, -0.27, 1e-6);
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
                assert!((j[r][c] - num[r][c]).abs() < 1e-7, "J[{r}][{c}]");
            }
        }
    }

    #[test]
    fn undistort_of_non_finite_input_does_not_panic() {
        let (x, _) = realistic().undistort(f64::NAN, 0.0);
        assert!(x.is_nan());
    }
}
