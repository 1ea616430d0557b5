//! Frame health: whether a camera's newest frame can vouch for anything.
//!
//! A camera whose frame is **missing**, older than the allowed age (**stale**), identical to its
//! previous frame within a tolerance (**frozen**: a hung driver re-sending its buffer), or
//! **blinded** (nearly all foreground, or no contrast at all: covered, dark or saturated) cannot
//! vouch for any pixel. The live scene then counts all its pixels as obstacle and pseudo-obstacle
//! hits (see [`Checker::live_scene`](crate::Checker::live_scene)).

use image::RgbImage;

use crate::{CheckerError, Result};

/// Thresholds of the frame-health check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HealthConfig {
    /// Oldest acceptable frame, seconds (capture time to frame-set time; also the largest
    /// allowed capture time *after* the frame-set time, a clock that runs ahead).
    pub max_frame_age: f64,
    /// A frame whose every byte differs by at most this many grey levels from the camera's
    /// previous frame is frozen. `None` turns the check off (noise-free synthetic frames of a
    /// still scene are legitimately identical; real sensors never are).
    pub frozen_tolerance: Option<u8>,
    /// A frame with more than this fraction of its valid pixels foreground is blinded.
    pub blinded_fraction: f64,
    /// A frame whose grey levels span less than this (1st to 99th percentile) is blinded.
    pub min_contrast: u8,
}

impl Default for HealthConfig {
    fn default() -> Self {
        HealthConfig {
            max_frame_age: 0.1,
            frozen_tolerance: Some(0),
            blinded_fraction: 0.9,
            min_contrast: 8,
        }
    }
}

impl HealthConfig {
    /// Checks the ranges, naming the parameter at fault.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: &str, v: f64, reason: &str| CheckerError::InvalidParameter {
            what: format!("health {what}"),
            value: format!("{v:?}"),
            reason: reason.into(),
        };
        if !(self.max_frame_age.is_finite() && self.max_frame_age > 0.0) {
            return Err(bad(
                "max_frame_age",
                self.max_frame_age,
                "must be a positive number of seconds",
            ));
        }
        if !(self.blinded_fraction > 0.0 && self.blinded_fraction <= 1.0) {
            return Err(bad(
                "blinded_fraction",
                self.blinded_fraction,
                "must lie in (0, 1]",
            ));
        }
        Ok(())
    }
}

/// The health of one camera's frame in one frame set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CameraHealth {
    /// The frame can be used.
    Ok,
    /// No frame arrived.
    Missing,
    /// The frame's capture time is too far from the frame-set time.
    Stale {
        /// Frame-set time minus capture time, seconds (negative: captured "in the future").
        age_s: f64,
    },
    /// Identical (within the tolerance) to the camera's previous frame.
    Frozen,
    /// Nearly all foreground.
    Blinded {
        /// Foreground fraction of the valid pixels.
        fraction: f64,
    },
    /// No contrast: covered, dark or saturated.
    NoContrast {
        /// Grey-level spread between the 1st and 99th percentile.
        spread: u8,
    },
}

impl CameraHealth {
    /// Whether the camera can vouch for its pixels.
    pub fn is_ok(&self) -> bool {
        matches!(self, CameraHealth::Ok)
    }

    /// A short machine-readable name: `ok`, `missing`, `stale`, `frozen`, `blinded`, `no_contrast`.
    pub fn as_str(&self) -> &'static str {
        match self {
            CameraHealth::Ok => "ok",
            CameraHealth::Missing => "missing",
            CameraHealth::Stale { .. } => "stale",
            CameraHealth::Frozen => "frozen",
            CameraHealth::Blinded { .. } => "blinded",
            CameraHealth::NoContrast { .. } => "no_contrast",
        }
    }
}

impl std::fmt::Display for CameraHealth {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CameraHealth::Ok => write!(f, "ok"),
            CameraHealth::Missing => write!(f, "frame missing"),
            CameraHealth::Stale { age_s } => write!(f, "frame stale ({:.3} s old)", age_s),
            CameraHealth::Frozen => write!(f, "frame frozen (identical to the previous one)"),
            CameraHealth::Blinded { fraction } => {
                write!(f, "blinded ({:.1} % foreground)", 100.0 * fraction)
            }
            CameraHealth::NoContrast { spread } => {
                write!(f, "no contrast (grey levels span {spread})")
            }
        }
    }
}

/// One camera's input to a live frame set.
#[derive(Clone, Copy, Debug)]
pub struct LiveFrame<'a> {
    /// The raw frame, or `None` when none arrived.
    pub image: Option<&'a RgbImage>,
    /// Capture time, seconds, on the clock of the frame-set time.
    pub stamp: f64,
    /// The robot's joint state at `stamp`, when the camera captured at another instant than
    /// the frame set's joint state was taken (streams that are not synchronised); `None`: the
    /// frame set's joint state.
    pub joints: Option<&'a [f64]>,
}

impl<'a> LiveFrame<'a> {
    /// A frame captured at `stamp`, with the robot at the frame set's joint state.
    pub fn new(image: &'a RgbImage, stamp: f64) -> Self {
        LiveFrame {
            image: Some(image),
            stamp,
            joints: None,
        }
    }

    /// No frame arrived for this camera (`stamp`: the frame-set time).
    pub fn missing(stamp: f64) -> Self {
        LiveFrame {
            image: None,
            stamp,
            joints: None,
        }
    }

    /// The same frame with the robot's joint state at its capture.
    pub fn with_joints(self, joints: &'a [f64]) -> Self {
        LiveFrame {
            joints: Some(joints),
            ..self
        }
    }
}

/// Remembers each camera's previous frame for the frozen check.
#[derive(Clone, Debug, Default)]
pub struct HealthMonitor {
    previous: Vec<Option<RgbImage>>,
}

impl HealthMonitor {
    /// A monitor for `cameras` cameras that has seen no frame yet.
    pub fn new(cameras: usize) -> Self {
        HealthMonitor {
            previous: vec![None; cameras],
        }
    }

    /// Forgets all previous frames.
    pub fn reset(&mut self) {
        self.previous.iter_mut().for_each(|p| *p = None);
    }

    /// The checks that need only the raw frame (missing, stale, frozen, no contrast); remembers
    /// the frame for the next frozen check.
    pub(crate) fn check_raw(
        &mut self,
        cam: usize,
        frame: &LiveFrame<'_>,
        now: f64,
        config: &HealthConfig,
    ) -> CameraHealth {
        if self.previous.len() <= cam {
            self.previous.resize(cam + 1, None);
        }
        let Some(image) = frame.image else {
            return CameraHealth::Missing;
        };
        let age_s = now - frame.stamp;
        if !age_s.is_finite() || age_s.abs() > config.max_frame_age {
            return CameraHealth::Stale { age_s };
        }
        let frozen = match (&self.previous[cam], config.frozen_tolerance) {
            (Some(prev), Some(tol)) => same_within(prev, image, tol),
            _ => false,
        };
        match &mut self.previous[cam] {
            Some(prev) if prev.dimensions() == image.dimensions() => {
                prev.copy_from_slice(image.as_raw());
            }
            slot => *slot = Some(image.clone()),
        }
        if frozen {
            return CameraHealth::Frozen;
        }
        let spread = grey_spread(image);
        if spread < config.min_contrast {
            return CameraHealth::NoContrast { spread };
        }
        CameraHealth::Ok
    }
}

/// Whether every byte of `a` and `b` differs by at most `tol` (false for different sizes).
fn same_within(a: &RgbImage, b: &RgbImage, tol: u8) -> bool {
    a.dimensions() == b.dimensions()
        && a.as_raw()
            .iter()
            .zip(b.as_raw())
            .all(|(&x, &y)| x.abs_diff(y) <= tol)
}

/// Spread of the grey levels (mean of the channels) between the 1st and 99th percentile.
fn grey_spread(image: &RgbImage) -> u8 {
    let mut hist = [0usize; 256];
    for p in image.as_raw().chunks_exact(3) {
        let g = (p[0] as u16 + p[1] as u16 + p[2] as u16) / 3;
        hist[g as usize] += 1;
    }
    let n: usize = hist.iter().sum();
    if n == 0 {
        return 0;
    }
    let cut = n / 100;
    let past_cut = |acc: &mut usize, g: usize| {
        *acc += hist[g];
        *acc > cut
    };
    let mut acc = 0;
    let lo = (0..256).find(|&g| past_cut(&mut acc, g)).unwrap_or(0);
    let mut acc = 0;
    let hi = (0..256).rev().find(|&g| past_cut(&mut acc, g)).unwrap_or(0);
    hi.saturating_sub(lo) as u8
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgb;

    fn textured(w: u32, h: u32) -> RgbImage {
        RgbImage::from_fn(w, h, |x, y| {
            Rgb([(x * 7 % 200) as u8, (y * 5 % 180) as u8, 90])
        })
    }

    #[test]
    fn missing_stale_frozen_dark_and_ok_are_told_apart() {
        let cfg = HealthConfig::default();
        let mut m = HealthMonitor::new(1);
        let img = textured(40, 30);
        let frame = |image, stamp| LiveFrame {
            image,
            stamp,
            joints: None,
        };
        assert_eq!(
            m.check_raw(0, &frame(None, 1.0), 1.0, &cfg),
            CameraHealth::Missing
        );
        assert!(matches!(
            m.check_raw(0, &frame(Some(&img), 0.5), 1.0, &cfg),
            CameraHealth::Stale { .. }
        ));
        assert_eq!(
            m.check_raw(0, &frame(Some(&img), 1.0), 1.0, &cfg),
            CameraHealth::Ok
        );
        // The same bytes again: frozen.
        assert_eq!(
            m.check_raw(0, &frame(Some(&img), 1.03), 1.03, &cfg),
            CameraHealth::Frozen
        );
        // One byte changed by 1 level is no longer frozen at tolerance 0 ...
        let mut moved = img.clone();
        moved.get_pixel_mut(3, 3).0[0] += 1;
        assert_eq!(
            m.check_raw(0, &frame(Some(&moved), 1.06), 1.06, &cfg),
            CameraHealth::Ok
        );
        // ... but is within tolerance 2.
        let loose = HealthConfig {
            frozen_tolerance: Some(2),
            ..cfg
        };
        assert_eq!(
            m.check_raw(0, &frame(Some(&img), 1.09), 1.09, &loose),
            CameraHealth::Frozen
        );
        // A black frame has no contrast.
        let black = RgbImage::new(40, 30);
        assert!(matches!(
            m.check_raw(0, &frame(Some(&black), 1.1), 1.1, &cfg),
            CameraHealth::NoContrast { spread: 0 }
        ));
        // Frozen check off: identical frames pass.
        let off = HealthConfig {
            frozen_tolerance: None,
            ..cfg
        };
        assert_eq!(
            m.check_raw(0, &frame(Some(&img), 1.2), 1.2, &off),
            CameraHealth::Ok
        );
        assert_eq!(
            m.check_raw(0, &frame(Some(&img), 1.3), 1.3, &off),
            CameraHealth::Ok
        );
    }

    #[test]
    fn frames_from_the_future_are_stale_too() {
        let cfg = HealthConfig::default();
        let mut m = HealthMonitor::new(1);
        let img = textured(8, 8);
        let f = LiveFrame {
            image: Some(&img),
            stamp: 2.0,
            joints: None,
        };
        assert!(
            matches!(m.check_raw(0, &f, 1.0, &cfg), CameraHealth::Stale { age_s } if age_s < 0.0)
        );
        let nan = LiveFrame {
            image: Some(&img),
            stamp: f64::NAN,
            joints: None,
        };
        assert!(matches!(
            m.check_raw(0, &nan, 1.0, &cfg),
            CameraHealth::Stale { .. }
        ));
    }

    #[test]
    fn spread_ignores_the_extreme_percent() {
        // 98 % mid grey, 1 % black, 1 % white: spread 0 within the percentiles.
        let img = RgbImage::from_fn(100, 10, |x, y| {
            let v = match (x, y) {
                (0..=9, 0) => 0,
                (0..=9, 1) => 255,
                _ => 128,
            };
            Rgb([v, v, v])
        });
        assert_eq!(grey_spread(&img), 0);
        assert!(grey_spread(&textured(64, 64)) > 100);
    }

    #[test]
    fn config_ranges_are_checked() {
        assert!(HealthConfig::default().validate().is_ok());
        let bad = HealthConfig {
            max_frame_age: 0.0,
            ..Default::default()
        };
        assert!(bad.validate().is_err());
        let bad = HealthConfig {
            blinded_fraction: 1.5,
            ..Default::default()
        };
        assert!(bad.validate().is_err());
    }
}
