//! Conservativeness against exact 3-D truth: on random scenes, no configuration that truly
//! intersects an obstacle masked in at most θ cameras is reported free; motions reported free
//! have no colliding configuration on them.

mod common;

use common::*;
use rand::{RngExt, SeedableRng};

#[test]
fn no_false_free_on_random_scenes() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let (mut truly_colliding, mut far, mut false_positive, mut outside) =
        (0usize, 0usize, 0usize, 0usize);
    for seed in 0..30 {
        let sc = random_scene(3000 + seed);
        let ch = &sc.checker;
        let theta = ch.config().theta;
        let masked = masked_counts(ch, &sc.current, &sc.obstacles);
        let assumed: Vec<_> = sc
            .obstacles
            .iter()
            .zip(&masked)
            .filter(|(_, m)| **m <= theta)
            .map(|(o, _)| o.clone())
            .collect();
        let fg = foreground(ch, &sc.current, &sc.obstacles);
        let scene = ch.scene_from_foreground(fg, &sc.current).unwrap();
        let mut s = ch.scratch();
        for k in 0..150 {
            // Half the samples near the obstacles, where it matters.
            let q = if k % 2 == 0 && !sc.obstacles.is_empty() {
                let o = &sc.obstacles[rng.random_range(0..sc.obstacles.len())];
                let t = o.pose.translation.vector;
                [
                    t.x + rng.random_range(-0.4..0.4),
                    t.y + rng.random_range(-0.4..0.4),
                    rng.random_range(-3.0..3.0),
                ]
            } else {
                [
                    rng.random_range(-1.2..1.2),
                    rng.random_range(-1.2..1.2),
                    rng.random_range(-3.0..3.0),
                ]
            };
            let q = [q[0].clamp(-1.2, 1.2), q[1].clamp(-1.2, 1.2), q[2]];
            let v = ch.check(&scene, &q, &mut s).unwrap();
            if truth::robot_intersects(ch, &q, &assumed) {
                truly_colliding += 1;
                assert!(
                    v.collision,
                    "seed {seed}: q {q:?} truly collides but was reported free: {v:?}"
                );
            } else if v.reason == argus_checker::Reason::OutsideWorkspace {
                outside += 1;
            } else if truth::robot_distance(ch, &q, &sc.obstacles) >= 0.05 {
                far += 1;
                false_positive += usize::from(v.collision);
            }
        }
    }
    println!(
        "random scenes: {truly_colliding} truly colliding configurations, all reported; false-positive rate {:.1} % ({false_positive}/{far}) among configurations >= 5 cm from every obstacle; {outside} outside the workspace",
        100.0 * false_positive as f64 / far.max(1) as f64
    );
    assert!(
        truly_colliding > 20,
        "the sample must contain real collisions"
    );
}

#[test]
fn free_motions_have_no_colliding_configuration() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    let (mut free, mut blocked) = (0, 0);
    for seed in 0..10 {
        let sc = random_scene(4000 + seed);
        let ch = &sc.checker;
        let fg = foreground(ch, &sc.current, &sc.obstacles);
        let scene = ch.scene_from_foreground(fg, &sc.current).unwrap();
        let mut s = ch.scratch();
        for _ in 0..20 {
            let a = [
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-3.0..3.0),
            ];
            let b = nearby_motion(&mut rng, a);
            let m = ch.check_motion(&scene, &a, &b, &mut s).unwrap();
            if !m.free {
                blocked += 1;
                continue;
            }
            free += 1;
            // Three times denser than the motion check's own samples, offset between them.
            let hit = dense_collision(ch, &scene, &a, &b, 3 * m.samples);
            assert!(
                hit.is_none(),
                "seed {seed}: free motion {a:?} -> {b:?} collides at t = {hit:?}"
            );
        }
    }
    println!("motions: {free} free, {blocked} blocked");
    assert!(free > 10 && blocked > 5);
}
