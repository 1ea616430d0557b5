//! Summed-area tables of masks: how many pixels of a rectangle are set, in constant time.

use crate::mask::Mask;

/// Counts of set pixels over every rectangle of one mask.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AreaTable {
    width: u32,
    height: u32,
    /// The rectangle holding every set pixel (`x0, y0, x1, y1`), `None` for an empty mask.
    rect: Option<[u32; 4]>,
    /// Prefix sums over `rect`, `(rect width + 1) × (rect height + 1)`: entry `(x, y)` counts
    /// the set pixels of `rect`'s columns `< x` and rows `< y` (relative).
    sums: Vec<u32>,
}

/// The rectangle of the set pixels of `mask`, scanned afresh (a cached box may be stale).
fn set_rect(mask: &Mask) -> Option<[u32; 4]> {
    let mut r: Option<[u32; 4]> = None;
    for y in 0..mask.height() {
        let row = mask.row(y);
        let Some(first) = row.iter().position(|&w| w != 0) else {
            continue;
        };
        let last = row.iter().rposition(|&w| w != 0).unwrap_or(first);
        let x0 = first as u32 * 64 + row[first].trailing_zeros();
        let x1 = (last as u32 * 64 + 63 - row[last].leading_zeros()).min(mask.width() - 1);
        r = Some(match r {
            None => [x0, y, x1, y],
            Some([a, b, c, _]) => [a.min(x0), b, c.max(x1), y],
        });
    }
    r
}

impl AreaTable {
    /// The table of `mask`.
    pub fn new(mask: &Mask) -> Self {
        let (w, h) = (mask.width(), mask.height());
        let rect = set_rect(mask);
        let Some([x0, y0, x1, y1]) = rect else {
            return AreaTable {
                width: w,
                height: h,
                rect,
                sums: Vec::new(),
            };
        };
        let (rw, rh) = ((x1 - x0 + 1) as usize, (y1 - y0 + 1) as usize);
        let stride = rw + 1;
        let mut sums = vec![0u32; stride * (rh + 1)];
        for y in 0..rh {
            let row = mask.row(y0 + y as u32);
            let (above, here) = sums[y * stride..(y + 2) * stride].split_at_mut(stride);
            let mut run = 0u32;
            for x in 0..rw {
                let px = x0 as usize + x;
                run += ((row[px / 64] >> (px % 64)) & 1) as u32;
                here[x + 1] = above[x + 1] + run;
            }
        }
        AreaTable {
            width: w,
            height: h,
            rect,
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
        let Some([rx0, ry0, rx1, ry1]) = self.rect else {
            return 0;
        };
        // Clip to the rectangle of set pixels; outside it nothing is set.
        let (x0, y0, x1, y1) = (x0.max(rx0), y0.max(ry0), x1.min(rx1), y1.min(ry1));
        if x0 > x1 || y0 > y1 {
            return 0;
        }
        let (x0, y0, x1, y1) = (x0 - rx0, y0 - ry0, x1 - rx0, y1 - ry0);
        let s = (rx1 - rx0) as usize + 2;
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
        let f = AreaTable::new(&Mask::full(w, h));
        assert_eq!(f.count(5, 6, 9, 10), 25);
    }
}
