//! The θ-hull against its brute-force references on random scenes: every point of the hull's
//! definition lies in the voxel hull; no configuration truly meeting a covered obstacle is
//! free; a configuration whose robot points meet the exact hull is a collision of the paper's
//! predicate too; motions reported free have no colliding configuration.

mod common;

use argus_checker::{Checker, Method, Scene};
use common::*;
use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn hull_scene(seed: u64) -> (RandomScene, Scene) {
    let sc = random_scene_with(seed, 1, Method::Hull);
    let fg = foreground(&sc.checker, &sc.current, &sc.obstacles);
    let scene = sc.checker.scene_from_foreground(fg, &sc.current).unwrap();
    (sc, scene)
}

/// Sample `k` of a scene's space: even ones uniform in the grown box, odd ones within
/// `spread` of an obstacle's centre, where the hull lives.
fn sample_point(
    rng: &mut ChaCha8Rng,
    ch: &Checker,
    obstacles: &[Obstacle],
    k: usize,
    spread: f64,
) -> Point3<f64> {
    let (lo, hi) = (ch.workspace().grown_min(), ch.workspace().grown_max());
    if k.is_multiple_of(2) {
        Point3::from(Vector3::from_fn(|a, _| rng.random_range(lo[a]..hi[a])))
    } else {
        let o = &obstacles[rng.random_range(0..obstacles.len())];
        o.pose * Point3::from(Vector3::from_fn(|_, _| rng.random_range(-spread..spread)))
    }
}

#[test]
fn the_voxel_hull_contains_every_point_of_the_definition() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let (mut inside, mut total) = (0usize, 0usize);
    for seed in 0..12 {
        let (sc, scene) = hull_scene(5000 + seed);
        let ch = &sc.checker;
        let hull = scene.hull().expect("a hull scene has a hull");
        // Uniform points, and points near the obstacles where the hull lives.
        for k in 0..20000 {
            let p = sample_point(&mut rng, ch, &sc.obstacles, k, 0.3);
            total += 1;
            if ch.in_theta_hull(&scene, &p) {
                inside += 1;
                assert!(
                    hull.contains(&p),
                    "seed {seed}: {p:?} is in the θ-hull by definition but its voxel is empty"
                );
            }
        }
    }
    println!("{inside} of {total} points in the θ-hull by definition, all in the voxel hull");
    assert!(inside > 1000, "the sample must reach the hull ({inside})");
}

#[test]
fn asking_the_last_dropping_camera_first_changes_no_voxel() {
    let mut voxels = 0;
    for seed in 0..16 {
        let sc = random_scene_with(5200 + seed, 1, Method::Hull);
        let fg = foreground(&sc.checker, &sc.current, &sc.obstacles);
        let scene = sc.checker.scene_from_foreground(fg, &sc.current).unwrap();
        let built = scene.hull().expect("a hull scene has a hull");
        let reference = argus_checker::testing::theta_hull_cameras_in_turn(&sc.checker, &scene)
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(
            built.grid() == reference.grid(),
            "seed {seed}: the voxels differ"
        );
        assert_eq!(built.stats(), reference.stats(), "seed {seed}");
        voxels += built.grid().count();
    }
    assert!(voxels > 1000, "{voxels}");
}

#[test]
fn refined_queries_keep_every_point_the_tolerance_allows_and_drop_some_voxel_points() {
    let mut rng = ChaCha8Rng::seed_from_u64(35);
    let (mut allowed, mut refined_out) = (0usize, 0usize);
    for seed in 0..10 {
        let (sc, scene) = hull_scene(7000 + seed);
        let ch = &sc.checker;
        let hull = scene.hull().unwrap();
        let grid = hull.grid();
        for k in 0..20000 {
            let p = sample_point(&mut rng, ch, &sc.obstacles, k, 0.3);
            let inside = hull.contains(&p);
            if ch.in_tolerance_hull(&scene, &p) {
                allowed += 1;
                assert!(
                    inside,
                    "seed {seed}: {p:?} is allowed by the tolerance but refined out"
                );
            }
            let voxel = grid.leaf_of(&p).is_some_and(|[i, j, k]| grid.leaf(i, j, k));
            assert!(
                voxel || !inside,
                "seed {seed}: {p:?} refined in, voxel empty"
            );
            refined_out += usize::from(voxel && !inside);
        }
    }
    println!(
        "{allowed} points in the tolerance hull, all kept; {refined_out} voxel points refined out"
    );
    assert!(allowed > 1000, "the sample must reach the hull ({allowed})");
    assert!(
        refined_out > 100,
        "refinement must tighten the voxels ({refined_out})"
    );
}

#[test]
fn refined_answers_do_not_depend_on_query_order_or_threads() {
    use rayon::prelude::*;
    let mut rng = ChaCha8Rng::seed_from_u64(36);
    let (mut inside, mut total) = (0usize, 0usize);
    for seed in 0..4 {
        let (sc, scene) = hull_scene(7100 + seed);
        let points: Vec<Point3<f64>> = (0..20000)
            .map(|k| sample_point(&mut rng, &sc.checker, &sc.obstacles, k, 0.3))
            .collect();
        // Fresh copies: nothing remembered yet.
        let fresh = || scene.hull().unwrap().clone();
        let (a, b, c) = (fresh(), fresh(), fresh());
        let forward: Vec<bool> = points.iter().map(|p| a.contains(p)).collect();
        let parallel: Vec<bool> = points.par_iter().map(|p| b.contains(p)).collect();
        let mut backward: Vec<bool> = points.iter().rev().map(|p| c.contains(p)).collect();
        backward.reverse();
        assert_eq!(forward, parallel, "seed {seed}");
        assert_eq!(forward, backward, "seed {seed}");
        // A copy of a queried hull answers the same.
        let d = a.clone();
        assert!(
            points
                .iter()
                .zip(&forward)
                .all(|(p, f)| d.contains(p) == *f)
        );
        inside += forward.iter().filter(|f| **f).count();
        total += forward.len();
    }
    assert!(inside > 100 && inside < total, "{inside} of {total}");
}

#[test]
fn with_static_geometry_the_voxel_hull_still_contains_the_definition() {
    use argus_checker::geometry::{PlacedShape, Shape};
    use nalgebra::Isometry3;
    let mut rng = ChaCha8Rng::seed_from_u64(34);
    let (mut inside, mut hidden_points) = (0usize, 0usize);
    for seed in 0..8 {
        let sc = random_scene_with(5500 + seed, 1, Method::Hull);
        // Static boxes and a cylinder between cameras and obstacles: hiding part of them
        // from some camera (the cylinder's outline is where its bound is rasterized per pixel).
        let statics: Vec<PlacedShape> = (0..3)
            .map(|k| {
                let cam = &sc.checker.cameras()[k % sc.checker.cameras().len()];
                let o = sc.obstacles[k % sc.obstacles.len()].pose.translation.vector;
                let c = cam.center().coords;
                let t = rng.random_range(0.2..0.6);
                let at = o + (c - o) * t * 0.5;
                let size = Vector3::new(
                    rng.random_range(0.05..0.4),
                    rng.random_range(0.05..0.4),
                    rng.random_range(0.05..0.4),
                );
                PlacedShape {
                    shape: if k == 1 {
                        Shape::Cylinder {
                            radius: size.x / 2.0,
                            length: size.z,
                        }
                    } else {
                        Shape::Box { size }
                    },
                    origin: Isometry3::translation(at.x, at.y, at.z.max(0.0)),
                }
            })
            .collect();
        let ch = sc.checker.with_static_geometry(&statics).unwrap();
        let fg = foreground(&ch, &sc.current, &sc.obstacles);
        let scene = ch.scene_from_foreground(fg, &sc.current).unwrap();
        let hull = scene.hull().unwrap();
        for k in 0..20000 {
            let p = sample_point(&mut rng, &ch, &sc.obstacles, k, 0.4);
            if ch.in_theta_hull(&scene, &p) {
                inside += 1;
                let sets = ch.pixel_sets(&scene, &p);
                hidden_points += usize::from(sets.contains(&argus_checker::hull::PixelSet::Unseen));
                assert!(
                    hull.contains(&p),
                    "seed {seed}: {p:?} ({sets:?}) not in the voxel hull"
                );
            }
        }
    }
    println!("{inside} points in the θ-hull, {hidden_points} of them unseen by some camera");
    assert!(
        inside > 500 && hidden_points > 50,
        "{inside} {hidden_points}"
    );
}

#[test]
fn a_live_scene_carries_the_hull_dilated_by_the_reach() {
    let (sc, still) = hull_scene(5600);
    let reach = 0.25;
    let (ch, live) = live_hull_scene(&sc, reach);
    let grown = live.scene.hull().unwrap();
    let hull = still.hull().unwrap();
    assert_eq!(grown.reach(), reach);
    // The images are not grown; the voxels (over the box grown by the reach) hold the same
    // definition.
    assert_eq!(
        live.scene.cameras()[0].obstacle(),
        still.cameras()[0].obstacle()
    );
    assert_eq!(
        *grown,
        ch.theta_hull_with_reach(&live.scene, reach).unwrap()
    );
    assert!(grown.leaf_count() >= hull.leaf_count() / 2 && hull.leaf_count() > 0);
    let mut rng = ChaCha8Rng::seed_from_u64(35);
    let (lo, hi) = (ch.workspace().grown_min(), ch.workspace().grown_max());
    for _ in 0..20000 {
        let p = Point3::from(Vector3::from_fn(|a, _| rng.random_range(lo[a]..hi[a])));
        if ch.in_theta_hull(&still, &p) {
            assert!(grown.contains(&p) && hull.contains(&p), "{p:?}");
        }
    }
    // Free in the live scene means free in the still one; the reach costs some.
    let (mut s, mut only_still) = (ch.scratch(), 0);
    for _ in 0..300 {
        let q = random_q(&mut rng);
        let free_still = ch.is_free(&still, &q, &mut s).unwrap();
        let free_live = ch.is_free(&live.scene, &q, &mut s).unwrap();
        assert!(!free_live || free_still, "q {q:?}: free live, not still");
        // A robot point within the reach of an occupied voxel: never free live.
        only_still += usize::from(free_still && !free_live);
    }
    assert!(only_still > 0, "the reach must cost something");
}

#[test]
fn no_false_free_and_every_exact_hull_collision_is_a_paper_collision() {
    let mut rng = ChaCha8Rng::seed_from_u64(32);
    let (mut truly, mut far, mut fp_hull, mut fp_paper, mut exact_hits, mut loose) =
        (0usize, 0usize, 0usize, 0usize, 0usize, 0usize);
    for seed in 0..25 {
        let (sc, scene) = hull_scene(6000 + seed);
        let ch = &sc.checker;
        let paper = ch.with_method(Method::Paper);
        let fg = foreground(ch, &sc.current, &sc.obstacles);
        let paper_scene = paper.scene_from_foreground(fg, &sc.current).unwrap();
        let assumed = assumed_obstacles(ch, &sc.current, &sc.obstacles);
        let hull = scene.hull().unwrap();
        let (mut s, mut ps) = (ch.scratch(), paper.scratch());
        for k in 0..120 {
            let q = if k % 2 == 0 {
                let o = &sc.obstacles[rng.random_range(0..sc.obstacles.len())];
                let t = o.pose.translation.vector;
                [
                    (t.x + rng.random_range(-0.4..0.4)).clamp(-1.2, 1.2),
                    (t.y + rng.random_range(-0.4..0.4)).clamp(-1.2, 1.2),
                    rng.random_range(-3.0..3.0),
                ]
            } else {
                random_q(&mut rng)
            };
            let v = ch.check(&scene, &q, &mut s).unwrap();
            assert_eq!(v.collision, !ch.is_free(&scene, &q, &mut s).unwrap());
            let w = paper.check(&paper_scene, &q, &mut ps).unwrap();
            if truth::robot_intersects(ch, &q, &assumed) {
                truly += 1;
                assert!(
                    v.collision,
                    "seed {seed}: q {q:?} truly collides, hull says free"
                );
            } else if v.reason == argus_checker::Reason::Images
                && truth::robot_distance(ch, &q, &sc.obstacles) >= 0.05
            {
                far += 1;
                fp_hull += usize::from(v.collision);
                fp_paper += usize::from(w.collision);
            }
            // Points of the robot in the exact hull: the voxel hull and the paper see them.
            let pts = robot_points(ch, &q, &mut rng);
            if pts.iter().any(|p| ch.in_theta_hull(&scene, p)) {
                exact_hits += 1;
                assert!(
                    v.collision,
                    "seed {seed}: q {q:?}: a robot point is in the hull"
                );
                assert!(
                    w.collision,
                    "seed {seed}: q {q:?}: a robot point is in the exact θ-hull but the paper's predicate says free"
                );
            } else if pts.iter().any(|p| hull.contains(p)) {
                assert!(
                    v.collision,
                    "seed {seed}: q {q:?}: a robot point is in a hull voxel"
                );
            }
            loose += usize::from(v.collision && !w.collision);
        }
    }
    println!(
        "{truly} truly colliding, all collisions; {exact_hits} meet the exact hull, all paper collisions; FP among {far} clear: hull {fp_hull}, paper {fp_paper}; hull-only collisions (voxel and cover over-approximation) {loose}"
    );
    assert!(truly > 20 && exact_hits > 20);
}

#[test]
fn free_hull_motions_have_no_colliding_configuration() {
    let mut rng = ChaCha8Rng::seed_from_u64(33);
    let (mut free, mut blocked) = (0, 0);
    for seed in 0..10 {
        let (sc, scene) = hull_scene(7000 + seed);
        let ch = &sc.checker;
        let mut s = ch.scratch();
        for _ in 0..20 {
            let a = random_q(&mut rng);
            let b = nearby_motion(&mut rng, a);
            let m = ch.check_motion(&scene, &a, &b, &mut s).unwrap();
            if !m.free {
                blocked += 1;
                continue;
            }
            free += 1;
            let hit = dense_collision(ch, &scene, &a, &b, 500);
            assert!(
                hit.is_none(),
                "seed {seed}: free motion {a:?} -> {b:?} collides at t = {hit:?}"
            );
        }
    }
    println!("motions: {free} free, {blocked} blocked");
    assert!(free > 10 && blocked > 5);
}

#[test]
fn the_hull_image_shows_every_voxel() {
    let (sc, scene) = hull_scene(5700);
    let ch = &sc.checker;
    let hull = scene.hull().unwrap();
    assert!(hull.leaf_count() > 0);
    for (k, cam) in ch.cameras().iter().enumerate() {
        let img = ch.hull_image(&scene, k).unwrap();
        let mut shown = 0;
        for leaf in hull.grid().leaves() {
            let (lo, hi) = hull.grid().leaf_box(leaf);
            let c = nalgebra::center(&lo, &hi);
            if let Some(p) = cam.project(&c) {
                let (u, v) = ((p.x + 0.5).floor(), (p.y + 0.5).floor());
                if u >= 0.0 && v >= 0.0 && u < f64::from(cam.width()) && v < f64::from(cam.height())
                {
                    assert!(
                        img.get(u as u32, v as u32),
                        "{leaf:?} not shown in {}",
                        cam.name()
                    );
                    shown += 1;
                }
            }
        }
        assert!(shown > 0 && img.count() > 0);
    }
    // Without a hull (the paper's method) there is no hull image.
    let paper = ch.with_method(Method::Paper);
    let fg = foreground(ch, &sc.current, &sc.obstacles);
    let ps = paper.scene_from_foreground(fg, &sc.current).unwrap();
    assert!(paper.hull_image(&ps, 0).is_none());
}

#[test]
fn scenes_belong_to_their_method_and_a_bad_reach_is_an_error() {
    use argus_checker::CheckerError;
    let (sc, scene) = hull_scene(5800);
    let paper = sc.checker.with_method(Method::Paper);
    let mut s = paper.scratch();
    let q = random_q(&mut ChaCha8Rng::seed_from_u64(1));
    assert!(matches!(
        paper.is_free(&scene, &q, &mut s),
        Err(CheckerError::SceneForHull)
    ));
    let fg = foreground(&sc.checker, &sc.current, &sc.obstacles);
    let paper_scene = paper.scene_from_foreground(fg, &sc.current).unwrap();
    assert!(matches!(
        sc.checker.is_free(&paper_scene, &q, &mut s),
        Err(CheckerError::SceneWithoutHull)
    ));
    for bad in [f64::NAN, -0.1, f64::INFINITY] {
        assert!(
            sc.checker.theta_hull_with_reach(&scene, bad).is_err(),
            "{bad}"
        );
    }
}
