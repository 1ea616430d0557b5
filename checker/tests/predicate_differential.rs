//! Differential test of the predicate's fast paths — the hull rasterizer, the two-level raster
//! (block rows first, then pixel rows of the blocks that met something), the narrowing to
//! obstacle pixels once pseudo-obstacles are known to be hit, the early exits across cameras —
//! against a plain reference: every piece projected and scan-converted whole by the edge
//! rasterizer (`raster::Rasterizer` fed every pair of projected vertices: its own row
//! extents, sharing only the row-window and span-rounding rule with the hull rasterizer, and
//! tested against exact polygon–square overlap in `raster.rs`), every pixel span tested, and
//! the Table 1 rule. On randomized scenes, margins and configurations, every camera's hit in
//! `Checker::check` and the verdict of `Checker::is_free` must equal the reference's: with the
//! small test cameras, with cameras four times finer (pieces many blocks tall), and on drawn
//! masks.

mod common;

use argus_checker::camera::NEAR_PLANE;
use argus_checker::occlusion::{OpticalPiece, far_in_window, reach_bound};
use argus_checker::predicate::{CameraHit, classify};
use argus_checker::raster::Rasterizer;
use argus_checker::{Checker, CheckerConfig};
use common::{RandomScene, foreground, planar_robot, random_scene_scaled, workspace};
use rand::{RngExt, SeedableRng};

/// What the whole robot image at `q` meets in every camera, from the plain spans.
fn reference_hits(ch: &Checker, scene: &argus_checker::Scene, q: &[f64]) -> Vec<CameraHit> {
    let mut poses = Vec::new();
    ch.robot().link_poses(q, &mut poses);
    let half = ch.config().robot_half_px();
    ch.cameras()
        .iter()
        .zip(scene.cameras())
        .enumerate()
        .map(|(cam_index, (cam, sc))| {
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
                            hit.obstacle |= sc.obstacle().any_in_span(y, a, b);
                            hit.pseudo |= sc.pseudo_or_unseen().any_in_span(y, a, b);
                            false
                        },
                    )
                    .unwrap();
                hit.unseen |= rep.outside;
            }
            hit.pseudo |= hit.unseen;
            if !hit.pseudo
                && let Some(hidden) = ch.hidden_depth(cam_index)
                && statically_hidden_plain(ch, cam, &poses, hidden)
            {
                hit.pseudo = true;
                hit.unseen = true;
            }
            hit
        })
        .collect()
}

/// The static-occlusion rule by its definition: some pixel of some piece's plain image (no
/// margin) whose bound is at most the piece's farthest point imaged in that pixel's square.
fn statically_hidden_plain(
    ch: &Checker,
    cam: &argus_checker::Camera,
    poses: &[nalgebra::Isometry3<f64>],
    hidden: &argus_checker::HiddenDepth,
) -> bool {
    let k = cam.intrinsics();
    let mut raster = Rasterizer::new(cam.width(), cam.height());
    ch.geometry().pieces().iter().any(|lp| {
        let m = cam.optical_from_world() * poses[lp.link];
        let mut optical = OpticalPiece::with_capacity(0, 0);
        optical.load(&lp.piece, &m);
        let pts: Vec<[f64; 2]> = lp
            .piece
            .vertices
            .iter()
            .map(|v| m * v)
            .map(|p| [k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy])
            .collect();
        let n = pts.len();
        let pairs = (0..n).flat_map(|a| (a..n).map(move |b| [a, b]));
        let mut found = false;
        let _ = raster.raster(
            (cam.width(), cam.height()),
            &pts,
            pairs,
            0.5,
            (0, cam.height() - 1),
            |y, a, b| {
                found = (a..=b).any(|x| {
                    let (u, v) = (x as f64, y as f64);
                    let w = [u - 0.5, u + 0.5, v - 0.5, v + 0.5];
                    hidden.get(x, y)
                        <= reach_bound(far_in_window(&optical, &lp.piece.edges, k, w), 0.0)
                });
                found
            },
        );
        found
    })
}

/// The checker of `sc` (cameras, θ, tolerances) for `robot` with robot margin `margin`.
fn checker_for(robot: argus_checker::RobotModel, sc: &RandomScene, margin: u32) -> Checker {
    let config = CheckerConfig {
        robot_margin_px: margin,
        ..*sc.checker.config()
    };
    Checker::new(robot, sc.checker.cameras().to_vec(), workspace(), config)
        .unwrap()
        .0
}

/// A random configuration of the planar robot within its limits.
fn random_q(rng: &mut impl RngExt) -> [f64; 3] {
    [
        rng.random_range(-1.45..1.45),
        rng.random_range(-1.45..1.45),
        rng.random_range(-3.2..3.2),
    ]
}

/// Asserts that `check` and `is_free` at `q` agree with the reference; returns the reference
/// hits and whether `q` is free.
fn assert_agrees(
    ch: &Checker,
    scene: &argus_checker::Scene,
    q: &[f64; 3],
    s: &mut argus_checker::QueryScratch,
    seed: u64,
) -> (Vec<CameraHit>, bool) {
    let reference = reference_hits(ch, scene, q);
    let v = ch.check(scene, q, s).unwrap();
    assert_eq!(v.cameras, reference, "scene {seed}, q {q:?}");
    let inside = v.reason == argus_checker::Reason::Images;
    let expected = inside && !classify(&reference, ch.config().theta).is_collision();
    assert_eq!(!v.collision, expected, "scene {seed}, q {q:?}");
    assert_eq!(ch.is_free(scene, q, s).unwrap(), expected, "scene {seed}");
    (reference, expected)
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
    let (mut free, mut blocked, mut hits, mut statically) = (0, 0, 0, 0);
    for seed in 0..scenes {
        let sc = random_scene_scaled(7300 + seed, scale);
        // Larger margins stand in for the grown midpoints of motion checks.
        let ch = checker_for(planar_robot(), &sc, margins[seed as usize % 5]);
        // Two scenes in three with static objects (tables, pillars) in the cell.
        let ch = if seed % 3 == 2 {
            ch
        } else {
            ch.with_static_geometry(&random_statics(&mut rng)).unwrap()
        };
        let fg = foreground(&ch, &sc.current, &sc.obstacles);
        let scene = ch.scene_from_foreground(fg, &sc.current).unwrap();
        let mut s = ch.scratch();
        for _ in 0..80 {
            let q = random_q(&mut rng);
            let (reference, expected) = assert_agrees(&ch, &scene, &q, &mut s, seed);
            hits += reference.iter().filter(|h| h.obstacle).count();
            statically +=
                usize::from((0..ch.cameras().len()).any(|k| static_only(&ch, &q, k, &reference)));
            if expected {
                free += 1;
            } else {
                blocked += 1;
            }
        }
    }
    println!(
        "{free} free, {blocked} blocked, {hits} camera hits with obstacles, {statically} configurations hit by static occlusion alone in some camera"
    );
    assert!(
        free >= 2 * scenes as usize
            && blocked >= 2 * scenes as usize
            && hits >= 2 * scenes as usize
            && statically >= scenes as usize,
        "{free} {blocked} {hits} {statically}"
    );
}

/// Whether camera `k`'s hit at `q` comes from static occlusion alone (the image masks show
/// nothing there).
fn static_only(ch: &Checker, q: &[f64], k: usize, reference: &[CameraHit]) -> bool {
    let mut poses = Vec::new();
    ch.robot().link_poses(q, &mut poses);
    reference[k].unseen
        && ch
            .hidden_depth(k)
            .is_some_and(|h| statically_hidden_plain(ch, &ch.cameras()[k], &poses, h))
}

/// One to three static boxes and cylinders standing on the floor of the cell.
fn random_statics(rng: &mut impl RngExt) -> Vec<argus_checker::geometry::PlacedShape> {
    use argus_checker::geometry::{PlacedShape, Shape};
    (0..rng.random_range(1..=3))
        .map(|_| {
            let h = rng.random_range(0.2..0.9);
            let shape = if rng.random_bool(0.5) {
                Shape::Box {
                    size: nalgebra::Vector3::new(
                        rng.random_range(0.1..0.8),
                        rng.random_range(0.1..0.8),
                        h,
                    ),
                }
            } else {
                Shape::Cylinder {
                    radius: rng.random_range(0.05..0.3),
                    length: h,
                }
            };
            let origin = nalgebra::Isometry3::new(
                nalgebra::Vector3::new(
                    rng.random_range(-1.2..1.2),
                    rng.random_range(-1.2..1.2),
                    h / 2.0,
                ),
                nalgebra::Vector3::new(0.0, 0.0, rng.random_range(-1.5..1.5)),
            );
            PlacedShape { shape, origin }
        })
        .collect()
}

/// The planar robot with a body of six pieces instead of one (the order of pieces matters to
/// the raster's narrowing).
fn many_pieces_robot() -> argus_checker::RobotModel {
    let visual = |xyz: &str, geometry: &str| {
        format!(r#"<visual><origin xyz="{xyz}"/><geometry>{geometry}</geometry></visual>"#)
    };
    let body = [
        visual("0 0 0.1", r#"<box size="0.3 0.3 0.2"/>"#),
        visual("0.1 0 0.4", r#"<cylinder radius="0.08" length="0.4"/>"#),
        visual("-0.1 0.05 0.5", r#"<box size="0.1 0.2 0.5"/>"#),
        visual("0 -0.1 0.8", r#"<sphere radius="0.1"/>"#),
        visual("0.12 0.12 0.3", r#"<box size="0.06 0.06 0.6"/>"#),
        visual("0 0 1.0", r#"<cylinder radius="0.04" length="0.2"/>"#),
    ]
    .concat();
    let urdf = common::PLANAR_URDF.replacen(
        r#"<visual><origin xyz="0 0 0.5"/><geometry><box size="0.3 0.3 1.0"/></geometry></visual>"#,
        &body,
        1,
    );
    assert_ne!(urdf, common::PLANAR_URDF);
    let options = argus_checker::robot::LoadOptions::default();
    argus_checker::RobotModel::from_urdf_str(&urdf, std::path::Path::new("."), &options).unwrap()
}

/// Masks drawn directly instead of reconstructed: in every camera, robot pixels in random
/// rectangles, pseudo-obstacle and obstacle pixels as scattered single pixels and small
/// rectangles. A robot image then often meets pseudo-obstacles with one piece and obstacles
/// with a later one, and single pixels make every pixel row count (a span cut short by one
/// row, or a piece skipped that should not be, shows).
#[test]
fn scattered_masks_match_the_plain_reference() {
    use argus_checker::mask::Mask;
    use argus_checker::scene::{Scene, SceneCamera};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(97);
    let (mut compared, mut obstacle_hits, mut free) = (0, 0, 0);
    for seed in 0..24 {
        let sc = random_scene_scaled(9100 + seed, 4);
        let ch = checker_for(many_pieces_robot(), &sc, [0, 2, 9, 25][seed as usize % 4]);
        let cameras = ch
            .cameras()
            .iter()
            .map(|cam| {
                let (w, h) = (cam.width(), cam.height());
                let mut rect = |m: &mut Mask, max: u32| {
                    let (rw, rh) = (rng.random_range(1..=max), rng.random_range(1..=max));
                    let (x, y) = (rng.random_range(0..w - rw), rng.random_range(0..h - rh));
                    for yy in y..y + rh {
                        m.set_span(yy, x, x + rw - 1);
                    }
                };
                let mut robot = Mask::new(w, h);
                for _ in 0..12 {
                    rect(&mut robot, 120);
                }
                let mut pseudo = Mask::new(w, h);
                let mut foreground = robot.clone();
                for k in 0..[12, 40, 160][seed as usize % 3] {
                    let max = if k % 8 == 0 { 6 } else { 1 };
                    rect(&mut pseudo, max);
                    rect(&mut foreground, max);
                }
                for m in [&mut robot, &mut pseudo, &mut foreground] {
                    m.update_bbox();
                }
                SceneCamera::new(foreground, robot, pseudo, &Mask::new(w, h))
            })
            .collect();
        let scene = Scene::new(cameras, sc.current.clone());
        let mut s = ch.scratch();
        for _ in 0..80 {
            let q = random_q(&mut rng);
            let (reference, expected) = assert_agrees(&ch, &scene, &q, &mut s, seed);
            compared += 1;
            obstacle_hits += reference.iter().filter(|h| h.obstacle && h.pseudo).count();
            free += usize::from(expected);
        }
    }
    println!("{compared} compared, {free} free, {obstacle_hits} camera hits with both");
    assert!(obstacle_hits >= 200 && free >= 50, "{obstacle_hits} {free}");
}
