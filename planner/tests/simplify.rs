//! Path shortcutting and smoothing never lengthen a path and never make it invalid.

mod common;

use argus_planner::simplify::{path_is_valid, path_length, shortcut, simplify, smooth};
use argus_planner::{Planner, RrtConnect, Termination};
use common::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

type WorldFn = fn() -> (argus_planner::JointSpace, World, Vec<f64>, Vec<f64>);

#[test]
fn simplified_paths_are_shorter_and_valid() {
    for world_fn in [discs_2d as WorldFn, gap_2d as WorldFn, boxes_6d as WorldFn] {
        let (space, world, start, goal) = world_fn();
        for seed in 0..4 {
            let checker = checker(&space, &world);
            // A small range gives long, jagged raw paths.
            let mut p = RrtConnect::new(space.clone(), &checker, 0.05, seed).unwrap();
            let sol = p
                .solve(&start, &goal, &Termination::iterations(50_000))
                .unwrap();
            assert!(sol.is_found());
            let raw = sol.path;
            let len = path_length(&space, &raw);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);

            let a = shortcut(&checker, &raw, 200, &mut rng);
            assert!(path_length(&space, &a) <= len + 1e-12);
            assert_path_valid(&space, &world, &a, &start, &goal);

            let b = smooth(&space, &checker, &raw, 20, 0.5);
            assert!(path_length(&space, &b) <= len + 1e-12);
            assert_path_valid(&space, &world, &b, &start, &goal);

            let c = simplify(&space, &checker, &raw, 200, 10, &mut rng);
            assert!(path_length(&space, &c) <= path_length(&space, &a) + len);
            assert!(path_length(&space, &c) <= len + 1e-12);
            assert_path_valid(&space, &world, &c, &start, &goal);
            assert!(path_is_valid(&checker, &c));
            assert!(c.len() <= raw.len());
        }
    }
}

#[test]
fn shortcut_is_deterministic_for_a_seed() {
    let (space, world, start, goal) = discs_2d();
    let checker = checker(&space, &world);
    let mut p = RrtConnect::new(space.clone(), &checker, 0.05, 1).unwrap();
    let raw = p
        .solve(&start, &goal, &Termination::iterations(50_000))
        .unwrap()
        .path;
    let run = || shortcut(&checker, &raw, 100, &mut ChaCha8Rng::seed_from_u64(7));
    assert_eq!(run(), run());
    assert!(!path_is_valid(&checker, &[]));
}

/// Refuses every motion longer than one unit, counting the checks.
struct ShortOnly(std::cell::Cell<usize>);

impl argus_planner::StateValidity for ShortOnly {
    fn is_valid(&self, _: &[f64]) -> bool {
        true
    }
}

impl argus_planner::MotionValidity for ShortOnly {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.0.set(self.0.get() + 1);
        (a[0] - b[0]).abs() <= 1.0
    }
}

#[test]
fn shortcut_checks_each_refused_pair_once() {
    // Unit steps: every shortcut spans two or more units and is refused.
    let path: Vec<Vec<f64>> = (0..6).map(|k| vec![k as f64]).collect();
    let v = ShortOnly(std::cell::Cell::new(0));
    let out = shortcut(&v, &path, 1000, &mut ChaCha8Rng::seed_from_u64(3));
    assert_eq!(out, path);
    // 6 waypoints: 10 pairs (i, j ≥ i + 2), each checked once, then shortcutting stops.
    assert_eq!(v.0.get(), 10);
    // A path that can shrink: checks never repeat a refused pair of waypoints.
    let path: Vec<Vec<f64>> = (0..12).map(|k| vec![0.25 * k as f64]).collect();
    let v = ShortOnly(std::cell::Cell::new(0));
    let out = shortcut(&v, &path, 1000, &mut ChaCha8Rng::seed_from_u64(3));
    assert!(out.len() < path.len());
    assert!(v.0.get() <= 11 * 10 / 2, "{} checks", v.0.get());
}

#[test]
fn simplify_does_not_ask_again_about_a_pair_smoothing_left_in_place() {
    // The corner (1, 1) cannot be cut (the shortcut spans two units) but is smoothed toward
    // (1, 0.5); the final sweep would ask about the same two end points again.
    let path = vec![vec![0.0, 0.0], vec![1.0, 1.0], vec![2.0, 0.0]];
    let space = argus_planner::JointSpace::new(vec![-5.0; 2], vec![5.0; 2], vec![]).unwrap();
    let v = ShortOnly(std::cell::Cell::new(0));
    let out = simplify(&space, &v, &path, 30, 2, &mut ChaCha8Rng::seed_from_u64(3));
    assert_eq!(out.len(), 3);
    assert_eq!(out[0], path[0]);
    assert_eq!(out[2], path[2]);
    assert_eq!(
        out[1],
        vec![1.0, 0.25],
        "two smoothing passes halve the corner twice"
    );
    // One refused shortcut, two segments for each of the two smoothing moves, and nothing
    // more: the refused pair of unchanged end points is not asked again.
    assert_eq!(v.0.get(), 5);
}
