//! The parameter sections: `[checker]` (image-space predicate), `[render]` (synthetic
//! frames) and `[safety]` (re-planning on live frames). Every key has a documented default.

use serde::{Deserialize, Serialize};

use super::rules::Rules;
use crate::error::Result;

/// `[checker]`: parameters of the image-space collision predicate. Defaults apply when the
/// section or a key is missing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CheckerSection {
    /// θ, the number of cameras an obstacle may be masked in (`theta`, default 1);
    /// 0 <= θ < number of cameras.
    pub theta: u32,
    /// Difference threshold in grey levels, 0..=255 (`threshold`, default 25): foreground
    /// where max over channels |current − reference| > threshold.
    pub threshold: u32,
    /// Dilation of the robot silhouette in pixels (`robot_margin_px`, default 2).
    pub robot_margin_px: u32,
    /// Growth of epipolar regions for calibration error, pixels (`epipolar_tolerance_px`,
    /// default 1.0, >= 0).
    pub epipolar_tolerance_px: f64,
    /// Largest image-space step between motion samples, pixels (`motion_step_px`, default
    /// 1.0, > 0).
    pub motion_step_px: f64,
    /// Radius of the morphological opening of the difference image, pixels (`opening_px`,
    /// default 0 = off).
    pub opening_px: u32,
    /// Foreground blobs smaller than this many pixels are removed (`min_blob_px`, default 0 =
    /// off).
    pub min_blob_px: u32,
    /// The collision predicate (`method`): `"hull"` (the θ-hull, default) or `"paper"` (the
    /// paper's image-space predicate with Table 1 cases).
    pub method: MethodKind,
    /// Leaf voxel edge of the θ-hull and leaf box edge of the robot's sphere cover, metres
    /// (`hull_voxel_m`, default 0.02, >= 0.001).
    pub hull_voxel_m: f64,
    /// Growth of the θ-hull's voxel footprints, pixels (`hull_tolerance_px`, default: the
    /// robot margin; at least the robot margin).
    pub hull_tolerance_px: Option<f64>,
}

/// `[checker] method`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MethodKind {
    /// The θ-hull.
    Hull,
    /// The paper's predicate.
    Paper,
}

impl MethodKind {
    /// The checker's method.
    pub fn method(self) -> argus_checker::Method {
        match self {
            MethodKind::Hull => argus_checker::Method::Hull,
            MethodKind::Paper => argus_checker::Method::Paper,
        }
    }
}

impl Default for CheckerSection {
    /// The checker's own defaults ([`argus_checker::CheckerConfig::default`]).
    fn default() -> Self {
        let c = argus_checker::CheckerConfig::default();
        Self {
            theta: c.theta as u32,
            threshold: u32::from(c.threshold),
            robot_margin_px: c.robot_margin_px,
            epipolar_tolerance_px: c.epipolar_tolerance_px,
            motion_step_px: c.motion_step_px,
            opening_px: c.opening_px,
            min_blob_px: c.min_blob_px,
            method: match c.method {
                argus_checker::Method::Hull => MethodKind::Hull,
                argus_checker::Method::Paper => MethodKind::Paper,
            },
            hull_voxel_m: c.hull_voxel_m,
            hull_tolerance_px: c.hull_tolerance_px,
        }
    }
}

impl CheckerSection {
    /// The threshold as a grey level (validation guarantees it fits).
    pub fn threshold_level(&self) -> u8 {
        u8::try_from(self.threshold).unwrap_or(u8::MAX)
    }

    /// Checks ranges; `cameras` is the number of `[[camera]]` entries (θ < C is checked only
    /// when there is at least one camera).
    pub(crate) fn validate(&self, cameras: usize, r: &Rules<'_>) -> Result<()> {
        r.ensure(self.threshold <= 255, "checker.threshold", || {
            format!("must be in 0..=255, got {}", self.threshold)
        })?;
        if cameras > 0 {
            r.ensure((self.theta as usize) < cameras, "checker.theta", || {
                format!(
                    "must be less than the number of cameras ({cameras}), got {}",
                    self.theta
                )
            })?;
        }
        r.non_negative("checker.epipolar_tolerance_px", self.epipolar_tolerance_px)?;
        r.ensure(
            self.hull_voxel_m.is_finite() && self.hull_voxel_m >= 0.001,
            "checker.hull_voxel_m",
            || format!("must be finite and >= 0.001, got {:?}", self.hull_voxel_m),
        )?;
        if let Some(t) = self.hull_tolerance_px {
            r.ensure(
                t.is_finite() && t >= f64::from(self.robot_margin_px) && t <= 1000.0,
                "checker.hull_tolerance_px",
                || {
                    format!(
                        "must be finite, at least robot_margin_px ({}) and at most 1000, got {t:?}",
                        self.robot_margin_px
                    )
                },
            )?;
        }
        r.positive("checker.motion_step_px", self.motion_step_px)
    }
}

/// `[render]`: synthetic frame rendering (synthetic scenes only).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RenderSection {
    /// Standard deviation of Gaussian pixel noise in grey levels (`noise_sigma`, >= 0; when
    /// not given 0 for still frames and [`RUN_NOISE_SIGMA`] for the frames of a run).
    pub noise_sigma: Option<f64>,
    /// Seed of the noise generator (`seed`, default 1).
    pub seed: u64,
}

impl Default for RenderSection {
    fn default() -> Self {
        Self {
            noise_sigma: None,
            seed: 1,
        }
    }
}

/// Sensor noise of a run's frames when `[render] noise_sigma` is not given, grey levels: a
/// real camera's frames are never identical, and the frozen-frame check (a camera whose frame
/// equals its previous one cannot vouch for anything) is one rule for every source.
pub const RUN_NOISE_SIGMA: f64 = 1.5;

impl RenderSection {
    /// Checks ranges.
    pub(crate) fn validate(&self, r: &Rules<'_>) -> Result<()> {
        match self.noise_sigma {
            Some(sigma) => r.non_negative("render.noise_sigma", sigma),
            None => Ok(()),
        }
    }

    /// The noise of still frames (the suite, `argus check`, `plan`): 0 unless given.
    pub fn still_noise(&self) -> f64 {
        self.noise_sigma.unwrap_or(0.0)
    }

    /// The noise of a run's frames: [`RUN_NOISE_SIGMA`] unless given.
    pub fn run_noise(&self) -> f64 {
        self.noise_sigma.unwrap_or(RUN_NOISE_SIGMA)
    }
}

/// `[safety]`: parameters for re-planning on live frames.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SafetySection {
    /// Assumed top speed of people, m/s (`v_max`, default 2.0, > 0).
    pub v_max: f64,
    /// Reaction latency, seconds (`latency`, default 0.05, > 0).
    pub latency: f64,
    /// Oldest acceptable frame, seconds (`max_frame_age`, default 0.1, > 0).
    pub max_frame_age: f64,
    /// A frame with more than this fraction foreground is blinded (`blinded_fraction`,
    /// default 0.9, in (0, 1]).
    pub blinded_fraction: f64,
}

impl Default for SafetySection {
    fn default() -> Self {
        Self {
            v_max: 2.0,
            latency: 0.05,
            max_frame_age: 0.1,
            blinded_fraction: 0.9,
        }
    }
}

impl SafetySection {
    /// Checks ranges.
    pub(crate) fn validate(&self, r: &Rules<'_>) -> Result<()> {
        r.positive("safety.v_max", self.v_max)?;
        r.positive("safety.latency", self.latency)?;
        r.ensure(
            self.blinded_fraction > 0.0 && self.blinded_fraction <= 1.0,
            "safety.blinded_fraction",
            || format!("must lie in (0, 1], got {:?}", self.blinded_fraction),
        )?;
        r.positive("safety.max_frame_age", self.max_frame_age)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn defaults_apply_per_key() {
        let c: CheckerSection = toml::from_str("theta = 0\nepipolar_tolerance_px = 2").unwrap();
        assert_eq!(
            c,
            CheckerSection {
                theta: 0,
                epipolar_tolerance_px: 2.0,
                ..Default::default()
            }
        );
        assert_eq!(CheckerSection::default().theta, 1);
        let s: SafetySection = toml::from_str("v_max = 1.6").unwrap();
        assert_eq!(
            s,
            SafetySection {
                v_max: 1.6,
                latency: 0.05,
                max_frame_age: 0.1,
                ..SafetySection::default()
            }
        );
        let r: RenderSection = toml::from_str("").unwrap();
        assert_eq!(
            r,
            RenderSection {
                noise_sigma: None,
                seed: 1
            }
        );
        assert_eq!((r.still_noise(), r.run_noise()), (0.0, RUN_NOISE_SIGMA));
        let r: RenderSection = toml::from_str("noise_sigma = 0").unwrap();
        assert_eq!((r.still_noise(), r.run_noise()), (0.0, 0.0));
    }

    #[test]
    fn ranges_name_the_field() {
        let rules = Rules::new(Path::new("s.toml"));
        let c = CheckerSection {
            threshold: 256,
            ..Default::default()
        };
        assert!(
            c.validate(2, &rules)
                .unwrap_err()
                .to_string()
                .contains("checker.threshold")
        );
        let c = CheckerSection {
            theta: 2,
            ..Default::default()
        };
        assert!(
            c.validate(2, &rules)
                .unwrap_err()
                .to_string()
                .contains("checker.theta")
        );
        assert!(c.validate(3, &rules).is_ok());
        let c = CheckerSection {
            motion_step_px: 0.0,
            ..Default::default()
        };
        assert!(
            c.validate(2, &rules)
                .unwrap_err()
                .to_string()
                .contains("checker.motion_step_px")
        );
        assert!(toml::from_str::<CheckerSection>("robot_margin_px = -1").is_err());
        let s = SafetySection {
            latency: 0.0,
            ..Default::default()
        };
        assert!(
            s.validate(&rules)
                .unwrap_err()
                .to_string()
                .contains("safety.latency")
        );
        let n = RenderSection {
            noise_sigma: Some(-1.0),
            seed: 1,
        };
        assert!(
            n.validate(&rules)
                .unwrap_err()
                .to_string()
                .contains("render.noise_sigma")
        );
        assert_eq!(CheckerSection::default().threshold_level(), 25);
    }
}
