//! Differential test of the predicate's fast paths — the hull rasterizer, the two-level raster
//! (block rows first, then pixel rows of the blocks that met something), the narrowing to
//! obstacle pixels once pseudo-obstacles are known to be hit, the early exits across cameras —
//! against a plain reference: every piece projected and scan-converted whole by the edge
//! rasterizer (`raster::Rasterizer` fed every pair of projected vertices, an independent
//! implementation tested against exact polygon–square overlap), every pixel span tested, and
//! the Table 1 rule. On randomized scenes, margins and configurations, every camera's hit in
//! `Checker::check` and the verdict of `Checker::is_free` must equal the reference's; once
//! with the small test cameras and once with cameras four times finer (pieces many blocks
//! tall).

mod common;

use argus_checker::camera::NEAR_PLANE;
use argus_checker::predicate::{CameraHit, classify};
use argus_checker::raster::Rasterizer;
use argus_checker::{Checker, CheckerConfig};
use common::{foreground, planar_robot, random_scene_scaled, workspace};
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
            let mut raster = Rasterizer::new(cam.width(), cam.height());
            let k = cam.intrinsics();
            let mut hit = CameraHit::default();
            for lp in ch.geometry().pieces() {
                let m = cam.optical_from_world() * poses[lp.link];
                let optical: Vec<_> = lp.piece.vertices.iter().map(|v| m * v).collect();
                if optical.iter().any(|p| p.z < NEAR_PLANE) {
                    hit.unseen = true;
                    continue;
                }
                let pts: Vec<[f64; 2]> = optical
                    .iter()
                    .map(|p| [k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy])
                    .collect();
                let n = pts.len();
                let pairs = (0..n).flat_map(|a| (a..n).map(move |b| [a, b]));
                let rows = (0, cam.height() - 1);
                let rep = raster
                    .raster(
                        (cam.width(), cam.height()),
                        &pts,
                        pairs,
                        half,
                        rows,
                        |y, a, b| {
                            hit.obstacle |= sc.obstacle.any_in_span(y, a, b);
                            hit.pseudo |= sc.pseudo_or_unseen.any_in_span(y, a, b);
                            false
                        },
                    )
                    .unwrap();
                hit.unseen |= rep.outside;
            }
            hit.pseudo |= hit.unseen;
            hit
        })
        .collect()
}

#[test]
fn camera_hits_and_verdicts_match_the_plain_reference() {
    compare(1, 40, [0, 1, 12, 20, 30]);
}

#[test]
fn camera_hits_and_verdicts_match_the_plain_reference_in_fine_cameras() {
    compare(4, 16, [0, 2, 30, 60, 100]);
}

/// `scenes` random scenes at image `scale`, margins cycling through `margins`.
fn compare(scale: u32, scenes: u64, margins: [u32; 5]) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
    let (mut free, mut blocked, mut hits) = (0, 0, 0);
    for seed in 0..scenes {
        let sc = random_scene_scaled(7300 + seed, scale);
        // Larger margins stand in for the grown midpoints of motion checks.
        let margin = margins[seed as usize % 5];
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
    println!("{free} free, {blocked} blocked, {hits} camera hits with obstacles");
    assert!(
        free >= 2 * scenes as usize
            && blocked >= 2 * scenes as usize
            && hits >= 2 * scenes as usize,
        "{free} {blocked} {hits}"
    );
}
