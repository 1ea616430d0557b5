//! Differential tests: the fast reconstruction and hot-path predicate against the naive
//! oracles on randomized scenes.

mod common;

use argus_checker::mask::Mask;
use argus_checker::predicate::{CameraHit, classify};
use argus_checker::testing::pseudo_obstacles_naive;
use common::*;
use rand::{RngExt, SeedableRng};

#[test]
fn fast_reconstruction_equals_the_naive_oracle() {
    let mut total_pseudo = 0;
    for seed in 0..24 {
        let sc = random_scene(1000 + seed);
        let ch = &sc.checker;
        let fg = foreground(ch, &sc.current, &sc.obstacles);
        let scene = ch.scene_from_foreground(fg, &sc.current).unwrap();
        let robot: Vec<Mask> = scene.cameras().iter().map(|c| c.robot().clone()).collect();
        let objects: Vec<Mask> = scene
            .cameras()
            .iter()
            .map(|c| c.obstacle().clone())
            .collect();
        let naive = pseudo_obstacles_naive(
            ch.cameras(),
            ch.depth_maps(),
            &robot,
            &objects,
            ch.config().min_obstacle_cameras(ch.cameras().len()),
            ch.config().epipolar_tolerance_px,
        );
        for (k, (fast, slow)) in scene.cameras().iter().zip(&naive).enumerate() {
            assert_eq!(
                fast.pseudo(),
                slow,
                "seed {seed} camera {k}: fast and naive pseudo-obstacles differ"
            );
            total_pseudo += slow.count();
        }
    }
    assert!(
        total_pseudo > 0,
        "the random scenes must exercise the reconstruction"
    );
}

/// Pixel-by-pixel predicate: whole robot masks intersected with whole scene masks.
fn naive_hits(
    ch: &argus_checker::Checker,
    scene: &argus_checker::Scene,
    q: &[f64],
) -> Vec<CameraHit> {
    (0..ch.cameras().len())
        .map(|k| {
            let t = ch.robot_image(k, q).unwrap();
            let mut poses = Vec::new();
            ch.robot().link_poses(q, &mut poses);
            let cam = &ch.cameras()[k];
            let mut s = ch.geometry().scratch();
            let half = ch.config().robot_half_px();
            let (_, rep) = ch.geometry().mask(cam, &poses, half, &mut s);
            let sc = &scene.cameras()[k];
            CameraHit {
                obstacle: t.intersects(sc.obstacle()),
                pseudo: t.intersects(sc.pseudo_or_unseen()) || rep.unseen(),
                unseen: rep.unseen(),
            }
        })
        .collect()
}

#[test]
fn hot_and_detailed_predicates_equal_the_naive_predicate() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut collisions = 0;
    for seed in 0..12 {
        let sc = random_scene(2000 + seed);
        let ch = &sc.checker;
        let fg = foreground(ch, &sc.current, &sc.obstacles);
        let scene = ch.scene_from_foreground(fg, &sc.current).unwrap();
        let mut s = ch.scratch();
        for _ in 0..60 {
            let q = [
                rng.random_range(-1.2..1.2),
                rng.random_range(-1.2..1.2),
                rng.random_range(-3.0..3.0),
            ];
            let naive = naive_hits(ch, &scene, &q);
            let v = ch.check(&scene, &q, &mut s).unwrap();
            assert_eq!(
                v.case,
                Some(classify(&naive, ch.config().theta)),
                "seed {seed} q {q:?}"
            );
            for (a, b) in v.cameras.iter().zip(&naive) {
                assert_eq!(
                    (a.obstacle, a.pseudo),
                    (b.obstacle, b.pseudo),
                    "seed {seed} q {q:?}"
                );
            }
            assert_eq!(
                ch.is_free(&scene, &q, &mut s).unwrap(),
                !v.collision,
                "seed {seed} q {q:?}"
            );
            collisions += usize::from(v.collision);
        }
    }
    assert!(collisions > 0);
}
