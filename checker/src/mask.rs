//! Binary images as rows of `u64` words, with a cached bounding box.
//!
//! Every per-pixel set in the pipeline (foreground, robot, obstacle, pseudo-obstacle, valid
//! area) is a [`Mask`]. Span queries AND word by word and stop at the first hit.

/// An inclusive pixel rectangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    /// Leftmost column.
    pub x0: u32,
    /// Top row.
    pub y0: u32,
    /// Rightmost column (inclusive).
    pub x1: u32,
    /// Bottom row (inclusive).
    pub y1: u32,
}

/// A binary image, row-major, 64 pixels per word, bit `x % 64` of word `x / 64`.
#[derive(Clone, PartialEq, Eq)]
pub struct Mask {
    width: u32,
    height: u32,
    stride: usize,
    words: Vec<u64>,
    bbox: Option<PixelRect>,
}

impl std::fmt::Debug for Mask {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Mask({}x{}, {} set, bbox {:?})",
            self.width,
            self.height,
            self.count(),
            self.bbox
        )
    }
}

/// Bits `a..=b` (both < 64) of a word.
#[inline]
fn bit_range(a: u32, b: u32) -> u64 {
    let hi = if b >= 63 {
        u64::MAX
    } else {
        (1u64 << (b + 1)) - 1
    };
    hi & !((1u64 << a) - 1)
}

impl Mask {
    /// An empty mask.
    pub fn new(width: u32, height: u32) -> Self {
        let stride = (width as usize).div_ceil(64);
        Mask {
            width,
            height,
            stride,
            words: vec![0; stride * height as usize],
            bbox: None,
        }
    }

    /// A mask with every pixel set.
    pub fn full(width: u32, height: u32) -> Self {
        let mut m = Mask::new(width, height);
        for y in 0..height {
            m.set_span(y, 0, width.saturating_sub(1));
        }
        m.update_bbox();
        m
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Whether `(x, y)` is set; out-of-range pixels are unset.
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> bool {
        x < self.width
            && y < self.height
            && self.words[y as usize * self.stride + (x / 64) as usize] >> (x % 64) & 1 == 1
    }

    /// Sets or clears `(x, y)`; out of range is ignored. Call [`Mask::update_bbox`] after edits.
    #[inline]
    pub fn set(&mut self, x: u32, y: u32, value: bool) {
        if x < self.width && y < self.height {
            let w = &mut self.words[y as usize * self.stride + (x / 64) as usize];
            if value {
                *w |= 1 << (x % 64);
            } else {
                *w &= !(1 << (x % 64));
            }
        }
    }

    /// Sets pixels `x0..=x1` of row `y` (clipped to the image).
    pub fn set_span(&mut self, y: u32, x0: u32, x1: u32) {
        if y >= self.height || x0 > x1 || x0 >= self.width {
            return;
        }
        let x1 = x1.min(self.width - 1);
        let row = &mut self.words[y as usize * self.stride..][..self.stride];
        let (w0, w1) = ((x0 / 64) as usize, (x1 / 64) as usize);
        for (k, w) in row.iter_mut().enumerate().take(w1 + 1).skip(w0) {
            let a = if k == w0 { x0 % 64 } else { 0 };
            let b = if k == w1 { x1 % 64 } else { 63 };
            *w |= bit_range(a, b);
        }
    }

    /// Whether any pixel `x0..=x1` of row `y` is set (clipped to the image).
    #[inline]
    pub fn any_in_span(&self, y: u32, x0: u32, x1: u32) -> bool {
        if y >= self.height || x0 > x1 || x0 >= self.width {
            return false;
        }
        let x1 = x1.min(self.width - 1);
        let row = &self.words[y as usize * self.stride..][..self.stride];
        let (w0, w1) = ((x0 / 64) as usize, (x1 / 64) as usize);
        if w0 == w1 {
            return row[w0] & bit_range(x0 % 64, x1 % 64) != 0;
        }
        if row[w0] & bit_range(x0 % 64, 63) != 0 || row[w1] & bit_range(0, x1 % 64) != 0 {
            return true;
        }
        row[w0 + 1..w1].iter().any(|&w| w != 0)
    }

    /// The words of row `y`.
    pub fn row(&self, y: u32) -> &[u64] {
        &self.words[y as usize * self.stride..][..self.stride]
    }

    /// Mutable words of row `y`; call [`Mask::update_bbox`] afterwards.
    pub fn row_mut(&mut self, y: u32) -> &mut [u64] {
        &mut self.words[y as usize * self.stride..][..self.stride]
    }

    /// Clears every pixel.
    pub fn clear(&mut self) {
        self.words.fill(0);
        self.bbox = None;
    }

    /// Number of set pixels.
    pub fn count(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether no pixel is set.
    pub fn is_empty(&self) -> bool {
        self.words.iter().all(|&w| w == 0)
    }

    /// The cached bounding box of the set pixels (valid after [`Mask::update_bbox`]).
    pub fn bbox(&self) -> Option<PixelRect> {
        self.bbox
    }

    /// Recomputes the cached bounding box.
    pub fn update_bbox(&mut self) {
        let mut r: Option<PixelRect> = None;
        for y in 0..self.height {
            let row = self.row(y);
            let Some(first) = row.iter().position(|&w| w != 0) else {
                continue;
            };
            let last = row.iter().rposition(|&w| w != 0).unwrap_or(first);
            let x0 = first as u32 * 64 + row[first].trailing_zeros();
            let x1 = last as u32 * 64 + 63 - row[last].leading_zeros();
            r = Some(match r {
                None => PixelRect {
                    x0,
                    y0: y,
                    x1,
                    y1: y,
                },
                Some(b) => PixelRect {
                    x0: b.x0.min(x0),
                    y0: b.y0,
                    x1: b.x1.max(x1),
                    y1: y,
                },
            });
        }
        self.bbox = r;
    }

    fn same_size(&self, other: &Mask) {
        assert!(
            self.width == other.width && self.height == other.height,
            "mask sizes differ"
        );
    }

    /// `self |= other`.
    pub fn or_assign(&mut self, other: &Mask) {
        self.same_size(other);
        self.words
            .iter_mut()
            .zip(&other.words)
            .for_each(|(a, b)| *a |= b);
        self.update_bbox();
    }

    /// `self &= other`.
    pub fn and_assign(&mut self, other: &Mask) {
        self.same_size(other);
        self.words
            .iter_mut()
            .zip(&other.words)
            .for_each(|(a, b)| *a &= b);
        self.update_bbox();
    }

    /// `self &= !other`.
    pub fn and_not_assign(&mut self, other: &Mask) {
        self.same_size(other);
        self.words
            .iter_mut()
            .zip(&other.words)
            .for_each(|(a, b)| *a &= !b);
        self.update_bbox();
    }

    /// The complement (every unset pixel set).
    pub fn complement(&self) -> Mask {
        let mut m = Mask::full(self.width, self.height);
        m.and_not_assign(self);
        m
    }

    /// Whether `self` and `other` share a set pixel.
    pub fn intersects(&self, other: &Mask) -> bool {
        self.same_size(other);
        self.words.iter().zip(&other.words).any(|(a, b)| a & b != 0)
    }

    /// Iterates over the set pixels in row-major order.
    pub fn iter_ones(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        let rows = match self.bbox {
            Some(b) => b.y0..b.y1 + 1,
            None if self.is_empty() => 0..0,
            None => 0..self.height,
        };
        rows.flat_map(move |y| {
            self.row(y).iter().enumerate().flat_map(move |(k, &w)| {
                let mut w = w;
                std::iter::from_fn(move || {
                    if w == 0 {
                        return None;
                    }
                    let b = w.trailing_zeros();
                    w &= w - 1;
                    Some((k as u32 * 64 + b, y))
                })
            })
        })
    }

    /// Dilation with a (2r+1)x(2r+1) square.
    pub fn dilate_square(&self, r: u32) -> Mask {
        if r == 0 {
            return self.clone();
        }
        // Horizontal pass per row, then vertical pass over rows.
        let mut h = Mask::new(self.width, self.height);
        for y in 0..self.height {
            for (s, e) in self.runs(y) {
                h.set_span(y, s.saturating_sub(r), e + r);
            }
        }
        // Vertical pass: OR over the window [y − r, y + r] for every word column, in O(height)
        // per column whatever r is (van Herk / Gil–Werman: prefix ORs within blocks of the
        // window length, suffix ORs within the same blocks, one OR of each per row).
        let (stride, height) = (self.stride, self.height as usize);
        let r = r as usize;
        let window = 2 * r + 1;
        let mut prefix = vec![0u64; height];
        let mut suffix = vec![0u64; height];
        let mut out = Mask::new(self.width, self.height);
        for k in 0..stride {
            let at = |y: usize| h.words[y * stride + k];
            for y in 0..height {
                prefix[y] = if y % window == 0 {
                    at(y)
                } else {
                    prefix[y - 1] | at(y)
                };
            }
            for y in (0..height).rev() {
                let block_end = y % window == window - 1 || y == height - 1;
                suffix[y] = if block_end {
                    at(y)
                } else {
                    suffix[y + 1] | at(y)
                };
            }
            for y in 0..height {
                let lo = y.saturating_sub(r);
                let hi = (y + r).min(height - 1);
                // [lo, hi] spans at most two blocks: suffix of lo's block, prefix up to hi.
                out.words[y * stride + k] = if lo / window == hi / window {
                    // One block: only when clipped at the top (lo starts the block) or the
                    // bottom (hi ends the last, shorter block).
                    debug_assert!(lo % window == 0 || hi == height - 1);
                    if lo % window == 0 {
                        prefix[hi]
                    } else {
                        suffix[lo]
                    }
                } else {
                    suffix[lo] | prefix[hi]
                };
            }
        }
        out.update_bbox();
        out
    }

    /// Erosion with a (2r+1)x(2r+1) square; pixels outside the image count as unset.
    pub fn erode_square(&self, r: u32) -> Mask {
        if r == 0 {
            return self.clone();
        }
        let mut h = Mask::new(self.width, self.height);
        for y in 0..self.height {
            for (s, e) in self.runs(y) {
                if s + r <= e.saturating_sub(r) && e >= r {
                    h.set_span(y, s + r, e - r);
                }
            }
        }
        let mut out = Mask::new(self.width, self.height);
        let stride = self.stride;
        for y in r..self.height.saturating_sub(r) {
            let dst = y as usize * stride;
            for k in 0..stride {
                let mut w = u64::MAX;
                for yy in y - r..=y + r {
                    w &= h.words[yy as usize * stride + k];
                }
                out.words[dst + k] = w;
            }
        }
        out.update_bbox();
        out
    }

    /// Morphological opening (erosion then dilation) with a (2r+1)x(2r+1) square.
    pub fn open_square(&self, r: u32) -> Mask {
        self.erode_square(r).dilate_square(r)
    }

    /// The runs of set pixels of row `y` as inclusive `(start, end)` columns.
    pub fn runs(&self, y: u32) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        let mut x = 0;
        while x < self.width {
            if self.get(x, y) {
                let s = x;
                while x < self.width && self.get(x, y) {
                    x += 1;
                }
                out.push((s, x - 1));
            } else {
                x += 1;
            }
        }
        out
    }
}

#[cfg(test)]
mod dilate_tests {
    use super::*;

    /// The definition: a pixel is set when any pixel within Chebyshev distance r is.
    fn naive(m: &Mask, r: u32) -> Mask {
        let mut out = Mask::new(m.width(), m.height());
        for (x, y) in m.iter_ones() {
            for yy in y.saturating_sub(r)..=(y + r).min(m.height() - 1) {
                out.set_span(yy, x.saturating_sub(r), (x + r).min(m.width() - 1));
            }
        }
        out.update_bbox();
        out
    }

    #[test]
    fn dilation_matches_the_definition_for_small_and_large_radii() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for (w, h) in [(1, 1), (7, 3), (64, 9), (130, 77), (200, 31)] {
            let mut m = Mask::new(w, h);
            for _ in 0..(w * h / 40).max(1) {
                let (x, y) = ((next() % w as u64) as u32, (next() % h as u64) as u32);
                m.set(x, y, true);
            }
            m.update_bbox();
            for r in [0, 1, 2, 3, 5, 8, 13, 40, 100, 300] {
                assert_eq!(m.dilate_square(r), naive(&m, r), "{w}x{h} r={r}");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_and_queries_cross_word_boundaries() {
        let mut m = Mask::new(200, 3);
        m.set_span(1, 60, 130);
        m.update_bbox();
        assert_eq!(m.count(), 71);
        assert!(m.any_in_span(1, 0, 60));
        assert!(m.any_in_span(1, 130, 199));
        assert!(!m.any_in_span(1, 131, 199));
        assert!(!m.any_in_span(0, 0, 199));
        assert!(m.any_in_span(1, 100, 101));
        assert_eq!(
            m.bbox(),
            Some(PixelRect {
                x0: 60,
                y0: 1,
                x1: 130,
                y1: 1
            })
        );
        assert_eq!(m.iter_ones().count(), 71);
        assert_eq!(m.iter_ones().next(), Some((60, 1)));
    }

    #[test]
    fn dilation_is_a_square() {
        let mut m = Mask::new(10, 10);
        m.set(5, 5, true);
        m.update_bbox();
        let d = m.dilate_square(2);
        assert_eq!(d.count(), 25);
        assert_eq!(
            d.bbox(),
            Some(PixelRect {
                x0: 3,
                y0: 3,
                x1: 7,
                y1: 7
            })
        );
        assert_eq!(d.erode_square(2), m);
    }

    #[test]
    fn opening_removes_specks_and_keeps_blocks() {
        let mut m = Mask::new(20, 20);
        m.set(2, 2, true);
        for y in 8..14 {
            m.set_span(y, 8, 13);
        }
        m.update_bbox();
        let o = m.open_square(1);
        assert!(!o.get(2, 2));
        assert_eq!(o.count(), 36);
        // The border counts as unset for erosion.
        assert!(Mask::full(5, 5).erode_square(1).get(2, 2));
        assert!(!Mask::full(5, 5).erode_square(1).get(0, 2));
    }
}
