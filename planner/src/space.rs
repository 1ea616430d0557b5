//! The joint space: per-joint bounds, a (weighted) Euclidean metric, interpolation, sampling and
//! validation of configurations.

use rand::{Rng, RngExt};

use crate::error::{PlannerError, Result};

/// A box-bounded joint space `[lower_i, upper_i]` for each joint `i`.
///
/// Distances are Euclidean in joint space, optionally with per-joint weights:
/// `d(a, b) = sqrt(sum_i w_i (a_i - b_i)^2)`. The metric satisfies the triangle inequality, which
/// path shortcutting relies on.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpace {
    lower: Vec<f64>,
    upper: Vec<f64>,
    names: Vec<String>,
    weights: Option<Vec<f64>>,
}

impl JointSpace {
    /// Builds a space from per-joint bounds and names.
    ///
    /// `names` may be empty (joints are then named `j0`, `j1`, ...); otherwise it must have one
    /// entry per joint. Bounds must be finite and ordered.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>, names: Vec<String>) -> Result<Self> {
        if lower.is_empty() {
            return Err(PlannerError::EmptySpace);
        }
        if upper.len() != lower.len() {
            return Err(PlannerError::DofMismatch {
                input: upper.len(),
                required: lower.len(),
            });
        }
        let names = if names.is_empty() {
            (0..lower.len()).map(|i| format!("j{i}")).collect()
        } else if names.len() != lower.len() {
            return Err(PlannerError::DofMismatch {
                input: names.len(),
                required: lower.len(),
            });
        } else {
            names
        };
        for (joint, (&lo, &hi)) in lower.iter().zip(&upper).enumerate() {
            for value in [lo, hi] {
                if !value.is_finite() {
                    return Err(PlannerError::NotFinite { joint, value });
                }
            }
            if lo > hi {
                return Err(PlannerError::InvertedBounds {
                    joint,
                    lower: lo,
                    upper: hi,
                });
            }
        }
        Ok(Self {
            lower,
            upper,
            names,
            weights: None,
        })
    }

    /// Builds an unnamed space of `dof` joints, each bounded by `[lower, upper]`.
    pub fn uniform(dof: usize, lower: f64, upper: f64) -> Result<Self> {
        Self::new(vec![lower; dof], vec![upper; dof], Vec::new())
    }

    /// Sets per-joint distance weights (finite, positive, one per joint).
    pub fn with_weights(mut self, weights: Vec<f64>) -> Result<Self> {
        if weights.len() != self.dof() {
            return Err(PlannerError::DofMismatch {
                input: weights.len(),
                required: self.dof(),
            });
        }
        for (joint, &value) in weights.iter().enumerate() {
            if !(value.is_finite() && value > 0.0) {
                return Err(PlannerError::InvalidWeight { joint, value });
            }
        }
        self.weights = Some(weights);
        Ok(self)
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.lower.len()
    }

    /// Lower bounds, one per joint.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds, one per joint.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Joint names, one per joint.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Per-joint distance weights, if any were set.
    pub fn weights(&self) -> Option<&[f64]> {
        self.weights.as_deref()
    }

    /// Distance between two configurations of this space (weighted Euclidean).
    ///
    /// Both slices must have [`dof`](Self::dof) entries; extra entries are ignored.
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        debug_assert_eq!(a.len(), self.dof());
        debug_assert_eq!(b.len(), self.dof());
        let sq: f64 = match &self.weights {
            None => a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum(),
            Some(w) => a
                .iter()
                .zip(b)
                .zip(w)
                .map(|((x, y), w)| w * (x - y) * (x - y))
                .sum(),
        };
        sq.sqrt()
    }

    /// Writes `a + t (b - a)` into `out` (`t` in `[0, 1]` gives a point on the segment).
    pub fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
            *o = x + t * (y - x);
        }
    }

    /// Writes a configuration drawn uniformly from the bounds into `out`.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R, out: &mut [f64]) {
        for ((o, &lo), &hi) in out.iter_mut().zip(&self.lower).zip(&self.upper) {
            *o = if hi > lo {
                rng.random_range(lo..hi)
            } else {
                lo
            };
        }
    }

    /// Checks a configuration: right length, every value finite and within bounds.
    pub fn validate(&self, q: &[f64]) -> Result<()> {
        if q.len() != self.dof() {
            return Err(PlannerError::DofMismatch {
                input: q.len(),
                required: self.dof(),
            });
        }
        for (joint, ((&value, &min), &max)) in
            q.iter().zip(&self.lower).zip(&self.upper).enumerate()
        {
            if !value.is_finite() {
                return Err(PlannerError::NotFinite { joint, value });
            }
            if value < min || value > max {
                return Err(PlannerError::OutOfBounds {
                    joint,
                    value,
                    min,
                    max,
                });
            }
        }
        Ok(())
    }
}

/// Unweighted Euclidean distance between two joint vectors of equal length.
pub fn euclidean(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn rejects_bad_bounds() {
        assert_eq!(
            JointSpace::new(vec![0.0], vec![f64::INFINITY], vec![]),
            Err(PlannerError::NotFinite {
                joint: 0,
                value: f64::INFINITY
            })
        );
        assert!(matches!(
            JointSpace::new(vec![1.0], vec![0.0], vec![]),
            Err(PlannerError::InvertedBounds { joint: 0, .. })
        ));
        assert_eq!(
            JointSpace::new(vec![], vec![], vec![]),
            Err(PlannerError::EmptySpace)
        );
        assert!(matches!(
            JointSpace::new(vec![0.0; 2], vec![1.0; 2], vec!["a".into()]),
            Err(PlannerError::DofMismatch {
                input: 1,
                required: 2
            })
        ));
    }

    #[test]
    fn validates_configurations() {
        let s = JointSpace::uniform(2, -1.0, 1.0).unwrap();
        assert!(s.validate(&[0.0, 0.5]).is_ok());
        assert_eq!(
            s.validate(&[0.0]),
            Err(PlannerError::DofMismatch {
                input: 1,
                required: 2
            })
        );
        assert!(matches!(
            s.validate(&[0.0, f64::NAN]),
            Err(PlannerError::NotFinite { joint: 1, .. })
        ));
        assert_eq!(
            s.validate(&[2.0, 0.0]),
            Err(PlannerError::OutOfBounds {
                joint: 0,
                value: 2.0,
                min: -1.0,
                max: 1.0
            })
        );
    }

    #[test]
    fn metric_interpolation_sampling() {
        let s = JointSpace::uniform(2, -1.0, 1.0).unwrap();
        assert!((s.distance(&[0.0, 0.0], &[0.3, 0.4]) - 0.5).abs() < 1e-12);
        let w = s.clone().with_weights(vec![4.0, 1.0]).unwrap();
        assert!((w.distance(&[0.0, 0.0], &[0.5, 0.0]) - 1.0).abs() < 1e-12);
        assert!(s.clone().with_weights(vec![0.0, 1.0]).is_err());
        let mut out = [0.0; 2];
        s.interpolate(&[0.0, 0.0], &[1.0, -1.0], 0.25, &mut out);
        assert_eq!(out, [0.25, -0.25]);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..100 {
            s.sample(&mut rng, &mut out);
            assert!(s.validate(&out).is_ok());
        }
    }
}
