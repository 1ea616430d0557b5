//! Scene images per camera: labels, obstacle and pseudo-obstacle pixels for one frame set.

use crate::mask::Mask;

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
        SceneCamera {
            foreground,
            robot,
            obstacle,
            pseudo,
            pseudo_or_unseen,
            occupied,
        }
    }
}
