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
