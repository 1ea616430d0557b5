//! Lens models shared by the camera module's unit tests.

use super::Distortion;

/// A webcam's barrel distortion (`plumb_bob`).
pub(crate) fn barrel() -> Distortion {
    Distortion::PlumbBob {
        k1: -0.28,
        k2: 0.07,
        p1: 1e-4,
        p2: -2e-4,
        k3: 0.0,
    }
}

/// A depth sensor's rational model (the magnitudes an Azure Kinect publishes).
pub(crate) fn rational() -> Distortion {
    Distortion::RationalPolynomial {
        k1: 0.52,
        k2: -2.6,
        p1: 3e-4,
        p2: -1e-4,
        k3: 1.5,
        k4: 0.4,
        k5: -2.4,
        k6: 1.45,
    }
}

/// A rational model with only the second-order terms `k1` (numerator) and `k4`
/// (denominator).
pub(crate) fn second_order_rational(k1: f64, k4: f64) -> Distortion {
    Distortion::RationalPolynomial {
        k1,
        k2: 0.0,
        p1: 0.0,
        p2: 0.0,
        k3: 0.0,
        k4,
        k5: 0.0,
        k6: 0.0,
    }
}

/// A fisheye lens (a 190° lens's coefficients are of this size).
pub(crate) fn fisheye() -> Distortion {
    Distortion::Equidistant {
        k1: -0.013,
        k2: 0.021,
        k3: -0.012,
        k4: 0.002,
    }
}
