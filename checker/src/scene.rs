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
///
/// The derived masks (`obstacle`, `pseudo_or_unseen`, `occupied` and the block summaries the
/// predicates skip by) are built by the constructors and kept in step by every method that
/// changes the scene (`grow`, `set_grown`, which only ever add pixels); the fields are private so that nothing can leave them stale (a stale
/// block summary would let a check skip real obstacle pixels).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneCamera {
    foreground: Mask,
    robot: Mask,
    obstacle: Mask,
    pseudo: Mask,
    pseudo_or_unseen: Mask,
    occupied: Mask,
    occupied_blocks: Mask,
    obstacle_blocks: Mask,
}

/// The scene images of every camera for one frame set, with the joint state at capture and,
/// under the θ-hull, the hull built from them.
///
/// Built by the checker ([`crate::Checker::scene`] and its relatives). Editing a camera's
/// images through [`Scene::camera_mut`] drops the hull, so that a hull never describes other
/// images than the scene's: [`crate::Checker::rebuild_hull`] builds it again (with the reach
/// it had).
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    cameras: Vec<SceneCamera>,
    current: Vec<f64>,
    hull: Option<std::sync::Arc<crate::hull::ThetaHull>>,
    reach: f64,
    lags: Vec<f64>,
}

impl Scene {
    /// A scene of `cameras` (in camera order) taken at joint state `current`, without a hull
    /// (the paper's method; under the θ-hull, [`crate::Checker::rebuild_hull`] adds it).
    pub fn new(cameras: Vec<SceneCamera>, current: Vec<f64>) -> Scene {
        let lags = vec![0.0; cameras.len()];
        Scene {
            cameras,
            current,
            hull: None,
            reach: 0.0,
            lags,
        }
    }

    /// Per camera, in camera order.
    pub fn cameras(&self) -> &[SceneCamera] {
        &self.cameras
    }

    /// Camera `k`'s images, for editing (tests, tools); drops the hull (see the type's docs).
    pub fn camera_mut(&mut self, k: usize) -> Option<&mut SceneCamera> {
        self.hull = None;
        self.cameras.get_mut(k)
    }

    /// Every camera's images, for editing; drops the hull (see the type's docs).
    pub(crate) fn cameras_mut(&mut self) -> &mut [SceneCamera] {
        self.hull = None;
        &mut self.cameras
    }

    /// The robot's joint state when the frames were taken.
    pub fn current(&self) -> &[f64] {
        &self.current
    }

    /// The θ-hull of these images, when the checker's method is the hull.
    pub fn hull(&self) -> Option<&crate::hull::ThetaHull> {
        self.hull.as_deref()
    }

    /// The 3-D dilation the hull is (or is to be) built with, metres (0 outside live scenes).
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// Per camera, how far (metres) an obstacle may have moved between that camera's capture
    /// and the scene's instant (0 when it captured then): the hull grows the camera's
    /// footprints by that distance's image motion.
    pub fn lags(&self) -> &[f64] {
        &self.lags
    }

    /// Sets the per-camera lags (see [`Scene::lags`]) and drops the hull built without them.
    pub(crate) fn set_lags(&mut self, lags: Vec<f64>) -> crate::Result<()> {
        if lags.len() != self.cameras.len() {
            return Err(crate::CheckerError::CameraCountMismatch {
                what: "capture lags".into(),
                given: lags.len(),
                cameras: self.cameras.len(),
            });
        }
        if let Some(bad) = lags.iter().find(|l| !(l.is_finite() && **l >= 0.0)) {
            return Err(crate::CheckerError::InvalidParameter {
                what: "capture lag".into(),
                value: format!("{bad:?}"),
                reason: "must be finite and >= 0".into(),
            });
        }
        self.hull = None;
        self.lags = lags;
        Ok(())
    }

    /// Installs the hull built from these images with dilation `reach`.
    pub(crate) fn set_hull(
        &mut self,
        hull: Option<std::sync::Arc<crate::hull::ThetaHull>>,
        reach: f64,
    ) {
        self.hull = hull;
        self.reach = reach;
    }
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
        let obstacle_blocks = blocks(&obstacle);
        SceneCamera {
            foreground,
            robot,
            obstacle,
            pseudo,
            pseudo_or_unseen,
            occupied,
            occupied_blocks,
            obstacle_blocks,
        }
    }

    /// A camera that cannot vouch for anything (failed frame health): every pixel is obstacle
    /// and pseudo-obstacle, so every generated robot image hits it and counts as seeing an
    /// obstacle there.
    pub fn untrusted(robot: Mask) -> Self {
        let (w, h) = (robot.width(), robot.height());
        let full = Mask::full(w, h);
        SceneCamera {
            foreground: full.clone(),
            robot,
            obstacle: full.clone(),
            pseudo: full.clone(),
            pseudo_or_unseen: full.clone(),
            occupied: full,
            occupied_blocks: Mask::full(w.div_ceil(ROI_BLOCK), h.div_ceil(ROI_BLOCK)),
            obstacle_blocks: Mask::full(w.div_ceil(ROI_BLOCK), h.div_ceil(ROI_BLOCK)),
        }
    }

    /// Foreground F: the (noise-suppressed) difference image.
    pub fn foreground(&self) -> &Mask {
        &self.foreground
    }

    /// Current robot image R (dilated by the robot margin).
    pub fn robot(&self) -> &Mask {
        &self.robot
    }

    /// Obstacle pixels O = F ∖ R (grown, in a live scene under the paper's method).
    pub fn obstacle(&self) -> &Mask {
        &self.obstacle
    }

    /// Pseudo-obstacle pixels P ⊆ R (grown, in a live scene under the paper's method; the
    /// grown pixels may leave R).
    pub fn pseudo(&self) -> &Mask {
        &self.pseudo
    }

    /// P ∪ pixels this camera cannot vouch for (invalid area of a rectified image, pixels
    /// noise suppression removed, an untrusted camera's every pixel).
    pub fn pseudo_or_unseen(&self) -> &Mask {
        &self.pseudo_or_unseen
    }

    /// O ∪ P ∪ unseen: everything a generated robot image must avoid in this camera.
    pub fn occupied(&self) -> &Mask {
        &self.occupied
    }

    /// `occupied` at one pixel per [`ROI_BLOCK`]² block (set when any pixel of the block is).
    pub(crate) fn occupied_blocks(&self) -> &Mask {
        &self.occupied_blocks
    }

    /// `obstacle` at one pixel per [`ROI_BLOCK`]² block.
    pub(crate) fn obstacle_blocks(&self) -> &Mask {
        &self.obstacle_blocks
    }

    /// Grows obstacle and pseudo-obstacle pixels by `px` pixels (square structuring element)
    /// for motion between frames; `None` means unbounded (any pixel may be reached), which
    /// turns a non-empty mask into the whole image. The grown pseudo-obstacles may leave the
    /// robot image: a hidden object can come out from behind the robot, or from where the
    /// camera cannot vouch (the unseen pixels grow with them, into the pseudo-obstacles).
    pub fn grow(&mut self, px: Option<u32>) {
        let grow = |m: &Mask| match px {
            _ if m.bbox().is_none() => m.clone(),
            Some(r) => m.dilate_square(r),
            None => Mask::full(m.width(), m.height()),
        };
        if px == Some(0) {
            return;
        }
        let (o, p) = (grow(&self.obstacle), grow(&self.pseudo_or_unseen));
        self.set_grown(o, p);
    }

    /// Adds grown obstacle and pseudo-obstacle pixels (the present ones are kept: growing
    /// never removes a pixel) and updates the derived masks.
    pub fn set_grown(&mut self, obstacle: Mask, pseudo: Mask) {
        self.obstacle.or_assign(&obstacle);
        self.pseudo.or_assign(&pseudo);
        self.pseudo_or_unseen.or_assign(&self.pseudo);
        self.occupied = self.pseudo_or_unseen.clone();
        self.occupied.or_assign(&self.obstacle);
        self.occupied_blocks = blocks(&self.occupied);
        self.obstacle_blocks = blocks(&self.obstacle);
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

    #[test]
    fn growing_covers_every_pixel_within_reach_and_nothing_else() {
        let (w, h) = (50, 40);
        let mut robot = Mask::new(w, h);
        for y in 10..20 {
            robot.set_span(y, 10, 20);
        }
        robot.update_bbox();
        let mut fg = robot.clone();
        fg.set(40, 30, true);
        fg.update_bbox();
        let mut pseudo = Mask::new(w, h);
        pseudo.set(12, 12, true);
        pseudo.update_bbox();
        let unseen = Mask::new(w, h);
        let mut cam = SceneCamera::new(fg, robot, pseudo, &unseen);
        cam.grow(Some(3));
        for (x, y) in [(37, 27), (43, 33), (40, 30)] {
            assert!(cam.obstacle.get(x, y), "({x}, {y})");
        }
        assert!(!cam.obstacle.get(36, 30) && !cam.obstacle.get(40, 34));
        // Grown pseudo-obstacles leave the robot image when they reach past it.
        assert!(cam.pseudo.get(9, 9) && !cam.pseudo.get(8, 12));
        assert!(cam.occupied.get(9, 9) && cam.occupied.get(43, 33));
        assert_eq!(cam.occupied_blocks, blocks(&cam.occupied));
        assert_eq!(cam.obstacle_blocks, blocks(&cam.obstacle));
        let mut unbounded = cam.clone();
        unbounded.grow(None);
        assert_eq!(unbounded.occupied.count(), (w * h) as usize);
    }

    #[test]
    fn an_untrusted_camera_is_hit_everywhere() {
        let cam = SceneCamera::untrusted(Mask::new(33, 17));
        assert_eq!(cam.obstacle.count(), 33 * 17);
        assert_eq!(cam.pseudo_or_unseen.count(), 33 * 17);
        assert_eq!(cam.occupied_blocks, blocks(&cam.occupied));
        assert_eq!(cam.obstacle_blocks, blocks(&cam.obstacle));
    }
}
