//! Planning speed on the default cell: RRT-Connect from the scenario's start to its goal over
//! the full validity (joint limits, self-collision, static objects, image predicate), seeds
//! varied per iteration; shortcutting and time parametrization of the found path, and rounding
//! its corners.

use std::hint::black_box;
use std::time::Duration;

use argus_cell::ImageValidity;
use argus_planner::replan::TimedMotion;
use argus_planner::timing::{TimingLimits, TimingOptions, time_optimal};
use argus_planner::{And, JointSpace, Planner, RrtConnect, Termination};
use criterion::{Criterion, criterion_group, criterion_main};
use rand::SeedableRng;

fn planning(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios/library/default_cell/scenario.toml");
    let l = argus_scenarios::load(&path).expect("default cell loads");
    let scene = l.scene().unwrap();
    let known = l.known_geometry().unwrap();
    let validity = And(ImageValidity::new(&l.checker, &scene), &known);
    let robot = l.checker.robot();
    let lo: Vec<f64> = (0..robot.dof())
        .map(|k| robot.active_joint(k).limits.lower)
        .collect();
    let hi: Vec<f64> = (0..robot.dof())
        .map(|k| robot.active_joint(k).limits.upper)
        .collect();
    let space = JointSpace::new(lo, hi, vec![]).unwrap();
    let plan = l.scenario.plan.clone().unwrap();
    let mut g = c.benchmark_group("plan");
    g.sample_size(20).measurement_time(Duration::from_secs(20));
    let mut seed = 0;
    g.bench_function("rrt-connect default cell (planning only)", |b| {
        b.iter(|| {
            seed += 1;
            let mut p = RrtConnect::new(space.clone(), &validity, 0.5, seed).unwrap();
            let s = p
                .solve(
                    &plan.start,
                    &plan.goal,
                    &Termination::time(Duration::from_secs(5)),
                )
                .unwrap();
            black_box(s)
        })
    });
    let mut p = RrtConnect::new(space.clone(), &validity, 0.5, 1).unwrap();
    let found = p
        .solve(
            &plan.start,
            &plan.goal,
            &Termination::time(Duration::from_secs(5)),
        )
        .unwrap();
    g.bench_function("shortcut + smooth (30 attempts, 2 passes)", |b| {
        b.iter(|| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
            black_box(argus_planner::simplify::simplify(
                &space,
                &validity,
                &found.path,
                30,
                2,
                &mut rng,
            ))
        })
    });
    let limits = TimingLimits {
        velocity: (0..robot.dof())
            .map(|k| robot.active_joint(k).limits.velocity)
            .collect(),
        acceleration: (0..robot.dof())
            .map(|k| 2.0 * robot.active_joint(k).limits.velocity)
            .collect(),
    };
    g.bench_function("time-optimal trajectory of the found path", |b| {
        b.iter(|| black_box(time_optimal(&found.path, &limits, &TimingOptions::default()).unwrap()))
    });
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let short = argus_planner::simplify::simplify(&space, &validity, &found.path, 30, 2, &mut rng);
    let budget = argus_planner::replan::blend_stop_budget(&limits);
    // Rounding the corners (one curve check each) and timing through them, as `argus plan
    // --blend 0.1` and a blending replanner do.
    g.bench_function("blend corners (0.1 rad) + time through them", |b| {
        b.iter(|| {
            black_box(
                TimedMotion::through_corners(&short, 0.1, &limits, 0.0, budget, &validity).unwrap(),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, planning);
criterion_main!(benches);
