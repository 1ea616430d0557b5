//! What a checker's images cost in memory, estimated before anything is allocated, so that a
//! cell of many large cameras is one clear error instead of an aborted allocation.
//!
//! Measured peaks of `argus check` (eight cameras at 320×240 to 2560×1920): the θ-hull needs
//! about 10 bytes per camera pixel (frames, rectification maps, reference bands, masks, the
//! hull's summed-area tables); the paper's method about 8 + 9·C bytes per pixel, because
//! its reconstruction keeps per-pixel depth ranges for every pair of cameras. The estimate
//! uses [`HULL_BYTES_PER_PIXEL`] and [`PAPER_BYTES_PER_PIXEL`] + C · [`PAPER_BYTES_PER_PIXEL_PER_CAMERA`],
//! a little above those figures.

use crate::camera::Camera;
use crate::config::Method;

/// Bytes per camera pixel under the θ-hull.
pub const HULL_BYTES_PER_PIXEL: u64 = 12;
/// Bytes per camera pixel under the paper's method, before the per-camera term.
pub const PAPER_BYTES_PER_PIXEL: u64 = 10;
/// Bytes per camera pixel and camera under the paper's method (pairwise reconstruction).
pub const PAPER_BYTES_PER_PIXEL_PER_CAMERA: u64 = 10;
/// The most a checker may be estimated to need, whatever the machine has (16 GiB).
pub const MEMORY_LIMIT: u64 = 16 << 30;

/// The estimated peak memory of a checker of `cameras` under `method`, bytes.
pub fn estimated_bytes(cameras: &[Camera], method: Method) -> u64 {
    let pixels: u64 = cameras
        .iter()
        .map(|c| u64::from(c.width()) * u64::from(c.height()))
        .sum();
    let per_pixel = match method {
        Method::Hull => HULL_BYTES_PER_PIXEL,
        Method::Paper => {
            PAPER_BYTES_PER_PIXEL + PAPER_BYTES_PER_PIXEL_PER_CAMERA * cameras.len() as u64
        }
    };
    pixels.saturating_mul(per_pixel)
}

/// The memory a checker may use here: [`MEMORY_LIMIT`], or less when the system reports less
/// available (Linux `MemAvailable`).
pub fn memory_limit() -> u64 {
    available_bytes().map_or(MEMORY_LIMIT, |a| a.min(MEMORY_LIMIT))
}

fn available_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Intrinsics;

    fn camera(name: &str, w: u32, h: u32) -> Camera {
        let k = Intrinsics {
            fx: f64::from(w),
            fy: f64::from(w),
            cx: f64::from(w) / 2.0,
            cy: f64::from(h) / 2.0,
            width: w,
            height: h,
        };
        let pose = Camera::pose_look_at([3.0, 0.0, 1.0], [0.0, 0.0, 0.5], [0.0, 0.0, 1.0]).unwrap();
        Camera::new(name, k, None, pose).unwrap()
    }

    #[test]
    fn the_estimate_grows_with_pixels_and_pairs() {
        let four: Vec<Camera> = (0..4).map(|k| camera(&format!("c{k}"), 640, 480)).collect();
        let px = 4 * 640 * 480;
        assert_eq!(estimated_bytes(&four, Method::Hull), px * 12);
        assert_eq!(estimated_bytes(&four, Method::Paper), px * (10 + 40));
        assert!(memory_limit() <= MEMORY_LIMIT && memory_limit() > 0);
    }
}
