//! Differential test of the order of the two validity sides in planning: on the default
//! cell, the image predicate first (`And(image, known)`, what `argus plan`, the suite and the
//! replanner use) gives exactly the verdicts of known geometry first and of each side asked
//! on its own with fresh state (no memo, no scratch carried over), on random motions of which
//! each side rejects some; and RRT-Connect under an iteration limit returns the same path in
//! both orders.

mod common;

use std::path::Path;

use argus_cell::ImageValidity;
use argus_planner::{
    And, JointSpace, MotionValidity, Planner, RrtConnect, StateValidity, Termination,
};
use rand::{RngExt, SeedableRng};

#[test]
fn image_first_gives_the_verdicts_and_plans_of_known_geometry_first() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library/default_cell/scenario.toml");
    let l = argus_scenarios::load(&path).unwrap();
    let scene = l.scene().unwrap();
    let known = l.known_geometry().unwrap();
    let image = ImageValidity::new(&l.checker, &scene);
    let image_first = And(image.clone(), &known);
    let known_first = And(&known, image);
    let robot = l.checker.robot();
    let (lo, hi) = common::joint_box(robot);
    let plan = l.scenario.plan.clone().unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let (mut free, mut image_rejects, mut known_rejects) = (0, 0, 0);
    for n in 0..80 {
        // Short motions around the plan's start and goal, some reaching into the table or the
        // person; the first end point is a plain configuration check too.
        let base = if n % 2 == 0 { &plan.start } else { &plan.goal };
        let jitter = |rng: &mut rand_chacha::ChaCha8Rng, q: &[f64], r: f64| -> Vec<f64> {
            q.iter()
                .zip(lo.iter().zip(&hi))
                .map(|(x, (a, b))| (x + rng.random_range(-r..r)).clamp(*a, *b))
                .collect()
        };
        let a = jitter(&mut rng, base, 0.6);
        let b = jitter(&mut rng, &a, 0.5);
        let fresh_known = known.clone();
        let (i, k) = (
            l.checker
                .check_motion(&scene, &a, &b, &mut l.checker.scratch())
                .map(|m| m.free)
                .unwrap_or(false),
            fresh_known.is_motion_valid_unmemoised(&a, &b),
        );
        assert_eq!(
            image_first.is_motion_valid(&a, &b),
            i && k,
            "{a:?} -> {b:?}"
        );
        assert_eq!(
            known_first.is_motion_valid(&a, &b),
            i && k,
            "{a:?} -> {b:?}"
        );
        assert_eq!(image_first.is_valid(&a), known_first.is_valid(&a));
        free += usize::from(i && k);
        image_rejects += usize::from(!i);
        known_rejects += usize::from(!k);
    }
    assert!(
        free > 5 && image_rejects > 5 && known_rejects > 5,
        "free {free}, image rejects {image_rejects}, known rejects {known_rejects}"
    );
    let space = JointSpace::new(lo, hi, vec![]).unwrap();
    for seed in [1, 2] {
        let term = Termination::iterations(3000);
        let p1 = RrtConnect::new(space.clone(), &image_first, 0.5, seed)
            .unwrap()
            .solve(&plan.start, &plan.goal, &term)
            .unwrap();
        let p2 = RrtConnect::new(space.clone(), &known_first, 0.5, seed)
            .unwrap()
            .solve(&plan.start, &plan.goal, &term)
            .unwrap();
        assert!(p1.is_found(), "seed {seed}: {:?}", p1.status);
        assert_eq!(p1.path, p2.path, "seed {seed}");
    }
}
