//! Checker parameters (the `[checker]` section of a scenario, in memory).

use crate::robot::GeometrySource;
use crate::{CheckerError, Result};

/// Which collision predicate answers queries.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Method {
    /// The θ-hull: the robot against the 3-D set the cameras cannot vouch is free
    /// ([`crate::hull`]).
    #[default]
    Hull,
    /// The paper's image-space predicate with pseudo-obstacles (Table 1, generalised).
    Paper,
}

impl Method {
    /// `"hull"` or `"paper"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Method::Hull => "hull",
            Method::Paper => "paper",
        }
    }
}

/// Parameters of the difference images, silhouettes, reconstruction and predicate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckerConfig {
    /// Occlusion threshold θ: the most cameras an obstacle may be masked in (0 ≤ θ < C).
    pub theta: usize,
    /// Difference threshold in grey levels: foreground where some channel differs by more.
    pub threshold: u8,
    /// Dilation of every generated robot image, in pixels (slack for calibration and model error).
    pub robot_margin_px: u32,
    /// Growth of epipolar regions, in pixels (calibration error between cameras).
    pub epipolar_tolerance_px: f64,
    /// Largest image motion between motion-check samples, in pixels.
    pub motion_step_px: f64,
    /// Opening radius of the foreground noise suppression (0: off).
    pub opening_px: u32,
    /// Smallest foreground blob kept, in pixels (0: off).
    pub min_blob_px: u32,
    /// Which URDF geometry the silhouettes use.
    pub geometry: GeometrySource,
    /// The collision predicate.
    pub method: Method,
    /// Leaf voxel edge of the θ-hull and leaf box edge of the robot's sphere cover, metres.
    pub hull_voxel_m: f64,
    /// Growth of the θ-hull's voxel footprints, pixels (calibration error); `None`: the robot
    /// margin. Never below the robot margin.
    pub hull_tolerance_px: Option<f64>,
}

impl Default for CheckerConfig {
    fn default() -> Self {
        CheckerConfig {
            theta: 1,
            threshold: 25,
            robot_margin_px: 2,
            epipolar_tolerance_px: 1.0,
            motion_step_px: 1.0,
            opening_px: 0,
            min_blob_px: 0,
            geometry: GeometrySource::Visual,
            method: Method::default(),
            hull_voxel_m: Self::DEFAULT_HULL_VOXEL_M,
            hull_tolerance_px: None,
        }
    }
}

impl CheckerConfig {
    /// Default leaf voxel edge of the θ-hull, metres.
    pub const DEFAULT_HULL_VOXEL_M: f64 = 0.02;

    /// Half the side, in pixels, of the square each robot pixel covers in a generated robot
    /// image: the pixel's own half (0.5) plus the robot margin.
    pub fn robot_half_px(&self) -> f64 {
        0.5 + f64::from(self.robot_margin_px)
    }

    /// The θ-hull's footprint tolerance in pixels.
    pub fn hull_tolerance(&self) -> f64 {
        self.hull_tolerance_px
            .unwrap_or(f64::from(self.robot_margin_px))
    }

    /// Checks the parameters against `cameras` cameras.
    pub fn validate(&self, cameras: usize) -> Result<()> {
        if cameras < 2 {
            return Err(CheckerError::TooFewCameras { count: cameras });
        }
        if self.theta >= cameras {
            return Err(CheckerError::ThetaTooLarge {
                theta: self.theta,
                cameras,
            });
        }
        let bad = |what: &str, v: f64, reason: &str| CheckerError::InvalidParameter {
            what: format!("checker {what}"),
            value: format!("{v:?}"),
            reason: reason.into(),
        };
        if !(self.epipolar_tolerance_px.is_finite() && self.epipolar_tolerance_px >= 0.0) {
            return Err(bad(
                "epipolar_tolerance_px",
                self.epipolar_tolerance_px,
                "must be finite and >= 0",
            ));
        }
        if !(self.motion_step_px.is_finite() && self.motion_step_px > 0.0) {
            return Err(bad(
                "motion_step_px",
                self.motion_step_px,
                "must be finite and > 0",
            ));
        }
        if !(self.hull_voxel_m.is_finite() && self.hull_voxel_m >= 0.001) {
            return Err(bad(
                "hull_voxel_m",
                self.hull_voxel_m,
                "must be finite and >= 0.001",
            ));
        }
        if let Some(t) = self.hull_tolerance_px
            && !(t.is_finite() && t >= f64::from(self.robot_margin_px) && t <= 1000.0)
        {
            return Err(bad(
                "hull_tolerance_px",
                t,
                "must be finite, at least robot_margin_px and at most 1000",
            ));
        }
        Ok(())
    }

    /// C − θ: how many cameras must see an obstacle for a collision.
    pub fn min_obstacle_cameras(&self, cameras: usize) -> usize {
        cameras - self.theta
    }
}
