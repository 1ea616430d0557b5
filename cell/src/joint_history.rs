//! Measured joint states over time, for the robot's configuration at each camera's own
//! capture instant.
//!
//! Cameras and the joint-state publisher run on their own clocks and rates, so the state at
//! a frame's stamp lies between two measured samples. [`JointHistory::at`] interpolates
//! linearly between the samples that bracket the instant and never extrapolates: an instant
//! after the newest sample, before the oldest kept one, or between samples farther apart than
//! the allowed gap has no state, and the camera of that frame cannot be used. With
//! accelerations bounded by `a_j`, linear interpolation over a gap `g` is off by at most
//! `a_j · g² / 8` per joint ([`JointHistory::interpolation_bound`]), what the robot
//! silhouette's margin must absorb.

use std::collections::VecDeque;

use thiserror::Error;

/// Why the history has no joint state at an instant, or refused a sample.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum JointHistoryError {
    /// No sample yet.
    #[error("no joint state received yet")]
    Empty,
    /// Before the oldest sample kept.
    #[error("no joint state at {t} s: the oldest kept is at {first} s")]
    Before {
        /// The instant asked for.
        t: f64,
        /// The oldest sample's time.
        first: f64,
    },
    /// After the newest sample: a state there would be extrapolated.
    #[error("no joint state at {t} s yet: the newest is at {last} s (never extrapolated)")]
    After {
        /// The instant asked for.
        t: f64,
        /// The newest sample's time.
        last: f64,
    },
    /// The samples around the instant are too far apart.
    #[error("joint states around {t} s are {gap} s apart, more than the allowed {max_gap} s")]
    Gap {
        /// The instant asked for.
        t: f64,
        /// Time between the bracketing samples.
        gap: f64,
        /// The allowed gap.
        max_gap: f64,
    },
    /// A sample older than the newest one.
    #[error("joint state at {t} s runs back before the newest at {last} s")]
    RunsBack {
        /// The sample's time.
        t: f64,
        /// The newest sample's time.
        last: f64,
    },
    /// A sample of the wrong length.
    #[error("joint state of {got} values for a robot of {dof} joints")]
    Length {
        /// Values given.
        got: usize,
        /// Configuration joints.
        dof: usize,
    },
    /// A sample with a value or a time that is not finite.
    #[error("joint state at {t} s has a value or time that is not finite")]
    NotFinite {
        /// The sample's time.
        t: f64,
    },
    /// A parameter that is not positive and finite.
    #[error("joint history: {name} = {value} must be positive and finite")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
}

/// Measured joint states in time order (see the module docs).
#[derive(Clone, Debug)]
pub struct JointHistory {
    dof: usize,
    max_gap: f64,
    keep: f64,
    samples: VecDeque<(f64, Vec<f64>)>,
}

impl JointHistory {
    /// A history of a robot with `dof` joints that interpolates across gaps of at most
    /// `max_gap` seconds and keeps samples for `keep` seconds behind the newest.
    ///
    /// # Errors
    ///
    /// `max_gap` or `keep` not positive and finite.
    pub fn new(dof: usize, max_gap: f64, keep: f64) -> Result<Self, JointHistoryError> {
        for (name, value) in [("max_gap", max_gap), ("keep", keep)] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(JointHistoryError::Parameter { name, value });
            }
        }
        Ok(JointHistory {
            dof,
            max_gap,
            keep,
            samples: VecDeque::new(),
        })
    }

    /// Adds the state `q` measured at `t`; a sample at the newest time replaces it. Samples
    /// more than `keep` seconds older than `t` are forgotten (the two newest always stay).
    ///
    /// # Errors
    ///
    /// A sample of the wrong length, not finite, or older than the newest.
    pub fn push(&mut self, t: f64, q: &[f64]) -> Result<(), JointHistoryError> {
        if q.len() != self.dof {
            return Err(JointHistoryError::Length {
                got: q.len(),
                dof: self.dof,
            });
        }
        if !t.is_finite() || q.iter().any(|v| !v.is_finite()) {
            return Err(JointHistoryError::NotFinite { t });
        }
        match self.samples.back_mut() {
            Some((last, _)) if t < *last => {
                return Err(JointHistoryError::RunsBack { t, last: *last });
            }
            Some((last, values)) if t == *last => values.copy_from_slice(q),
            _ => self.samples.push_back((t, q.to_vec())),
        }
        while self.samples.len() > 2 && self.samples[1].0 < t - self.keep {
            self.samples.pop_front();
        }
        Ok(())
    }

    /// The newest sample.
    pub fn latest(&self) -> Option<(f64, &[f64])> {
        self.samples.back().map(|(t, q)| (*t, q.as_slice()))
    }

    /// The joint state at `t`: a sample's own values at its time, else the linear
    /// interpolation between the samples before and after `t`.
    ///
    /// # Errors
    ///
    /// No sample, `t` outside the samples kept (never extrapolated), or bracketing samples
    /// more than `max_gap` apart.
    pub fn at(&self, t: f64) -> Result<Vec<f64>, JointHistoryError> {
        let (Some(first), Some(last)) = (self.samples.front(), self.samples.back()) else {
            return Err(JointHistoryError::Empty);
        };
        if t.is_nan() || t < first.0 {
            return Err(JointHistoryError::Before { t, first: first.0 });
        }
        if t > last.0 {
            return Err(JointHistoryError::After { t, last: last.0 });
        }
        let after = self.samples.partition_point(|(ts, _)| *ts < t);
        let (t1, q1) = &self.samples[after];
        if *t1 == t {
            return Ok(q1.clone());
        }
        let (t0, q0) = &self.samples[after - 1];
        let gap = t1 - t0;
        if gap > self.max_gap {
            return Err(JointHistoryError::Gap {
                t,
                gap,
                max_gap: self.max_gap,
            });
        }
        let f = (t - t0) / gap;
        Ok(q0.iter().zip(q1).map(|(a, b)| a + f * (b - a)).collect())
    }

    /// Per joint, how far an interpolated state may be from the true one when joint `j`
    /// accelerates at most `acceleration[j]`: `a_j · max_gap² / 8`.
    pub fn interpolation_bound(&self, acceleration: &[f64]) -> Vec<f64> {
        acceleration
            .iter()
            .map(|a| a * self.max_gap * self.max_gap / 8.0)
            .collect()
    }
}

#[cfg(test)]
#[path = "joint_history_tests.rs"]
mod tests;
