//! The validities both cell loops creep with, on `box_put_down` where the image loop creeps:
//! the image side answers `is_motion_valid_by` exactly as the checker's query for the reach
//! of that age and refuses an age beyond the window; the baseline's `ObstacleWorld` is never
//! less conservative than its obstacles grown by hand for the age asked, in either order of
//! asking.

mod common;

use std::sync::Arc;

use argus_cell::{KnownGeometry, ObstacleWorld, SharedImageValidity};
use argus_checker::geometry::Shape;
use argus_planner::MotionValidity;
use argus_planner::replan::Action;
use argus_scenarios::run::{KeepFrames, RunOptions};
use nalgebra::{Isometry3, Vector3};
use rand::{RngExt, SeedableRng};

const V_MAX: f64 = 1.6;

/// `n` motions from `q` (some short, some long), joint by joint within the limits.
fn motions_from(q: &[f64], n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|k| {
            let r = if k % 2 == 0 { 0.05 } else { 0.4 };
            q.iter().map(|x| x + rng.random_range(-r..r)).collect()
        })
        .collect()
}

#[test]
fn the_image_side_answers_for_the_age_asked_and_refuses_beyond_the_window() {
    let l = argus_scenarios::load(&common::library("box_put_down")).unwrap();
    let opts = RunOptions {
        keep_frames: KeepFrames::Changes { max: 20 },
        no_baseline: true,
        duration: Some(1.0),
        ..RunOptions::default()
    };
    let log = argus_scenarios::run::run(&l, &opts, &mut |_, _| {}).unwrap();
    let kept = log
        .kept
        .iter()
        .find(|k| k.action == Action::Creeping)
        .expect("box_put_down creeps within its first second");
    let checker = Arc::new(l.checker.clone());
    let scene = kept.scene.clone();
    let reach = scene.reach();
    assert!(reach > 0.2, "{reach}");
    let validity =
        SharedImageValidity::new(checker.clone(), scene.clone()).with_people_speed(V_MAX);
    let rest = &kept.ahead[0];
    let mut s = checker.scratch();
    let (mut freed, mut checked) = (0, 0);
    for b in motions_from(rest, 40, 3) {
        if checker.robot().validate_config(&b).is_err() {
            continue;
        }
        let whole = validity.is_motion_valid(rest, &b);
        assert!(!whole, "the rest is refused, so is every motion from it");
        for age in [
            0.0,
            0.03,
            1.0 / 30.0 + 0.03,
            0.9 * reach / V_MAX,
            reach / V_MAX,
        ] {
            let by = validity.is_motion_valid_by(rest, &b, age);
            let r = (V_MAX * age).min(reach);
            let direct = checker
                .check_motion_within(&scene, rest, &b, r, &mut s)
                .unwrap();
            assert_eq!(by, direct.free, "age {age}: {b:?}");
            checked += 1;
            freed += usize::from(by);
        }
        for age in [reach / V_MAX * 1.01, -0.01, f64::NAN, f64::INFINITY] {
            assert!(!validity.is_motion_valid_by(rest, &b, age), "age {age}");
        }
    }
    println!("{checked} motions by age, {freed} free");
    assert!(checked > 60 && freed > 5, "{checked} {freed}");
    // Without a people speed the answer is the whole growth's.
    let plain = SharedImageValidity::new(checker, scene);
    for b in motions_from(rest, 10, 4) {
        assert_eq!(
            plain.is_motion_valid_by(rest, &b, 0.0),
            plain.is_motion_valid(rest, &b)
        );
    }
}

#[test]
fn the_baseline_world_is_never_less_conservative_than_its_obstacles_grown_for_the_age() {
    let l = argus_scenarios::load(&common::library("box_put_down")).unwrap();
    let robot = Arc::new(l.checker.robot().clone());
    let bare = Arc::new(KnownGeometry::new(robot).unwrap());
    let boxed = || {
        vec![(
            "box".to_string(),
            Shape::Box {
                size: Vector3::repeat(0.4),
            },
            Isometry3::translation(0.5, 0.0, 1.0),
        )]
    };
    let reach = V_MAX * (1.0 / 30.0 + 0.03 + 0.1);
    let grown = |age: f64| {
        KnownGeometry::clone(&bare)
            .with_moving_obstacles(boxed(), V_MAX * age)
            .unwrap()
    };
    let (short, long) = (0.02, 0.16);
    let (ref_short, ref_long) = (grown(short), grown(long));
    let (lo, hi) = common::joint_box(l.checker.robot());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let starts: Vec<Vec<f64>> = (0..150)
        .map(|_| {
            lo.iter()
                .zip(&hi)
                .map(|(a, b)| rng.random_range(*a..*b))
                .collect()
        })
        .collect();
    let (mut differ, mut total) = (0, 0);
    for (k, a) in starts.iter().enumerate() {
        for b in motions_from(a, 2, 10 + k as u64) {
            for order in [[short, long], [long, short]] {
                let world = ObstacleWorld::new(&bare, boxed(), reach, V_MAX).unwrap();
                for (i, age) in order.into_iter().enumerate() {
                    let by = world.is_motion_valid_by(a, &b, age);
                    let reference = if age == short { &ref_short } else { &ref_long };
                    let truth = reference.is_motion_valid(a, &b);
                    assert!(
                        !by || truth,
                        "age {age} (asked {i}th): free, grown by hand not"
                    );
                    if i == 0 {
                        assert_eq!(by, truth, "the first age asked is answered for itself");
                    }
                    total += 1;
                }
                assert!(!world.is_motion_valid_by(a, &b, reach / V_MAX * 1.01));
            }
            differ +=
                usize::from(ref_short.is_motion_valid(a, &b) != ref_long.is_motion_valid(a, &b));
        }
    }
    println!("{total} answers; the two ages differ on {differ} motions");
    assert!(
        differ > 3,
        "the motions must tell the ages apart ({differ})"
    );
}
