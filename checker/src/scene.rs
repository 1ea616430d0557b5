//! Scene images per camera: labels, obstacle and pseudo-obstacle pixels for one frame set.

use crate::mask::Mask;
use crate::silhouette::ROI_BLOCK;

/// One pixel per [`ROI_BLOCK`]² block, set when any pixel of the block is.
fn blocks(m: &Mask) -> Mask {
    let mut b = Mask::new(
        m.width().div_ceil(ROI_BLOCK),
        m.height().div_ceil(ROI_BLOCK),
    );
    if let Some(r) = m.bbox() {
        for y in r.y0..=r.y1 {
            for (k, &w) in m.row(y).iter().enumerate() {
                let mut w = w;
                while w != 0 {
                    let x = k as u32 * 64 + w.trailing_zeros();
                    b.set(x / ROI_BLOCK, y / ROI_BLOCK, true);
                    // Skip the rest of this block within the word.
                    let next = ((x / ROI_BLOCK) + 1) * ROI_BLOCK;
                    let bit = next.saturating_sub(k as u32 * 64);
                    w = if bit >= 64 {
                        0
                    } else {
                        w & !((1u64 << bit) - 1)
                    };
                }
            }
        }
    }
    b.update_bbox();
    b
}

/// One camera's labelled images for one frame set.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneCamera {
    /// Foreground F: the (noise-suppressed) difference image.
    pub foreground: Mask,
    /// Current robot image R (dilated by the robot margin).
    pub robot: Mask,
    /// Obstacle pixels O = F ∖ R.
    pub obstacle: Mask,
    /// Pseudo-obstacle pixels P ⊆ R.
    pub pseudo: Mask,
    /// P ∪ pixels this camera cannot vouch for (invalid area of a rectified image).
    pub pseudo_or_unseen: Mask,
    /// O ∪ P ∪ unseen: everything a generated robot image must avoid in this camera.
    pub occupied: Mask,
    /// `occupied` at one pixel per [`ROI_BLOCK`]² block (set when any pixel of the block is).
    pub occupied_blocks: Mask,
}

/// The scene images of every camera for one frame set, with the joint state at capture.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Per camera, in camera order.
    pub cameras: Vec<SceneCamera>,
    /// The robot's joint state when the frames were taken.
    pub current: Vec<f64>,
}

impl SceneCamera {
    /// Assembles a camera's scene from its masks (`unseen`: pixels without a valid source).
    pub fn new(foreground: Mask, robot: Mask, pseudo: Mask, unseen: &Mask) -> Self {
        let mut obstacle = foreground.clone();
        obstacle.and_not_assign(&robot);
        let mut pseudo = pseudo;
        pseudo.and_assign(&robot);
        let mut pseudo_or_unseen = pseudo.clone();
        pseudo_or_unseen.or_assign(unseen);
        let mut occupied = pseudo_or_unseen.clone();
        occupied.or_assign(&obstacle);
        let occupied_blocks = blocks(&occupied);
        SceneCamera {
            foreground,
            robot,
            obstacle,
            pseudo,
            pseudo_or_unseen,
            occupied,
            occupied_blocks,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_mark_every_block_with_a_set_pixel() {
        let mut m = Mask::new(100, 40);
        for (x, y) in [
            (0, 0),
            (15, 0),
            (16, 0),
            (99, 39),
            (63, 20),
            (64, 20),
            (40, 17),
        ] {
            m.set(x, y, true);
        }
        m.update_bbox();
        let b = blocks(&m);
        assert_eq!((b.width(), b.height()), (7, 3));
        let mut want = Mask::new(7, 3);
        for (x, y) in [(0, 0), (1, 0), (6, 2), (3, 1), (4, 1), (2, 1)] {
            want.set(x, y, true);
        }
        want.update_bbox();
        assert_eq!(b, want);
    }
}
