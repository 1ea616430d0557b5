//! Per-joint velocity and acceleration limits, and the options of the time-optimal solver.

use crate::error::{PlannerError, Result};

/// Symmetric per-joint kinematic limits: `|q̇_j| ≤ velocity[j]` and `|q̈_j| ≤ acceleration[j]`.
///
/// Every entry must be finite and strictly positive, and both vectors must have one entry per
/// joint. [`TimingLimits::new`] checks the first two conditions; [`TimingLimits::validate`] also
/// checks the number of joints against a path.
#[derive(Debug, Clone, PartialEq)]
pub struct TimingLimits {
    /// Maximum joint speed, one entry per joint (units of the joint per second).
    pub velocity: Vec<f64>,
    /// Maximum joint acceleration, one entry per joint (units of the joint per second²).
    pub acceleration: Vec<f64>,
}

impl TimingLimits {
    /// Builds limits from per-joint velocity and acceleration bounds, validating them.
    pub fn new(velocity: Vec<f64>, acceleration: Vec<f64>) -> Result<Self> {
        let limits = Self {
            velocity,
            acceleration,
        };
        limits.validate(limits.velocity.len())?;
        Ok(limits)
    }

    /// Builds limits with the same bounds for each of `dof` joints.
    pub fn uniform(dof: usize, velocity: f64, acceleration: f64) -> Result<Self> {
        Self::new(vec![velocity; dof], vec![acceleration; dof])
    }

    /// The longest a safe stop along a straight segment takes from any speed within these
    /// limits, seconds: `max_j velocity[j] / acceleration[j]` (a segment's path limits
    /// `V = min_j vmax_j/|u_j|` and `A = min_j amax_j/|u_j|` give `V/A ≤ vmax_i/amax_i` for the
    /// joint `i` that sets `A`). Motions through blends are timed to keep every stop within it.
    pub fn stopping_time(&self) -> f64 {
        self.velocity
            .iter()
            .zip(&self.acceleration)
            .map(|(v, a)| v / a)
            .fold(0.0, f64::max)
    }

    /// Number of joints the limits are given for.
    pub fn dof(&self) -> usize {
        self.velocity.len()
    }

    /// Checks that both vectors have `dof` entries, all finite and strictly positive.
    pub fn validate(&self, dof: usize) -> Result<()> {
        if dof == 0 {
            return Err(PlannerError::EmptySpace);
        }
        for values in [&self.velocity, &self.acceleration] {
            if values.len() != dof {
                return Err(PlannerError::DofMismatch {
                    input: values.len(),
                    required: dof,
                });
            }
        }
        for (kind, values) in [
            ("velocity", &self.velocity),
            ("acceleration", &self.acceleration),
        ] {
            for (joint, &value) in values.iter().enumerate() {
                if !(value.is_finite() && value > 0.0) {
                    return Err(PlannerError::InvalidLimit { joint, kind, value });
                }
            }
        }
        Ok(())
    }
}

/// Options of [`time_optimal`](super::time_optimal).
#[derive(Debug, Clone, PartialEq)]
pub struct TimingOptions {
    /// Output sample rate in Hz (finite, positive). Default 125 Hz.
    pub rate_hz: f64,
    /// Number of path-parameter grid intervals per straight segment (at least 2). Default 100.
    /// On a blended path ([`time_optimal_blended`](super::time_optimal_blended)) every line gets
    /// this many and every blend a quarter as many (at least 2).
    ///
    /// Grid points are spaced as Chebyshev–Lobatto points `s_m = L sin²(π m / 2N)`, finer near
    /// the segment ends where the path speed leaves and returns to rest (uniformly on blends
    /// and on lines between two blends). The discretised problem
    /// is exact for the piecewise-constant path acceleration it represents, so a finer grid only
    /// recovers the time lost where the optimal profile switches between accelerating, coasting
    /// and braking inside a grid interval (a fraction of that interval's time per switch).
    pub grid_per_segment: usize,
}

impl Default for TimingOptions {
    fn default() -> Self {
        Self {
            rate_hz: 125.0,
            grid_per_segment: 100,
        }
    }
}

impl TimingOptions {
    /// Checks the options, naming the parameter at fault.
    pub fn validate(&self) -> Result<()> {
        crate::error::require_positive("rate_hz", self.rate_hz)?;
        if self.grid_per_segment < 2 {
            return Err(PlannerError::InvalidParameter {
                name: "grid_per_segment",
                value: self.grid_per_segment as f64,
                reason: "must be at least 2 (the path speed is zero at both ends of a segment)",
            });
        }
        Ok(())
    }
}
