//! The block form of the static-occlusion bound: one distance per [`ROI_BLOCK`]² block of
//! pixels, for tests that ask about a rectangle of pixels at once (the θ-hull's footprints,
//! the warning about cameras the static objects blind).

use crate::silhouette::ROI_BLOCK;

/// Per [`ROI_BLOCK`]² block of one camera's pixels, a lower bound on the distance from the
/// optical centre of every point that static geometry hides from the camera and whose image
/// lies in the square of one of the block's pixels (`+∞`: no such point).
///
/// Built directly from the static objects ([`super::StaticGeometry::hidden_blocks`]: each
/// face clipped to the block's pyramid of rays, at or below every pixel bound of the block),
/// or from per-pixel bounds ([`super::HiddenDepth::block_bounds`]: their minimum per block).
#[derive(Clone, Debug, PartialEq)]
pub struct HiddenBlocks {
    width: u32,
    height: u32,
    /// Row-major per block, metres.
    bound: Vec<f32>,
    /// Smallest bound of all.
    min: f32,
}

impl HiddenBlocks {
    /// Bounds `bound` (row-major, `width.div_ceil(ROI_BLOCK)` per row) of a `width` ×
    /// `height` camera; `None` if all are `+∞`.
    pub(crate) fn new(width: u32, height: u32, bound: Vec<f32>) -> Option<Self> {
        debug_assert_eq!(
            bound.len(),
            (width.div_ceil(ROI_BLOCK) * height.div_ceil(ROI_BLOCK)) as usize
        );
        let min = bound.iter().copied().fold(f32::INFINITY, f32::min);
        (min < f32::INFINITY).then_some(HiddenBlocks {
            width,
            height,
            bound,
            min,
        })
    }

    /// The smallest bound of the blocks meeting the pixel rectangle `[u0, u1] × [v0, v1]`
    /// (clipped to the image; `+∞` if it misses the image): no pixel there has a smaller
    /// bound.
    pub fn min_in_rect(&self, u0: f64, v0: f64, u1: f64, v1: f64) -> f32 {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        if !(u1 >= -0.5 && v1 >= -0.5 && u0 <= w - 0.5 && v0 <= h - 0.5) {
            return f32::INFINITY;
        }
        // `u + ½` is finite here (NaN failed the test above): the cast floors it for
        // non-negative values, and negative ones clamp to 0 either way.
        let px = |u: f64, n: f64| ((u + 0.5).max(0.0) as u32).min(n as u32 - 1);
        let (bx0, bx1) = (px(u0, w) / ROI_BLOCK, px(u1, w) / ROI_BLOCK);
        let (by0, by1) = (px(v0, h) / ROI_BLOCK, px(v1, h) / ROI_BLOCK);
        let mut m = f32::INFINITY;
        for by in by0..=by1 {
            for &d in &self.row(by)[bx0 as usize..=bx1 as usize] {
                m = m.min(d);
            }
        }
        m
    }

    /// The bound of the block holding pixel `(x, y)` (inside the image).
    pub fn at_pixel(&self, x: u32, y: u32) -> f32 {
        let bw = self.width.div_ceil(ROI_BLOCK);
        self.bound[((y / ROI_BLOCK) * bw + x / ROI_BLOCK) as usize]
    }

    /// The bound of block `(bx, by)`.
    pub fn get(&self, bx: u32, by: u32) -> f32 {
        self.bound[(by * self.width.div_ceil(ROI_BLOCK) + bx) as usize]
    }

    /// The bounds of block row `by`.
    #[inline]
    pub(crate) fn row(&self, by: u32) -> &[f32] {
        let bw = self.width.div_ceil(ROI_BLOCK) as usize;
        &self.bound[by as usize * bw..(by as usize + 1) * bw]
    }

    /// Blocks per row and per column.
    pub fn block_counts(&self) -> (u32, u32) {
        (
            self.width.div_ceil(ROI_BLOCK),
            self.height.div_ceil(ROI_BLOCK),
        )
    }

    /// The smallest bound of all blocks.
    pub fn min(&self) -> f32 {
        self.min
    }

    /// Whether some block of block row `by`, block columns `bx0..=bx1`, has a bound at most
    /// `far`.
    #[inline]
    pub(crate) fn any_within(&self, by: u32, bx0: u32, bx1: u32, far: f32) -> bool {
        let row = self.row(by);
        debug_assert!(
            bx0 <= bx1 && (bx1 as usize) < row.len(),
            "block span {bx0}..={bx1}"
        );
        row[bx0 as usize..=(bx1 as usize).min(row.len() - 1)]
            .iter()
            .any(|&d| d <= far)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangles_take_the_least_bound_of_the_blocks_they_meet() {
        // 40 × 30 pixels: 3 × 2 blocks of 16².
        let (w, h) = (40u32, 30u32);
        let mut bound = vec![f32::INFINITY; 6];
        bound[1] = 3.0; // block (1, 0): pixels 16..=31 × 0..=15
        bound[5] = 2.0; // block (2, 1): pixels 32..=39 × 16..=29
        let b = HiddenBlocks::new(w, h, bound).unwrap();
        assert_eq!((b.min(), b.block_counts()), (2.0, (3, 2)));
        assert_eq!(b.min_in_rect(0.0, 0.0, 15.4, 29.0), f32::INFINITY);
        assert_eq!(b.min_in_rect(0.0, 0.0, 15.5, 3.0), 3.0);
        assert_eq!(b.min_in_rect(-100.0, -100.0, 1e9, 1e9), 2.0);
        assert_eq!(b.min_in_rect(40.0, 0.0, 50.0, 10.0), f32::INFINITY);
        assert_eq!(b.min_in_rect(39.4, 0.0, 50.0, 16.0), 2.0);
        assert_eq!(b.min_in_rect(f64::NAN, 0.0, 5.0, 5.0), f32::INFINITY);
        assert_eq!(
            (b.at_pixel(39, 29), b.at_pixel(16, 15), b.get(0, 1)),
            (2.0, 3.0, f32::INFINITY)
        );
        assert!(b.any_within(0, 0, 2, 3.0) && !b.any_within(0, 0, 2, 2.9));
        assert!(HiddenBlocks::new(w, h, vec![f32::INFINITY; 6]).is_none());
    }
}
