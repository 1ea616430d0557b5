//! Robot-free reference frames for robots that cannot leave the cell: several frames taken
//! with the robot at known, different joint states, each frame's robot image masked out, the
//! rest combined per pixel (median of the frames that saw the pixel free).

use image::{Rgb, RgbImage};

use crate::checker::Checker;
use crate::mask::Mask;
use crate::{CheckerError, Result};

/// A combined reference frame and the pixels no frame saw free of the robot.
#[derive(Clone, Debug, PartialEq)]
pub struct BuiltReference {
    /// The reference frame (raw camera geometry, like the inputs).
    pub image: RgbImage,
    /// Pixels hidden by the robot in every frame (they keep the first frame's value and will
    /// show up as foreground when the robot moves away: conservative, but worth fixing).
    pub never_free: Mask,
}

impl Checker {
    /// Builds a robot-free reference for camera `cam` from raw `frames`, each taken at the joint
    /// state beside it. The robot image used for masking is the dilated one, grown by one more
    /// pixel to cover the resampling between raw and rectified geometry.
    pub fn build_reference(
        &self,
        cam: usize,
        frames: &[(RgbImage, Vec<f64>)],
    ) -> Result<BuiltReference> {
        let camera = &self.cameras()[cam];
        let (w, h) = (camera.width(), camera.height());
        if frames.is_empty() {
            return Err(CheckerError::MissingReference {
                camera: camera.name().into(),
            });
        }
        let mut masks = Vec::with_capacity(frames.len());
        for (k, (img, q)) in frames.iter().enumerate() {
            camera.check_size(&format!("reference input frame {k}"), img.dimensions())?;
            let rect_mask = self.robot_image(cam, q)?.dilate_square(1);
            masks.push(self.raw_mask(cam, &rect_mask));
        }
        let mut image = RgbImage::new(w, h);
        let mut never_free = Mask::new(w, h);
        let mut values: Vec<[u8; 3]> = Vec::with_capacity(frames.len());
        for y in 0..h {
            for x in 0..w {
                values.clear();
                for ((img, _), m) in frames.iter().zip(&masks) {
                    if !m.get(x, y) {
                        values.push(img.get_pixel(x, y).0);
                    }
                }
                let px = if values.is_empty() {
                    never_free.set(x, y, true);
                    frames[0].0.get_pixel(x, y).0
                } else {
                    let mut out = [0u8; 3];
                    for (c, o) in out.iter_mut().enumerate() {
                        let mut ch: Vec<u8> = values.iter().map(|v| v[c]).collect();
                        ch.sort_unstable();
                        *o = ch[ch.len() / 2];
                    }
                    out
                };
                image.put_pixel(x, y, Rgb(px));
            }
        }
        never_free.update_bbox();
        Ok(BuiltReference { image, never_free })
    }

    /// A rectified-geometry mask carried over to raw pixels (nearest rectified pixel).
    fn raw_mask(&self, cam: usize, rect: &Mask) -> Mask {
        let camera = &self.cameras()[cam];
        if camera.distortion().is_none_or(|d| d.is_zero()) {
            return rect.clone();
        }
        let (w, h) = (camera.width(), camera.height());
        let mut m = Mask::new(w, h);
        for y in 0..h {
            for x in 0..w {
                let p = camera.undistorted_pixel(x as f64, y as f64);
                let (u, v) = (p.x.round(), p.y.round());
                if u >= 0.0 && v >= 0.0 && rect.get(u as u32, v as u32) {
                    m.set(x, y, true);
                }
            }
        }
        m.update_bbox();
        m
    }
}
