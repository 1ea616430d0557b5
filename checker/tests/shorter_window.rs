//! Queries for a shorter window than a live scene's (`is_free_within`, `check_motion_within`)
//! against their brute-force reference: a configuration free within reach `r` keeps every
//! robot point more than `r` from every sampled point of the hull's definition; a motion free
//! within `r` has no configuration along it that is not free within `r`; the scene's own reach
//! gives the plain verdicts; a shorter window frees what the whole one refuses.

mod common;

use argus_checker::{Checker, Method, Scene};
use common::*;
use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Points of `still`'s exact hull (the definition, per point) among uniform samples of the
/// grown box and samples near the obstacles.
fn definition_points(ch: &Checker, still: &Scene, sc: &RandomScene) -> Vec<Point3<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let (lo, hi) = (ch.workspace().grown_min(), ch.workspace().grown_max());
    let mut out = Vec::new();
    for k in 0..40_000 {
        let p = if k % 2 == 0 {
            Point3::from(Vector3::from_fn(|a, _| rng.random_range(lo[a]..hi[a])))
        } else {
            let o = &sc.obstacles[rng.random_range(0..sc.obstacles.len())];
            o.pose * Point3::from(Vector3::from_fn(|_, _| rng.random_range(-0.4..0.4)))
        };
        if ch.in_theta_hull(still, &p) {
            out.push(p);
        }
    }
    out
}

/// The smallest distance between `a` and `b`'s points.
fn gap(a: &[Point3<f64>], b: &[Point3<f64>]) -> f64 {
    a.iter()
        .flat_map(|p| b.iter().map(move |x| (p - x).norm()))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_configuration_free_within_a_reach_keeps_that_reach_from_the_definition() {
    let reach = 0.25;
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let (mut close, mut freed) = (0, 0);
    for seed in 0..4 {
        let sc = random_scene_with(5600 + seed, 1, Method::Hull);
        let fg = foreground(&sc.checker, &sc.current, &sc.obstacles);
        let still = sc.checker.scene_from_foreground(fg, &sc.current).unwrap();
        let (ch, live) = live_hull_scene(&sc, reach);
        let defined = definition_points(&ch, &still, &sc);
        assert!(defined.len() > 200, "{}", defined.len());
        let mut s = ch.scratch();
        for _ in 0..150 {
            let q = random_q(&mut rng);
            let whole = ch.is_free(&live.scene, &q, &mut s).unwrap();
            assert_eq!(
                ch.is_free_within(&live.scene, &q, reach, &mut s).unwrap(),
                whole,
                "the scene's own reach is the plain query"
            );
            let points = robot_points(&ch, &q, &mut rng);
            let d = gap(&points, &defined);
            let mut before = whole;
            for r in [0.2, 0.1, 0.05, 0.0] {
                let free = ch.is_free_within(&live.scene, &q, r, &mut s).unwrap();
                assert!(!before || free, "a shorter reach never refuses more");
                before = free;
                if free {
                    assert!(
                        d > r,
                        "seed {seed} q {q:?}: free within {r} m, {d} m from H"
                    );
                }
                close += usize::from(d < r);
            }
            freed +=
                usize::from(!whole && ch.is_free_within(&live.scene, &q, 0.1, &mut s).unwrap());
        }
    }
    println!("{close} configurations within a reach of H; {freed} freed by 0.1 m");
    assert!(close > 50, "the sample must come close to H ({close})");
    assert!(freed > 10, "a shorter window must free some ({freed})");
}

#[test]
fn a_motion_free_within_a_reach_has_every_configuration_free_within_it() {
    let reach = 0.25;
    let mut rng = ChaCha8Rng::seed_from_u64(43);
    let (mut free, mut blocked, mut freed) = (0, 0, 0);
    for seed in 0..6 {
        let sc = random_scene_with(7100 + seed, 1, Method::Hull);
        let (ch, live) = live_hull_scene(&sc, reach);
        let mut s = ch.scratch();
        for _ in 0..25 {
            let a = random_q(&mut rng);
            let b = nearby_motion(&mut rng, a);
            let whole = ch.check_motion(&live.scene, &a, &b, &mut s).unwrap();
            let same = ch
                .check_motion_within(&live.scene, &a, &b, reach, &mut s)
                .unwrap();
            assert_eq!(same, whole, "the scene's own reach is the plain check");
            for r in [0.1, 0.0] {
                let m = ch
                    .check_motion_within(&live.scene, &a, &b, r, &mut s)
                    .unwrap();
                if !m.free {
                    blocked += 1;
                    continue;
                }
                free += 1;
                freed += usize::from(!whole.free && r == 0.1);
                for i in 0..=300 {
                    let t = (f64::from(i) + 0.37) / 301.0;
                    let q: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect();
                    assert!(
                        ch.is_free_within(&live.scene, &q, r, &mut s).unwrap(),
                        "seed {seed}: {a:?} -> {b:?} free within {r} m, not at t = {t}"
                    );
                }
            }
        }
    }
    println!("motions within a shorter reach: {free} free, {blocked} blocked, {freed} freed");
    assert!(free > 20 && blocked > 10 && freed > 3);
}

#[test]
fn a_reach_beyond_the_scene_is_refused_and_the_paper_answers_with_its_whole_growth() {
    let sc = random_scene_with(5600, 1, Method::Hull);
    let (ch, live) = live_hull_scene(&sc, 0.25);
    let mut s = ch.scratch();
    let q = sc.current.clone();
    for bad in [0.2501, -0.01, f64::NAN, f64::INFINITY] {
        assert!(
            ch.is_free_within(&live.scene, &q, bad, &mut s).is_err(),
            "{bad}"
        );
        assert!(
            ch.check_motion_within(&live.scene, &q, &q, bad, &mut s)
                .is_err(),
            "{bad}"
        );
    }
    let paper = random_scene_with(5600, 1, Method::Paper);
    let fg = foreground(&paper.checker, &paper.current, &paper.obstacles);
    let scene = paper
        .checker
        .scene_from_foreground(fg, &paper.current)
        .unwrap();
    let (pc, mut s) = (&paper.checker, paper.checker.scratch());
    let mut rng = ChaCha8Rng::seed_from_u64(44);
    for _ in 0..40 {
        let a = random_q(&mut rng);
        let b = nearby_motion(&mut rng, a);
        assert_eq!(
            pc.check_motion_within(&scene, &a, &b, 0.0, &mut s).unwrap(),
            pc.check_motion(&scene, &a, &b, &mut s).unwrap()
        );
        assert_eq!(
            pc.is_free_within(&scene, &a, 0.0, &mut s).unwrap(),
            pc.is_free(&scene, &a, &mut s).unwrap()
        );
    }
}
