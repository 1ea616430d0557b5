//! The background: each camera's reference band (what its pixels look like with only the
//! static environment in view), apart from the rig so that it can be refreshed — only from
//! captures verified free of the robot and of people ([`crate::reference`] builds such
//! references for robots that cannot leave the view), never from live frames — and the
//! foreground of a frame against it (**frames become masks**).

use image::RgbImage;

use crate::difference::{ReferenceBand, suppress_noise};
use crate::mask::Mask;
use crate::robot_free_reference::BuiltReference;
use crate::{CheckerError, Result};

use super::Checker;

/// One reference band per camera (`None` until set).
#[derive(Clone, Debug, Default)]
pub struct Background {
    bands: Vec<Option<ReferenceBand>>,
}

impl Background {
    /// A background of `cameras` cameras, none set yet.
    pub fn new(cameras: usize) -> Self {
        Background {
            bands: vec![None; cameras],
        }
    }

    /// Camera `k`'s band, if set.
    pub fn band(&self, k: usize) -> Option<&ReferenceBand> {
        self.bands.get(k).and_then(Option::as_ref)
    }

    /// Whether every camera has a band.
    pub fn is_complete(&self) -> bool {
        self.bands.iter().all(Option::is_some)
    }
}

impl Checker {
    /// The background (every camera's reference band).
    pub fn background(&self) -> &Background {
        &self.background
    }

    /// Replaces the whole background, e.g. by one captured while the cell was verified free
    /// of the robot and of people; a background of another camera count, one missing a
    /// camera's band, or one whose bands were built for cameras of other names or sizes, is
    /// refused and the old one kept.
    pub fn set_background(&mut self, background: Background) -> Result<()> {
        if background.bands.len() != self.cameras().len() {
            return Err(CheckerError::CameraCountMismatch {
                what: "background bands".into(),
                given: background.bands.len(),
                cameras: self.cameras().len(),
            });
        }
        for (k, band) in background.bands.iter().enumerate() {
            match band {
                Some(band) => self.check_band(k, band)?,
                None => {
                    return Err(CheckerError::MissingReference {
                        camera: self.cameras()[k].name().into(),
                    });
                }
            }
        }
        self.background = background;
        Ok(())
    }

    fn check_band(&self, cam: usize, band: &ReferenceBand) -> Result<()> {
        let camera = &self.cameras()[cam];
        if band.camera() != camera.name() {
            return Err(CheckerError::ReferenceCamera {
                band: band.camera().into(),
                camera: camera.name().into(),
            });
        }
        camera.check_size("reference band", band.dimensions())
    }

    pub(crate) fn check_image(&self, cam: usize, what: &str, img: &RgbImage) -> Result<()> {
        self.cameras()[cam].check_size(what, img.dimensions())
    }

    /// Rectifies a raw frame of camera `cam` (a copy when the camera has no distortion).
    pub fn rectify(&self, cam: usize, raw: &RgbImage) -> Result<RgbImage> {
        self.check_image(cam, "frame", raw)?;
        Ok(self.rig.rectifier(cam).rectify(raw))
    }

    /// Sets the reference frames (raw, static environment only) of camera `cam`.
    pub fn set_reference(&mut self, cam: usize, raw: &[RgbImage]) -> Result<()> {
        let band = self.reference_band(cam, raw)?;
        self.set_reference_band(cam, band)
    }

    /// The reference band of camera `cam` from its raw reference frames (static environment
    /// only), without installing it: bands of several cameras can be built in parallel.
    pub fn reference_band(&self, cam: usize, raw: &[RgbImage]) -> Result<ReferenceBand> {
        let name = self.cameras()[cam].name();
        match self.rectified_references(cam, raw)? {
            None => ReferenceBand::new(name, raw),
            Some(rect) => ReferenceBand::from_frames(name, rect),
        }
    }

    /// [`Checker::reference_band`] taking the frames: with an identity rectification a
    /// single frame becomes the band without a copy.
    pub fn reference_band_from(&self, cam: usize, raw: Vec<RgbImage>) -> Result<ReferenceBand> {
        let name = self.cameras()[cam].name();
        let frames = self.rectified_references(cam, &raw)?.unwrap_or(raw);
        ReferenceBand::from_frames(name, frames)
    }

    /// Checks camera `cam`'s raw reference frames and rectifies them (`None`: its
    /// rectification is the identity, the frames are the band's as they are).
    fn rectified_references(&self, cam: usize, raw: &[RgbImage]) -> Result<Option<Vec<RgbImage>>> {
        for (k, r) in raw.iter().enumerate() {
            self.check_image(cam, &format!("reference frame {k}"), r)?;
        }
        let rectifier = self.rig.rectifier(cam);
        Ok((!rectifier.is_identity()).then(|| raw.iter().map(|r| rectifier.rectify(r)).collect()))
    }

    /// Installs a reference built from frames with the robot in view
    /// ([`Checker::build_reference`]) as camera `cam`'s: the pixels no frame saw free of the
    /// robot have no valid reference, so they show no foreground and count as unseen (the
    /// camera cannot vouch for them) instead of showing the robot as an obstacle once it has
    /// moved away.
    ///
    /// # Errors
    ///
    /// A reference of the wrong size.
    pub fn set_built_reference(&mut self, cam: usize, built: &BuiltReference) -> Result<()> {
        let band = self.reference_band(cam, std::slice::from_ref(&built.image))?;
        let mut never_free = built.never_free.clone();
        if (never_free.width(), never_free.height()) != built.image.dimensions() {
            return Err(CheckerError::image_size(
                "never-free mask".to_string(),
                self.cameras()[cam].name(),
                (never_free.width(), never_free.height()),
                built.image.dimensions(),
            ));
        }
        never_free.update_bbox();
        let rectifier = self.rig.rectifier(cam);
        let blind = if rectifier.is_identity() {
            never_free
        } else {
            // A rectified pixel that samples a blind raw pixel is blind: the rectified image of
            // the mask, any non-zero value, grown by a pixel (interpolation weights too small to
            // survive rounding still fall inside it).
            let raw = RgbImage::from_fn(built.image.width(), built.image.height(), |x, y| {
                if never_free.get(x, y) {
                    image::Rgb([255, 255, 255])
                } else {
                    image::Rgb([0, 0, 0])
                }
            });
            let rect = rectifier.rectify(&raw);
            let mut m = Mask::new(rect.width(), rect.height());
            for (x, y, p) in rect.enumerate_pixels() {
                if p.0 != [0, 0, 0] {
                    m.set(x, y, true);
                }
            }
            m.update_bbox();
            m.dilate_square(1)
        };
        // Pixels the rig cannot vouch for anyway are not the reference's to mark.
        let mut blind = blind;
        blind.and_not_assign(self.rig.unseen(cam));
        self.set_reference_band(cam, band.with_blind(blind)?)
    }

    /// Installs `band` ([`Checker::reference_band`]) as camera `cam`'s reference; a band
    /// built for a camera of another name or size is refused.
    pub fn set_reference_band(&mut self, cam: usize, band: ReferenceBand) -> Result<()> {
        self.check_band(cam, &band)?;
        self.background.bands[cam] = Some(band);
        Ok(())
    }

    /// The foreground of a raw current frame of camera `cam` against its reference, with
    /// noise suppression.
    pub fn foreground(&self, cam: usize, raw: &RgbImage) -> Result<Mask> {
        let mut fg = self.foreground_and_removed(cam, raw)?.0;
        // Without the unseen mask beside it, a pixel without a valid reference must count as
        // foreground (a scene built from this mask would otherwise take it as seen free).
        if let Some(b) = self.background.bands[cam].as_ref().and_then(|r| r.blind()) {
            fg.or_assign(b);
        }
        Ok(fg)
    }

    /// The suppressed foreground and the foreground pixels noise suppression removed. Removed
    /// pixels are "masked" (an obstacle there is not seen as object): the scene counts them
    /// with the pixels this camera cannot vouch for.
    pub(crate) fn foreground_and_removed(
        &self,
        cam: usize,
        raw: &RgbImage,
    ) -> Result<(Mask, Mask)> {
        let reference =
            self.background.bands[cam]
                .as_ref()
                .ok_or_else(|| CheckerError::MissingReference {
                    camera: self.cameras()[cam].name().into(),
                })?;
        self.check_image(cam, "frame", raw)?;
        let rectifier = &self.rig.rectifier(cam);
        let mut fg = if rectifier.is_identity() {
            reference.foreground(raw, self.config.threshold)
        } else {
            reference.foreground(&rectifier.rectify(raw), self.config.threshold)
        };
        if self.rig.unseen(cam).bbox().is_some() {
            fg.and_not_assign(self.rig.unseen(cam));
        }
        // Pixels without a valid reference: no foreground, and unseen.
        let blind = reference.blind();
        if let Some(b) = blind {
            fg.and_not_assign(b);
        }
        if self.config.opening_px == 0 && self.config.min_blob_px <= 1 {
            let none = match blind {
                Some(b) => b.clone(),
                None => Mask::new(fg.width(), fg.height()),
            };
            return Ok((fg, none));
        }
        let kept = suppress_noise(fg.clone(), self.config.opening_px, self.config.min_blob_px);
        let mut removed = fg;
        removed.and_not_assign(&kept);
        if let Some(b) = blind {
            removed.or_assign(b);
        }
        Ok((kept, removed))
    }
}
