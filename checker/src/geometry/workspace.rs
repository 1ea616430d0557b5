//! The workspace box the cameras vouch for, grown by a tolerance.

use nalgebra::{Point3, Vector3};

/// Axis-aligned workspace box in world coordinates with its tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkspaceBox {
    /// Lower corner.
    pub min: Point3<f64>,
    /// Upper corner.
    pub max: Point3<f64>,
    /// Growth applied for the outside-the-workspace rule and the epipolar clipping (metres).
    pub tolerance: f64,
}

impl WorkspaceBox {
    /// The default tolerance, 0.02 m.
    pub const DEFAULT_TOLERANCE: f64 = 0.02;

    /// Builds a box; every coordinate must be finite, `min < max`, and the tolerance `>= 0`.
    pub fn new(min: Point3<f64>, max: Point3<f64>, tolerance: f64) -> crate::Result<Self> {
        for k in 0..3 {
            if !(min[k].is_finite() && max[k].is_finite() && min[k] < max[k]) {
                return Err(crate::CheckerError::InvalidParameter {
                    what: "workspace".into(),
                    value: format!(
                        "min {:?} max {:?}",
                        min.coords.as_slice(),
                        max.coords.as_slice()
                    ),
                    reason: "min must be below max on every axis".into(),
                });
            }
        }
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            return Err(crate::CheckerError::InvalidParameter {
                what: "workspace tolerance".into(),
                value: format!("{tolerance:?}"),
                reason: "must be finite and >= 0".into(),
            });
        }
        Ok(Self {
            min,
            max,
            tolerance,
        })
    }

    /// Lower corner of the box grown by `tolerance`.
    pub fn grown_min(&self) -> Point3<f64> {
        self.min - Vector3::repeat(self.tolerance)
    }

    /// Upper corner of the box grown by `tolerance`.
    pub fn grown_max(&self) -> Point3<f64> {
        self.max + Vector3::repeat(self.tolerance)
    }

    /// The 8 corners of the grown box.
    pub fn grown_corners(&self) -> [Point3<f64>; 8] {
        super::box_corners(self.grown_min(), self.grown_max())
    }

    /// Whether `p` lies in the box grown by `tolerance + extra` (`extra` may be negative).
    #[inline]
    pub fn contains_grown(&self, p: &Point3<f64>, extra: f64) -> bool {
        let g = self.tolerance + extra;
        (0..3).all(|k| p[k] >= self.min[k] - g && p[k] <= self.max[k] + g)
    }

    /// Clips the ray `origin + t * dir`, t >= 0, to the grown box: `Some((t_entry, t_exit))`.
    pub fn clip_ray(&self, origin: &Point3<f64>, dir: &Vector3<f64>) -> Option<(f64, f64)> {
        let (a, b) = (self.grown_min(), self.grown_max());
        let mut t0 = 0.0_f64;
        let mut t1 = f64::INFINITY;
        for k in 0..3 {
            if dir[k] == 0.0 {
                if origin[k] < a[k] || origin[k] > b[k] {
                    return None;
                }
                continue;
            }
            let inv = 1.0 / dir[k];
            let (mut ta, mut tb) = ((a[k] - origin[k]) * inv, (b[k] - origin[k]) * inv);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
            if t0 > t1 {
                return None;
            }
        }
        Some((t0, t1))
    }
}

/// The box `[-0.5, 0.5]² × [0, 1]` with the default tolerance, for unit tests.
#[cfg(test)]
pub(crate) fn unit_box() -> WorkspaceBox {
    WorkspaceBox {
        min: Point3::new(-0.5, -0.5, 0.0),
        max: Point3::new(0.5, 0.5, 1.0),
        tolerance: WorkspaceBox::DEFAULT_TOLERANCE,
    }
}
