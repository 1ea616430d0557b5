//! Summed-area tables of masks: how many pixels of a rectangle are set, in constant time.

use crate::mask::Mask;

/// Set-pixel counts of one rectangle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Pixels of A = O ∪ the other masks.
    pub masked: u32,
    /// Pixels of O.
    pub obstacle: u32,
}

/// Counts of the obstacle pixels O and of A = O ∪ (other masks) over every rectangle of one
/// image, side by side so that one rectangle reads four entries.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AreaTable {
    width: u32,
    height: u32,
    /// The rectangle holding every pixel of A (`x0, y0, x1, y1`), `None` when A is empty. O
    /// lies inside A, so it holds every pixel of O too.
    rect: Option<[u32; 4]>,
    /// Prefix sums over `rect`, `(rect width + 1) × (rect height + 1)`: entry `(x, y)` counts
    /// the pixels of A and of O in `rect`'s columns `< x` and rows `< y` (relative).
    sums: Vec<Counts>,
}

/// Row `y` of `first ∪ rest` into `row`.
fn union_row(first: &Mask, rest: &[&Mask], y: u32, row: &mut Vec<u64>) {
    row.clear();
    row.extend_from_slice(first.row(y));
    for m in rest {
        for (a, b) in row.iter_mut().zip(m.row(y)) {
            *a |= b;
        }
    }
}

/// The rectangle of the set pixels of `first ∪ rest`, scanned afresh (a cached box may be
/// stale).
fn set_rect(first: &Mask, rest: &[&Mask], row: &mut Vec<u64>) -> Option<[u32; 4]> {
    let width = first.width();
    let mut r: Option<[u32; 4]> = None;
    for y in 0..first.height() {
        union_row(first, rest, y, row);
        let Some(first) = row.iter().position(|&w| w != 0) else {
            continue;
        };
        let last = row.iter().rposition(|&w| w != 0).unwrap_or(first);
        let x0 = first as u32 * 64 + row[first].trailing_zeros();
        let x1 = (last as u32 * 64 + 63 - row[last].leading_zeros()).min(width - 1);
        if x0 > x1 {
            // Only bits past the image's width (a mask never sets them): nothing here.
            continue;
        }
        r = Some(match r {
            None => [x0, y, x1, y],
            Some([a, b, c, _]) => [a.min(x0), b, c.max(x1), y],
        });
    }
    r
}

impl AreaTable {
    /// The table of O = `obstacle` and A = O ∪ every mask of `rest`.
    ///
    /// # Panics
    ///
    /// If the masks' sizes differ (a scene's masks share their camera's size).
    pub fn new(obstacle: &Mask, rest: &[&Mask]) -> Self {
        let (w, h) = (obstacle.width(), obstacle.height());
        assert!(
            rest.iter().all(|m| m.width() == w && m.height() == h),
            "masks of one camera share its image size"
        );
        let mut a_row = Vec::new();
        let rect = set_rect(obstacle, rest, &mut a_row);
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
        let mut sums = vec![Counts::default(); stride * (rh + 1)];
        for y in 0..rh {
            union_row(obstacle, rest, y0 + y as u32, &mut a_row);
            let o_row = obstacle.row(y0 + y as u32);
            let (above, here) = sums[y * stride..(y + 2) * stride].split_at_mut(stride);
            let mut run = Counts::default();
            for x in 0..rw {
                let px = x0 as usize + x;
                let (word, bit) = (px / 64, px % 64);
                run.masked += ((a_row[word] >> bit) & 1) as u32;
                run.obstacle += ((o_row[word] >> bit) & 1) as u32;
                here[x + 1] = Counts {
                    masked: above[x + 1].masked + run.masked,
                    obstacle: above[x + 1].obstacle + run.obstacle,
                };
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

    /// Pixels of A and of O in columns `x0..=x1`, rows `y0..=y1` (the caller keeps them in
    /// the image).
    #[inline]
    pub fn count(&self, x0: u32, y0: u32, x1: u32, y1: u32) -> Counts {
        debug_assert!(x0 <= x1 && y0 <= y1 && x1 < self.width && y1 < self.height);
        let Some([rx0, ry0, rx1, ry1]) = self.rect else {
            return Counts::default();
        };
        // Clip to the rectangle of A; outside it nothing is set.
        let (x0, y0, x1, y1) = (x0.max(rx0), y0.max(ry0), x1.min(rx1), y1.min(ry1));
        if x0 > x1 || y0 > y1 {
            return Counts::default();
        }
        let (x0, y0, x1, y1) = (x0 - rx0, y0 - ry0, x1 - rx0, y1 - ry0);
        let s = (rx1 - rx0) as usize + 2;
        let at = |x: u32, y: u32| self.sums[y as usize * s + x as usize];
        let (a, b, c, d) = (
            at(x1 + 1, y1 + 1),
            at(x0, y1 + 1),
            at(x1 + 1, y0),
            at(x0, y0),
        );
        // Wrapping: the inclusion-exclusion is exact modulo 2^32 and the true count fits.
        let sum = |f: fn(&Counts) -> u32| {
            f(&a)
                .wrapping_sub(f(&b))
                .wrapping_sub(f(&c))
                .wrapping_add(f(&d))
        };
        Counts {
            masked: sum(|c| c.masked),
            obstacle: sum(|c| c.obstacle),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A mask with about one pixel in `1 << k` set inside columns `xs`, rows `ys`.
    fn random_mask(
        w: u32,
        h: u32,
        xs: std::ops::Range<u32>,
        ys: std::ops::Range<u32>,
        k: u32,
        seed: u64,
    ) -> Mask {
        let mut m = Mask::new(w, h);
        let mut s = seed;
        for y in ys {
            for x in xs.clone() {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                if s >> (64 - k) == 0 {
                    m.set(x, y, true);
                }
            }
        }
        m.update_bbox();
        m
    }

    #[test]
    fn counts_match_a_pixel_loop() {
        let (w, h) = (131, 37);
        // O in the middle, the other two masks reaching farther out on either side: A's
        // rectangle is wider than O's and the table must still count O exactly.
        let o = random_mask(w, h, 40..90, 5..30, 2, 12345);
        let r = random_mask(w, h, 3..70, 0..20, 3, 777);
        let u = random_mask(w, h, 80..131, 10..37, 4, 99);
        let empty = Mask::new(w, h);
        let cases: [(&Mask, Vec<&Mask>); 4] = [
            (&o, vec![&r, &u]),
            (&o, vec![]),
            (&empty, vec![&r]),
            (&empty, vec![&empty]),
        ];
        let mut s = 5u64;
        let mut next = |n: u32| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 33) % u64::from(n)) as u32
        };
        for (first, rest) in &cases {
            let t = AreaTable::new(first, rest);
            let mut rects = vec![
                (0, 0, w - 1, h - 1),
                (3, 4, 3, 4),
                (60, 2, 70, 30),
                (127, 0, 130, 36),
            ];
            for _ in 0..3000 {
                let (a, b) = (next(w), next(w));
                let (c, d) = (next(h), next(h));
                rects.push((a.min(b), c.min(d), a.max(b), c.max(d)));
            }
            for (x0, y0, x1, y1) in rects {
                let mut n = Counts::default();
                for y in y0..=y1 {
                    for x in x0..=x1 {
                        let f = first.get(x, y);
                        n.obstacle += f as u32;
                        n.masked += (f || rest.iter().any(|m| m.get(x, y))) as u32;
                    }
                }
                assert_eq!(t.count(x0, y0, x1, y1), n, "({x0},{y0})-({x1},{y1})");
            }
        }
        let f = AreaTable::new(&Mask::full(w, h), &[]);
        assert_eq!(
            f.count(5, 6, 9, 10),
            Counts {
                masked: 25,
                obstacle: 25
            }
        );
    }
}
