//! The per-pixel distance bound of points static geometry hides from one camera.

use super::blocks::HiddenBlocks;
use crate::mask::{Mask, PixelRect};
use crate::silhouette::ROI_BLOCK;

/// Per pixel of one camera, a lower bound on the distance from the optical centre of every
/// point that static geometry hides from the camera and whose image lies in the pixel's square
/// (`+∞`: no such point). Built by [`super::StaticGeometry::hidden_depth`].
#[derive(Clone)]
pub struct HiddenDepth {
    width: u32,
    height: u32,
    /// Row-major bounds, metres (rounded down to `f32`).
    depth: Vec<f32>,
    /// Smallest bound per [`ROI_BLOCK`]² block.
    block_min: HiddenBlocks,
    /// Blocks holding a finite bound.
    blocks: Mask,
    /// Pixels holding a finite bound.
    bbox: Option<PixelRect>,
    /// Smallest bound of all.
    min: f32,
}

impl std::fmt::Debug for HiddenDepth {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "HiddenDepth({}x{}, nearest {} m, {:?})",
            self.width, self.height, self.min, self.bbox
        )
    }
}

impl PartialEq for HiddenDepth {
    fn eq(&self, other: &Self) -> bool {
        self.width == other.width
            && self.height == other.height
            && self
                .depth
                .iter()
                .zip(&other.depth)
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

impl Eq for HiddenDepth {}

/// `d` as an `f32` no larger than `d` (NaN, from degenerate geometry, becomes 0: everything
/// counts as possibly hidden).
pub(crate) fn f32_down(d: f64) -> f32 {
    if d.is_nan() {
        return 0.0;
    }
    let f = d as f32;
    if f64::from(f) > d { next_down(f) } else { f }
}

/// The largest `f32` below finite `f` (`f32::next_down`, stable only since Rust 1.86).
fn next_down(f: f32) -> f32 {
    if f.is_nan() || f == f32::NEG_INFINITY {
        f
    } else if f == 0.0 {
        -f32::from_bits(1)
    } else if f > 0.0 {
        f32::from_bits(f.to_bits() - 1)
    } else {
        f32::from_bits(f.to_bits() + 1)
    }
}

impl HiddenDepth {
    /// A bound from row-major `depth` (`+∞` where nothing is hidden); `None` if all are `+∞`.
    pub(crate) fn from_depth(width: u32, height: u32, depth: Vec<f32>) -> Option<HiddenDepth> {
        debug_assert_eq!(depth.len(), width as usize * height as usize);
        let (bw, bh) = (width.div_ceil(ROI_BLOCK), height.div_ceil(ROI_BLOCK));
        let mut block_min = vec![f32::INFINITY; (bw * bh) as usize];
        let mut blocks = Mask::new(bw, bh);
        let mut min = f32::INFINITY;
        // The finite bounds' rectangle: (x0, y0, x1, y1).
        let mut rect: Option<(u32, u32, u32, u32)> = None;
        for y in 0..height {
            let row = &depth[(y * width) as usize..((y + 1) * width) as usize];
            for (x, &d) in (0..width).zip(row) {
                if d < f32::INFINITY {
                    rect = Some(match rect {
                        None => (x, y, x, y),
                        Some((x0, y0, x1, y1)) => (x0.min(x), y0, x1.max(x), y1.max(y)),
                    });
                    let b = ((y / ROI_BLOCK) * bw + x / ROI_BLOCK) as usize;
                    block_min[b] = block_min[b].min(d);
                    blocks.set(x / ROI_BLOCK, y / ROI_BLOCK, true);
                    min = min.min(d);
                }
            }
        }
        blocks.update_bbox();
        let (x0, y0, x1, y1) = rect?;
        let bbox = PixelRect { x0, y0, x1, y1 };
        Some(HiddenDepth {
            width,
            height,
            depth,
            block_min: HiddenBlocks::new(width, height, block_min)?,
            blocks,
            bbox: Some(bbox),
            min,
        })
    }

    /// Image width.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The bound at pixel `(x, y)`, metres.
    pub fn get(&self, x: u32, y: u32) -> f32 {
        self.depth[(y * self.width + x) as usize]
    }

    /// The smallest bound of all pixels.
    pub fn min(&self) -> f32 {
        self.min
    }

    /// The pixels with a finite bound lie in this rectangle.
    pub fn bbox(&self) -> Option<PixelRect> {
        self.bbox
    }

    /// The [`ROI_BLOCK`]² blocks holding a finite bound.
    pub fn blocks(&self) -> &Mask {
        &self.blocks
    }

    /// The smallest bound of the [`ROI_BLOCK`]² blocks meeting the pixel rectangle
    /// `[u0, u1] × [v0, v1]` (clipped to the image; `+∞` if it misses the image): no pixel
    /// there has a smaller bound.
    pub fn min_in_rect(&self, u0: f64, v0: f64, u1: f64, v1: f64) -> f32 {
        self.block_min.min_in_rect(u0, v0, u1, v1)
    }

    /// The least bound of each [`ROI_BLOCK`]² block.
    pub fn block_bounds(&self) -> &HiddenBlocks {
        &self.block_min
    }

    /// Whether some [`ROI_BLOCK`]² block of block row `by`, block columns `bx0..=bx1`, has a
    /// bound at most `far`.
    #[inline]
    pub fn any_block_within(&self, by: u32, bx0: u32, bx1: u32, far: f32) -> bool {
        self.block_min.any_within(by, bx0, bx1, far)
    }

    /// Whether some pixel of row `y`, columns `x0..=x1`, has a bound at most `far`.
    #[inline]
    pub fn any_within(&self, y: u32, x0: u32, x1: u32, far: f32) -> bool {
        if far < self.min {
            return false;
        }
        let row = &self.depth[(y * self.width) as usize..((y + 1) * self.width) as usize];
        let blocks = self.block_min.row(y / ROI_BLOCK);
        for bx in x0 / ROI_BLOCK..=x1 / ROI_BLOCK {
            if blocks[bx as usize] > far {
                continue;
            }
            let a = x0.max(bx * ROI_BLOCK) as usize;
            let b = x1.min(bx * ROI_BLOCK + ROI_BLOCK - 1) as usize;
            if row[a..=b].iter().any(|&d| d <= far) {
                return true;
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f32_down_never_rounds_up() {
        for d in [0.1, 1.0 / 3.0, 2.718_281_9, 1e-7, 12345.678901, -0.3, 0.0] {
            let f = f32_down(d);
            assert!(f64::from(f) <= d);
            // And is the nearest such f32.
            assert!(f64::from(f32::from_bits(f.to_bits() + u32::from(f > 0.0))) > d || f <= 0.0);
        }
        assert_eq!(next_down(1.0), 0.99999994);
        assert!(next_down(0.0) < 0.0 && next_down(-1.0) < -1.0);
    }

    #[test]
    fn bounds_are_looked_up_by_span_and_block() {
        let (w, h) = (40u32, 30u32);
        let mut depth = vec![f32::INFINITY; (w * h) as usize];
        depth[(10 * w + 12) as usize] = 3.0;
        depth[(20 * w + 30) as usize] = 2.0;
        let hd = HiddenDepth::from_depth(w, h, depth).unwrap();
        assert_eq!(hd.min(), 2.0);
        assert_eq!(hd.get(12, 10), 3.0);
        assert!(hd.any_within(10, 0, 39, 3.0) && !hd.any_within(10, 0, 39, 2.9));
        assert!(!hd.any_within(10, 13, 39, 10.0) && hd.any_within(20, 30, 30, 2.0));
        let r = hd.bbox().unwrap();
        assert_eq!((r.x0, r.y0, r.x1, r.y1), (12, 10, 30, 20));
        assert!(HiddenDepth::from_depth(w, h, vec![f32::INFINITY; (w * h) as usize]).is_none());
    }
}
