//! Differential test of the predicate's two-level raster (block rows first, then pixel rows
//! of the blocks that met something): on randomized scenes, margins and configurations,
//! every camera's hit in `Checker::check` and the verdict of `Checker::is_free` must equal a
//! plain reference built from the full, unrestricted robot spans (`RobotGeometry::spans`
//! without a region of interest) and the Table 1 rule.

mod common;

use argus_checker::predicate::{CameraHit, classify};
use argus_checker::{Checker, CheckerConfig};
use common::{foreground, planar_robot, random_scene, workspace};
use rand::{RngExt, SeedableRng};

/// What the whole robot image at `q` meets in every camera, from the plain spans.
fn reference_hits(ch: &Checker, scene: &argus_checker::Scene, q: &[f64]) -> Vec<CameraHit> {
    let mut poses = Vec::new();
    ch.robot().link_poses(q, &mut poses);
    let half = 0.5 + ch.config().robot_margin_px as f64;
    ch.cameras()
        .iter()
        .zip(&scene.cameras)
        .map(|(cam, sc)| {
            let g = ch.geometry();
            let mut s = g.scratch(cam.width(), cam.height());
            let mut hit = CameraHit::default();
            let rep = g.spans(cam, &poses, half, None, &mut s, |y, a, b| {
                hit.obstacle |= sc.obstacle.any_in_span(y, a, b);
                hit.pseudo |= sc.pseudo_or_unseen.any_in_span(y, a, b);
                false
            });
            hit.unseen = rep.unseen();
            hit.pseudo |= hit.unseen;
            hit
        })
        .collect()
}

#[test]
fn camera_hits_and_verdicts_match_the_plain_reference() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
    let (mut free, mut blocked, mut hits) = (0, 0, 0);
    for seed in 0..40 {
        let sc = random_scene(7300 + seed);
        // Larger margins stand in for the grown midpoints of motion checks.
        let margin = [0, 1, 12, 20, 30][seed as usize % 5];
        let config = CheckerConfig {
            robot_margin_px: margin,
            ..*sc.checker.config()
        };
        let ch = Checker::new(
            planar_robot(),
            sc.checker.cameras().to_vec(),
            workspace(),
            config,
        )
        .unwrap()
        .0;
        let fg = foreground(&ch, &sc.current, &sc.obstacles);
        let scene = ch.scene_from_foreground(fg, &sc.current).unwrap();
        let mut s = ch.scratch();
        for _ in 0..80 {
            let q = [
                rng.random_range(-1.45..1.45),
                rng.random_range(-1.45..1.45),
                rng.random_range(-3.2..3.2),
            ];
            let reference = reference_hits(&ch, &scene, &q);
            let v = ch.check(&scene, &q, &mut s).unwrap();
            assert_eq!(v.cameras, reference, "scene {seed}, q {q:?}");
            let expected = !v.collision;
            let inside = v.reason == argus_checker::Reason::Images;
            let case = classify(&reference, ch.config().theta);
            assert_eq!(expected, inside && !case.is_collision());
            assert_eq!(
                ch.is_free(&scene, &q, &mut s).unwrap(),
                expected,
                "scene {seed}"
            );
            hits += reference.iter().filter(|h| h.obstacle).count();
            if expected {
                free += 1;
            } else {
                blocked += 1;
            }
        }
    }
    assert!(
        free >= 100 && blocked >= 100 && hits >= 100,
        "{free} {blocked} {hits}"
    );
}
