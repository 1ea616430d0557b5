//! The two-camera scenes of the paper's Figures 3, 4 and 5: a mobile robot in the ground plane,
//! obstacles built with the checker's own silhouette code.

mod common;

use argus_checker::{Case, CheckerConfig, Reason, Scene};
use common::*;

fn config() -> CheckerConfig {
    CheckerConfig {
        theta: 1,
        method: argus_checker::Method::Paper,
        ..CheckerConfig::default()
    }
}

/// H0 hides behind the robot from Camera 0, H1 from Camera 1.
fn hidden_objects() -> Vec<Obstacle> {
    vec![cube_at(0.6, 0.0, 0.15), cube_at(0.0, 0.6, 0.15)]
}

fn scene_with(obstacles: &[Obstacle]) -> (argus_checker::Checker, Scene) {
    let checker = planar_checker(two_cameras(), config());
    let current = [0.0, 0.0, 0.0];
    let fg = foreground(&checker, &current, obstacles);
    let scene = checker.scene_from_foreground(fg, &current).unwrap();
    (checker, scene)
}

#[test]
fn figure_3_occluded_object_is_reconstructed_in_camera_0() {
    let obstacles = [cube_at(0.6, 0.0, 0.15)];
    let (checker, scene) = scene_with(&obstacles);
    let (c0, c1) = (&scene.cameras()[0], &scene.cameras()[1]);
    // Hidden behind the robot in Camera 0: no obstacle pixel there, but pseudo-obstacles.
    assert!(
        c0.obstacle().is_empty(),
        "the object should be hidden in camera 0"
    );
    assert!(!c1.obstacle().is_empty(), "camera 1 sees the object");
    assert!(
        !c0.pseudo().is_empty(),
        "camera 0 reconstructs the hidden object"
    );
    let (u, v) = pixel(&checker.cameras()[0], [0.6, 0.0, 0.075]);
    assert!(
        c0.pseudo().get(u, v),
        "the hidden object's own pixel is pseudo-obstacle"
    );
    // Camera 1's scene holds only the obstacle: Camera 0 sees no object to reconstruct from.
    assert!(c1.pseudo().is_empty());
    // Pseudo-obstacles are a subset of the current robot image.
    let mut outside = c0.pseudo().clone();
    outside.and_not_assign(c0.robot());
    assert!(outside.is_empty());
    // The robot driving onto the hidden object collides (case c), not free.
    let mut s = checker.scratch();
    let v = checker.check(&scene, &[0.6, 0.0, 0.0], &mut s).unwrap();
    assert_eq!((v.collision, v.case), (true, Some(Case::C)), "{v:?}");
    assert!(!checker.is_free(&scene, &[0.6, 0.0, 0.0], &mut s).unwrap());
}

#[test]
fn figure_4_robot_next_to_pseudo_obstacles_is_not_immobile() {
    let (checker, scene) = scene_with(&hidden_objects());
    assert!(
        !scene.cameras()[0].pseudo().is_empty() && !scene.cameras()[1].pseudo().is_empty(),
        "pseudo-obstacles in both cameras"
    );
    let mut s = checker.scratch();
    let here = [0.0, 0.0, 0.0];
    let v = checker.check(&scene, &here, &mut s).unwrap();
    assert_eq!(
        (v.collision, v.case),
        (false, Some(Case::B)),
        "current configuration: {v:?}"
    );
    assert!(checker.is_free(&scene, &here, &mut s).unwrap());
    for target in [
        [0.05, 0.0, 0.0],
        [-0.05, 0.0, 0.0],
        [0.0, 0.05, 0.0],
        [0.0, -0.05, 0.0],
        [0.03, -0.03, 0.2],
    ] {
        let m = checker
            .check_motion(&scene, &here, &target, &mut s)
            .unwrap();
        assert!(m.free, "small motion to {target:?} must be free: {m:?}");
        assert!(m.samples > 2);
    }
}

#[test]
fn figure_5_one_configuration_per_case() {
    let mut obstacles = hidden_objects();
    obstacles.push(cube_at(-0.7, 0.7, 0.15)); // visible in both cameras
    let (checker, scene) = scene_with(&obstacles);
    let mut s = checker.scratch();
    let cases = [
        ([0.7, -0.8, 0.0], Case::A, false),
        ([0.0, 0.0, 0.0], Case::B, false),
        ([0.6, 0.0, 0.0], Case::C, true),
        ([0.0, 0.6, 0.0], Case::C, true),
        ([-0.7, 0.7, 0.0], Case::D, true),
    ];
    for (q, case, collision) in cases {
        let v = checker.check(&scene, &q, &mut s).unwrap();
        assert_eq!(
            (v.case, v.collision, v.reason),
            // (cases are the paper method's)
            (Some(case), collision, Reason::Images),
            "q = {q:?}: {v:?}"
        );
        assert_eq!(
            checker.is_free(&scene, &q, &mut s).unwrap(),
            !collision,
            "hot path agrees at {q:?}"
        );
    }
    // Leaving the workspace box is a collision whatever the images say.
    let v = checker.check(&scene, &[1.45, 1.45, 0.7], &mut s).unwrap();
    assert_eq!((v.collision, v.reason), (true, Reason::OutsideWorkspace));
    // A motion through the hidden object with free end points is not free.
    let (a, b) = ([0.25, 0.0, 0.0], [1.1, 0.0, 0.0]);
    for q in [a, b] {
        let v = checker.check(&scene, &q, &mut s).unwrap();
        assert!(!v.collision, "end point {q:?} must be free: {v:?}");
    }
    let m = checker.check_motion(&scene, &a, &b, &mut s).unwrap();
    assert!(!m.free, "{m:?}");
    let t = m.invalid_at.unwrap();
    assert!(t > 0.0 && t < 1.0);
}
