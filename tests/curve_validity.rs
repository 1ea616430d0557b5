//! Corner blends checked on the default cell by both validity sides (`And(image, known)`,
//! what planning uses): every blend certified free is free at dense configurations along
//! it, some blends are refused, and a piece of a blend is checked as that piece.

mod common;

use std::path::Path;

use argus_cell::ImageValidity;
use argus_planner::{And, Blend, MotionValidity, StateValidity};
use rand::{RngExt, SeedableRng};

#[test]
fn blends_certified_on_the_default_cell_are_free_when_sampled_densely() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/library/default_cell/scenario.toml");
    let l = argus_scenarios::load(&path).unwrap();
    let scene = l.scene().unwrap();
    let known = l.known_geometry().unwrap();
    let validity = And(ImageValidity::new(&l.checker, &scene), &known);
    let robot = l.checker.robot();
    let (lo, hi) = common::joint_box(robot);
    let plan = l.scenario.plan.clone().unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    let jitter = |rng: &mut rand_chacha::ChaCha8Rng, q: &[f64], r: f64| -> Vec<f64> {
        q.iter()
            .zip(lo.iter().zip(&hi))
            .map(|(x, (a, b))| (x + rng.random_range(-r..r)).clamp(*a, *b))
            .collect()
    };
    let (mut free, mut refused) = (0, 0);
    let mut q = vec![0.0; robot.dof()];
    for n in 0..60 {
        let base = if n % 2 == 0 { &plan.start } else { &plan.goal };
        let a = jitter(&mut rng, base, 0.5);
        let w = jitter(&mut rng, &a, 0.6);
        let b = jitter(&mut rng, &w, 0.6);
        let Some(blend) = Blend::corner(&a, &w, &b, 0.4) else {
            continue;
        };
        if !validity.is_curve_valid(&blend, 0.0, 1.0) {
            refused += 1;
            continue;
        }
        free += 1;
        for i in 0..=600 {
            blend.point(i as f64 / 600.0, &mut q);
            assert!(
                validity.is_valid(&q),
                "certified blend {blend:?} collides at u = {i}/600"
            );
        }
        // The piece before the middle is checked on its own: its end is where it stops.
        blend.point(0.5, &mut q);
        assert!(validity.is_valid(&q));
        assert!(validity.is_curve_valid(&blend, 0.0, 0.5));
    }
    assert!(free > 5 && refused > 5, "free {free}, refused {refused}");
}
