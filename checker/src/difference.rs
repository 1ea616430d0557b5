//! Difference images: reference band per pixel, foreground, and noise suppression.

use image::RgbImage;

use crate::mask::Mask;
use crate::{CheckerError, Result};

/// The per-pixel, per-channel [min, max] band of one or more reference frames of a camera.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReferenceBand {
    /// The camera it was built for (checked when it is installed).
    camera: String,
    width: u32,
    height: u32,
    /// The lower bounds, RGB bytes row-major (the layout of an `RgbImage`).
    lo: Vec<u8>,
    /// The upper bounds; `None` when they equal `lo` (a single reference frame).
    hi: Option<Vec<u8>>,
    /// Pixels without a valid reference (hidden by the robot in every frame it was built
    /// from): they show no foreground and count as unseen.
    blind: Option<Mask>,
}

impl ReferenceBand {
    /// The band of `images` (all the same size; at least one) of camera `camera`: the band
    /// installs only on a camera of that name and size.
    pub fn new(camera: &str, images: &[RgbImage]) -> Result<Self> {
        let first = images
            .first()
            .ok_or_else(|| CheckerError::MissingReference {
                camera: camera.into(),
            })?;
        Self::build(
            camera,
            first.dimensions(),
            first.as_raw().clone(),
            &images[1..],
        )
    }

    /// [`ReferenceBand::new`] taking the frames: a single frame becomes the band without a
    /// copy.
    pub fn from_frames(camera: &str, mut images: Vec<RgbImage>) -> Result<Self> {
        if images.is_empty() {
            return Err(CheckerError::MissingReference {
                camera: camera.into(),
            });
        }
        let first = images.remove(0);
        let size = first.dimensions();
        Self::build(camera, size, first.into_raw(), &images)
    }

    /// The band of a first frame of `size` (its bytes `lo`) and the `rest`.
    fn build(camera: &str, size: (u32, u32), lo: Vec<u8>, rest: &[RgbImage]) -> Result<Self> {
        let (width, height) = size;
        let mut lo = lo;
        if rest.is_empty() {
            return Ok(ReferenceBand {
                camera: camera.into(),
                width,
                height,
                lo,
                hi: None,
                blind: None,
            });
        }
        let mut hi = lo.clone();
        for (k, img) in rest.iter().enumerate() {
            if img.dimensions() != (width, height) {
                return Err(CheckerError::image_size(
                    format!("reference frame {}", k + 1),
                    camera,
                    img.dimensions(),
                    (width, height),
                ));
            }
            for ((l, h), &p) in lo.iter_mut().zip(hi.iter_mut()).zip(img.as_raw()) {
                *l = (*l).min(p);
                *h = (*h).max(p);
            }
        }
        Ok(ReferenceBand {
            camera: camera.into(),
            width,
            height,
            lo,
            hi: Some(hi),
            blind: None,
        })
    }

    /// The same band with `blind` (the band's size) as the pixels it has no valid reference
    /// for: they show no foreground and the camera cannot vouch for them (they count as
    /// unseen, like pixels noise suppression removed).
    ///
    /// # Errors
    ///
    /// A mask of another size than the band.
    pub fn with_blind(mut self, blind: Mask) -> Result<Self> {
        if (blind.width(), blind.height()) != (self.width, self.height) {
            return Err(CheckerError::image_size(
                "reference blind mask".to_string(),
                &self.camera,
                (blind.width(), blind.height()),
                (self.width, self.height),
            ));
        }
        let mut blind = blind;
        blind.update_bbox();
        self.blind = Some(blind).filter(|b| b.bbox().is_some());
        Ok(self)
    }

    /// The pixels without a valid reference, if any.
    pub fn blind(&self) -> Option<&Mask> {
        self.blind.as_ref()
    }

    /// The camera it was built for.
    pub fn camera(&self) -> &str {
        &self.camera
    }

    /// Image size.
    pub fn dimensions(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Foreground: pixels where, in some channel, `current` lies more than `threshold` outside
    /// the band. `current` must have the band's size (checked by the caller).
    pub fn foreground(&self, current: &RgbImage, threshold: u8) -> Mask {
        let mut m = Mask::new(self.width, self.height);
        let w = self.width as usize;
        let raw = current.as_raw();
        // Per byte: outside [lo − t, hi + t]? (saturating bounds make impossible sides false.)
        // Padded with zeros to whole words of 64 pixels (192 bytes), never written.
        let mut out = vec![0u8; 3 * w.div_ceil(64) * 64];
        let upper = self.hi.as_deref().unwrap_or(&self.lo);
        for y in 0..self.height as usize {
            let rows = 3 * y * w..3 * (y + 1) * w;
            let (lo, hi, px) = (&self.lo[rows.clone()], &upper[rows.clone()], &raw[rows]);
            for (((o, &p), &l), &h) in out.iter_mut().zip(px).zip(lo).zip(hi) {
                *o = u8::from(p < l.saturating_sub(threshold))
                    | u8::from(p > h.saturating_add(threshold));
            }
            let row = m.row_mut(y as u32);
            for (word, chunk) in row.iter_mut().zip(out.chunks_exact(192)) {
                *word = pack_pixels(chunk);
            }
        }
        m.update_bbox();
        m
    }
}

/// The 64 flags `f` (each 0 or 1) as the bits of a word, flag `k` at bit `k`, eight at a time
/// (the tests' check of the multiplication).
#[cfg(test)]
fn pack_flags(f: &[u8]) -> u64 {
    let mut bits = 0u64;
    for (g, eight) in f.chunks_exact(8).enumerate() {
        bits |= pack_eight(eight) << (8 * g);
    }
    bits
}

/// Eight flags (bytes 0 or 1) as the low eight bits, flag `k` at bit `k`: one multiplication
/// gathers byte `k`'s low bit into bit `56 + k` (the other products fall below bit 56 without
/// carrying into it, or past bit 63).
#[inline]
fn pack_eight(eight: &[u8]) -> u64 {
    let x = u64::from_le_bytes(eight.try_into().unwrap_or([0; 8]));
    x.wrapping_mul(0x0102_0408_1020_4080) >> 56
}

/// Bit `k` (k < 4) of entry `i` is bit `3k` of `i`: gathers every third bit of 12.
const EVERY_THIRD: [u8; 4096] = {
    let mut t = [0u8; 4096];
    let mut i = 0;
    while i < 4096 {
        t[i] = ((i & 1) | (i >> 2 & 2) | (i >> 4 & 4) | (i >> 6 & 8)) as u8;
        i += 1;
    }
    t
};

/// 64 pixels' flags from their 192 per-channel flags `f` (bytes 0 or 1, three per pixel): bit
/// `k` is set when some channel of pixel `k` is. Per eight pixels the 24 channel flags are
/// packed into bits, each pixel's three ORed into its first, and every third bit gathered.
#[inline]
fn pack_pixels(f: &[u8]) -> u64 {
    let mut bits = 0u64;
    for (g, group) in f.chunks_exact(24).enumerate() {
        let p = pack_eight(&group[..8])
            | pack_eight(&group[8..16]) << 8
            | pack_eight(&group[16..]) << 16;
        let q = p | p >> 1 | p >> 2;
        let eight = u64::from(EVERY_THIRD[(q & 0xfff) as usize])
            | u64::from(EVERY_THIRD[(q >> 12 & 0xfff) as usize]) << 4;
        bits |= eight << (8 * g);
    }
    bits
}

/// Noise suppression: opening with a (2r+1)² square, then removal of 8-connected blobs
/// smaller than `min_blob_px` pixels. Both 0: the mask is returned as it is.
pub fn suppress_noise(mask: Mask, opening_px: u32, min_blob_px: u32) -> Mask {
    let mut m = if opening_px > 0 {
        mask.open_square(opening_px)
    } else {
        mask
    };
    if min_blob_px > 1 {
        m = remove_small_blobs(&m, min_blob_px as usize);
    }
    m
}

/// Removes 8-connected components with fewer than `min` pixels.
pub fn remove_small_blobs(mask: &Mask, min: usize) -> Mask {
    let (w, h) = (mask.width(), mask.height());
    let mut seen = Mask::new(w, h);
    let mut out = Mask::new(w, h);
    let mut stack = Vec::new();
    let mut blob = Vec::new();
    for (x, y) in mask.iter_ones() {
        if seen.get(x, y) {
            continue;
        }
        seen.set(x, y, true);
        stack.push((x, y));
        blob.clear();
        while let Some((cx, cy)) = stack.pop() {
            blob.push((cx, cy));
            for dy in -1i64..=1 {
                for dx in -1i64..=1 {
                    let (nx, ny) = (cx as i64 + dx, cy as i64 + dy);
                    if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                        continue;
                    }
                    let (nx, ny) = (nx as u32, ny as u32);
                    if mask.get(nx, ny) && !seen.get(nx, ny) {
                        seen.set(nx, ny, true);
                        stack.push((nx, ny));
                    }
                }
            }
        }
        if blob.len() >= min {
            for &(bx, by) in &blob {
                out.set(bx, by, true);
            }
        }
    }
    out.update_bbox();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgb;

    #[test]
    fn foreground_uses_largest_channel_difference_outside_the_band() {
        let a = RgbImage::from_pixel(4, 1, Rgb([100, 100, 100]));
        let b = RgbImage::from_pixel(4, 1, Rgb([120, 100, 100]));
        let band = ReferenceBand::new("cam", &[a, b]).unwrap();
        let mut cur = RgbImage::from_pixel(4, 1, Rgb([110, 100, 100]));
        cur.put_pixel(1, 0, Rgb([146, 100, 100])); // 26 above the band
        cur.put_pixel(2, 0, Rgb([145, 100, 100])); // 25: not more than the threshold
        cur.put_pixel(3, 0, Rgb([110, 100, 60])); // 40 below in blue
        let fg = band.foreground(&cur, 25);
        assert_eq!(
            (fg.get(0, 0), fg.get(1, 0), fg.get(2, 0), fg.get(3, 0)),
            (false, true, false, true)
        );
    }

    #[test]
    fn one_reference_frame_gives_the_band_of_that_frame_twice() {
        let mut a = RgbImage::from_pixel(70, 3, Rgb([100, 90, 80]));
        a.put_pixel(65, 2, Rgb([0, 255, 7]));
        let one = ReferenceBand::new("cam", std::slice::from_ref(&a)).unwrap();
        let two = ReferenceBand::new("cam", &[a.clone(), a.clone()]).unwrap();
        let mut cur = a.clone();
        for (x, y, v) in [
            (0, 0, 126),
            (1, 0, 125),
            (64, 1, 74),
            (65, 2, 30),
            (69, 2, 54),
        ] {
            cur.put_pixel(x, y, Rgb([v, 90, 80]));
        }
        for t in [0, 25, 255] {
            let (f1, f2) = (one.foreground(&cur, t), two.foreground(&cur, t));
            assert!((0..3).all(|y| (0..70).all(|x| f1.get(x, y) == f2.get(x, y))));
        }
        assert_eq!(one.foreground(&cur, 25).count(), 4);
    }

    #[test]
    fn reference_sizes_must_agree() {
        let a = RgbImage::new(4, 2);
        let b = RgbImage::new(4, 3);
        let e = ReferenceBand::new("cam1", &[a, b]).unwrap_err();
        assert!(e.to_string().contains("cam1"), "{e}");
        assert!(matches!(
            ReferenceBand::new("c", &[]),
            Err(CheckerError::MissingReference { .. })
        ));
    }

    /// Packing flags by multiplication sets exactly the bits of the flags, for every pattern
    /// of a byte's flags and random words.
    #[test]
    fn packed_flags_are_the_flags() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let plain = |f: &[u8]| (0..64).fold(0u64, |b, k| b | (u64::from(f[k]) << k));
        for pattern in 0..=255u32 {
            let f: Vec<u8> = (0..64).map(|k| ((pattern >> (k % 8)) & 1) as u8).collect();
            assert_eq!(pack_flags(&f), plain(&f), "{pattern:08b}");
        }
        for _ in 0..2000 {
            let f: Vec<u8> = (0..64).map(|_| u8::from(rng.random_bool(0.3))).collect();
            assert_eq!(pack_flags(&f), plain(&f));
        }
    }

    /// Packing pixels ORs each pixel's three channel flags into its bit, for random flags and
    /// for each channel alone.
    #[test]
    fn packed_pixels_are_the_pixels_flags() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(10);
        let plain = |f: &[u8]| {
            (0..64).fold(0u64, |b, k| {
                b | (u64::from(f[3 * k] | f[3 * k + 1] | f[3 * k + 2]) << k)
            })
        };
        for channel in 0..3 {
            for k in 0..64 {
                let mut f = vec![0u8; 192];
                f[3 * k + channel] = 1;
                assert_eq!(pack_pixels(&f), 1u64 << k, "pixel {k}, channel {channel}");
            }
        }
        for p in [0.02, 0.1, 0.3, 0.7] {
            for _ in 0..2000 {
                let f: Vec<u8> = (0..192).map(|_| u8::from(rng.random_bool(p))).collect();
                assert_eq!(pack_pixels(&f), plain(&f));
            }
        }
    }

    /// The foreground is the plain per-pixel rule on random frames and bands of widths that
    /// are and are not whole words.
    #[test]
    fn the_foreground_is_the_plain_rule() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(10);
        for w in [1u32, 63, 64, 65, 130, 200] {
            let frame = |rng: &mut rand_chacha::ChaCha8Rng| {
                RgbImage::from_fn(w, 3, |_, _| Rgb([rng.random(), rng.random(), rng.random()]))
            };
            let refs = [frame(&mut rng), frame(&mut rng)];
            let band = ReferenceBand::new("cam", &refs).unwrap();
            let cur = frame(&mut rng);
            for t in [0u8, 40, 255] {
                let fg = band.foreground(&cur, t);
                for y in 0..3 {
                    for x in 0..w {
                        let outside = (0..3).any(|c| {
                            let (a, b) = (refs[0].get_pixel(x, y)[c], refs[1].get_pixel(x, y)[c]);
                            let p = i32::from(cur.get_pixel(x, y)[c]);
                            p < i32::from(a.min(b)) - i32::from(t)
                                || p > i32::from(a.max(b)) + i32::from(t)
                        });
                        assert_eq!(fg.get(x, y), outside, "w {w} t {t} ({x}, {y})");
                    }
                }
            }
        }
    }

    /// Taking the frames builds the band borrowing them builds: the same foreground for every
    /// threshold and frame count, and the same errors.
    #[test]
    fn a_band_from_owned_frames_is_the_band_from_borrowed_ones() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let frame = |rng: &mut rand_chacha::ChaCha8Rng| {
            RgbImage::from_fn(67, 5, |_, _| {
                Rgb([rng.random(), rng.random(), rng.random()])
            })
        };
        for n in 1..4 {
            let frames: Vec<RgbImage> = (0..n).map(|_| frame(&mut rng)).collect();
            let (borrowed, owned) = (
                ReferenceBand::new("cam", &frames).unwrap(),
                ReferenceBand::from_frames("cam", frames.clone()).unwrap(),
            );
            let cur = frame(&mut rng);
            for t in [0, 25, 100, 255] {
                let (a, b) = (borrowed.foreground(&cur, t), owned.foreground(&cur, t));
                assert!((0..5).all(|y| (0..67).all(|x| a.get(x, y) == b.get(x, y))));
                assert_eq!(a.count(), b.count());
            }
            assert!(n > 1 || borrowed.foreground(&frames[0], 0).count() == 0);
        }
        let e = ReferenceBand::from_frames("cam1", vec![RgbImage::new(4, 2), RgbImage::new(4, 3)]);
        assert!(e.unwrap_err().to_string().contains("reference frame 1"));
        assert!(matches!(
            ReferenceBand::from_frames("c", Vec::new()),
            Err(CheckerError::MissingReference { .. })
        ));
    }

    #[test]
    fn small_blobs_go_large_ones_stay() {
        let mut m = Mask::new(10, 10);
        m.set(0, 0, true);
        m.set(1, 1, true); // diagonal neighbour: one blob of 2
        for y in 5..8 {
            m.set_span(y, 5, 7);
        }
        m.update_bbox();
        let r = remove_small_blobs(&m, 3);
        assert_eq!(r.count(), 9);
        assert_eq!(remove_small_blobs(&m, 2).count(), 11);
    }
}
