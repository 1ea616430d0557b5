//! The colour legend of the overlays: two header lines for a [`montage`](crate::montage) —
//! the scene's layers, then what the queried configurations are drawn with.
//!
//! In a live scene (a run) the layers are grown for what may move before the robot can be at
//! rest: under the θ-hull the hull is dilated in 3-D by that reach; under the paper's method
//! the obstacle and pseudo-obstacle pixels are grown in each image. The legend says so with
//! the reach, so that a grown shape is not read as where an obstacle is.

use argus_checker::Scene;

use crate::draw::{
    COLLISION, CURRENT_ROBOT, FREE, HULL, INTERSECTION, OBSTACLE, PSEUDO, UNSEEN_TEXT,
};
use crate::montage::Line;

/// What the queried configurations are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Queried {
    /// Checked configurations, outlined by verdict (`argus check`).
    Verdicts,
    /// Samples along a planned path, start to goal (`argus plan`).
    Path,
    /// The path still ahead of the robot in a run.
    PathAhead,
}

/// The legend for pictures of `scene`. Under the θ-hull the hull's own reach (its 3-D
/// dilation) is stated; under the paper's method `reach_m` is the distance a person may cover
/// before the robot is at rest when the images were grown for it (a run; `None` otherwise).
pub fn legend(scene: &Scene, reach_m: Option<f64>, queried: Queried) -> [Line; 2] {
    let mut layers = Vec::new();
    match &scene.hull() {
        Some(hull) => {
            layers.push(("blue obstacle O  ".to_string(), OBSTACLE));
            let reach = hull.reach();
            let text = if reach > 0.0 {
                format!("teal theta-hull grown by {reach:.2} m reach  ")
            } else {
                "teal theta-hull  ".to_string()
            };
            layers.push((text, HULL));
        }
        None => match reach_m.filter(|r| *r > 0.0) {
            Some(r) => {
                layers.push(("blue obstacle O  ".to_string(), OBSTACLE));
                layers.push(("orange pseudo-obstacle P  ".to_string(), PSEUDO));
                layers.push((format!("(O and P grown by {r:.2} m reach)  "), PSEUDO));
            }
            None => {
                layers.push(("blue obstacle O  ".to_string(), OBSTACLE));
                layers.push(("orange pseudo-obstacle P  ".to_string(), PSEUDO));
            }
        },
    }
    layers.push(("purple unseen  ".to_string(), UNSEEN_TEXT));
    layers.push(("white current robot".to_string(), CURRENT_ROBOT));
    let mut drawn = Vec::new();
    match queried {
        Queried::Verdicts => {
            drawn.push(("green free  ".to_string(), FREE));
            drawn.push(("magenta collision  ".to_string(), COLLISION));
        }
        Queried::Path => drawn.push(("green start to yellow goal  ".to_string(), FREE)),
        Queried::PathAhead => drawn.push(("green-yellow path ahead  ".to_string(), FREE)),
    }
    drawn.push((
        "red hit (a collision needs O in >= C - theta cameras)".to_string(),
        INTERSECTION,
    ));
    [layers, drawn]
}

#[cfg(test)]
mod tests {
    use super::*;
    use argus_checker::SceneCamera;
    use argus_checker::mask::Mask;

    fn text(l: &Line) -> String {
        l.iter().map(|(t, _)| t.as_str()).collect()
    }

    fn paper_scene() -> Scene {
        let m = Mask::new(4, 4);
        Scene::new(
            vec![SceneCamera::new(m.clone(), m.clone(), m.clone(), &m)],
            vec![0.0],
        )
    }

    #[test]
    fn grown_layers_say_so() {
        let s = paper_scene();
        let [layers, drawn] = legend(&s, None, Queried::Verdicts);
        assert!(!text(&layers).contains("grown"), "{}", text(&layers));
        assert!(text(&layers).contains("pseudo-obstacle P"));
        assert!(text(&drawn).contains("magenta collision"));
        let [layers, drawn] = legend(&s, Some(0.4213), Queried::PathAhead);
        assert!(
            text(&layers).contains("grown by 0.42 m reach"),
            "{}",
            text(&layers)
        );
        assert!(text(&drawn).contains("path ahead"));
        // A reach of zero grows nothing.
        let [layers, _] = legend(&s, Some(0.0), Queried::Path);
        assert!(!text(&layers).contains("grown"));
    }
}
