//! Summed-area tables of masks: how many pixels of a rectangle are set, in constant time.

use crate::mask::Mask;

/// Counts of set pixels over every rectangle of one mask.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AreaTable {
    width: u32,
    height: u32,
    /// `(width + 1) × (height + 1)` prefix sums: entry `(x, y)` counts the set pixels of
    /// columns `< x` and rows `< y`.
    sums: Vec<u32>,
}

impl AreaTable {
    /// The table of `mask`.
    pub fn new(mask: &Mask) -> Self {
        let (w, h) = (mask.width(), mask.height());
        let stride = w as usize + 1;
        let mut sums = vec![0u32; stride * (h as usize + 1)];
        for y in 0..h as usize {
            let row = mask.row(y as u32);
            let (above, here) = sums[y * stride..(y + 2) * stride].split_at_mut(stride);
            let mut run = 0u32;
            for x in 0..w as usize {
                run += ((row[x / 64] >> (x % 64)) & 1) as u32;
                here[x + 1] = above[x + 1] + run;
            }
        }
        AreaTable {
            width: w,
            height: h,
            sums,
        }
    }

    /// A table for a mask with every pixel set (without building the mask).
    pub fn full(width: u32, height: u32) -> Self {
        let stride = width as usize + 1;
        let mut sums = vec![0u32; stride * (height as usize + 1)];
        for y in 1..=height as usize {
            for x in 1..=width as usize {
                sums[y * stride + x] = (x * y) as u32;
            }
        }
        AreaTable {
            width,
            height,
            sums,
        }
    }

    /// Image width.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Set pixels in columns `x0..=x1`, rows `y0..=y1` (the caller keeps them in the image).
    #[inline]
    pub fn count(&self, x0: u32, y0: u32, x1: u32, y1: u32) -> u32 {
        debug_assert!(x0 <= x1 && y0 <= y1 && x1 < self.width && y1 < self.height);
        let s = self.width as usize + 1;
        let at = |x: u32, y: u32| self.sums[y as usize * s + x as usize];
        // Wrapping: the inclusion-exclusion is exact modulo 2^32 and the true count fits.
        at(x1 + 1, y1 + 1)
            .wrapping_sub(at(x0, y1 + 1))
            .wrapping_sub(at(x1 + 1, y0))
            .wrapping_add(at(x0, y0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_match_a_pixel_loop() {
        let (w, h) = (131, 37);
        let mut m = Mask::new(w, h);
        let mut s = 12345u64;
        for y in 0..h {
            for x in 0..w {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                if s >> 61 == 0 {
                    m.set(x, y, true);
                }
            }
        }
        m.update_bbox();
        let t = AreaTable::new(&m);
        for (x0, y0, x1, y1) in [
            (0, 0, w - 1, h - 1),
            (3, 4, 3, 4),
            (60, 2, 70, 30),
            (127, 0, 130, 36),
        ] {
            let mut n = 0;
            for y in y0..=y1 {
                for x in x0..=x1 {
                    n += m.get(x, y) as u32;
                }
            }
            assert_eq!(t.count(x0, y0, x1, y1), n, "({x0},{y0})-({x1},{y1})");
        }
        let f = AreaTable::full(w, h);
        assert_eq!(f, AreaTable::new(&Mask::full(w, h)));
        assert_eq!(f.count(5, 6, 9, 10), 25);
    }
}
