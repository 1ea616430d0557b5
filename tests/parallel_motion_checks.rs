//! Long motion checks from many threads at once: each long θ-hull motion check sweeps its two
//! halves side by side, and while a thread waits for the other half rayon may run another
//! check on it, which then finds that thread's query buffers in use. On the default cell,
//! long random motions checked inside a parallel loop give exactly the verdicts of the same
//! checks made one by one (and nothing panics).

mod common;

use argus_cell::ImageValidity;
use argus_planner::MotionValidity;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

#[test]
fn long_motions_checked_in_parallel_loops_give_the_serial_verdicts() {
    let l = argus_scenarios::load(&common::library("default_cell")).unwrap();
    let scene = l.scene().unwrap();
    let image = ImageValidity::new(&l.checker, &scene);
    let (lo, hi) = common::joint_box(l.checker.robot());
    let plan = l.scenario.plan.clone().unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    // From the plan's start and goal to far configurations: long motions, some free.
    let motions: Vec<(Vec<f64>, Vec<f64>)> = (0..96)
        .map(|n| {
            let from = if n % 2 == 0 { &plan.start } else { &plan.goal };
            let r = if n % 3 == 0 { 2.5 } else { 1.2 };
            let to = from
                .iter()
                .zip(lo.iter().zip(&hi))
                .map(|(x, (a, b))| (x + rng.random_range(-r..r)).clamp(*a, *b))
                .collect();
            (from.to_vec(), to)
        })
        .collect();
    let serial: Vec<bool> = motions
        .iter()
        .map(|(a, b)| image.is_motion_valid(a, b))
        .collect();
    // More threads than this machine's cores: more stealing while halves wait.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(6)
        .build()
        .unwrap();
    // Rounds enough that a check finding its thread's buffers in use happens (with
    // `borrow_mut` in `with_scratch` instead of `try_borrow_mut` this test panicked).
    for _ in 0..12 {
        let parallel: Vec<bool> = pool.install(|| {
            motions
                .par_iter()
                .map(|(a, b)| image.is_motion_valid(a, b))
                .collect()
        });
        assert_eq!(parallel, serial);
    }
    let free = serial.iter().filter(|v| **v).count();
    assert!((10..=86).contains(&free), "free {free} of 96");
}
