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
        let assumed = assumed_obstacles(ch, &sc.current, &sc.obstacles);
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

/// A quadratic Bézier `(1−t)²p0 + 2t(1−t)w + t²p2`, with each joint's variation over an
/// interval bounded by the interval's width times the larger end speed (`dq/dt` is affine, so
/// `|dq/dt|` peaks at an end), times `lie` (1: a sound bound; below 1: a broken one).
struct Quad {
    p: [[f64; 3]; 3],
    lie: f64,
}

impl Quad {
    fn at(&self, t: f64, k: usize) -> f64 {
        let [p0, w, p2] = self.p;
        (1.0 - t) * (1.0 - t) * p0[k] + 2.0 * t * (1.0 - t) * w[k] + t * t * p2[k]
    }
}

impl argus_checker::MotionPath for Quad {
    fn pose(&self, t: f64, q: &mut [f64]) {
        for (k, q) in q.iter_mut().enumerate() {
            *q = self.at(t, k);
        }
    }

    fn variation(&self, t0: f64, t1: f64, out: &mut [f64]) {
        let [p0, w, p2] = self.p;
        for (k, o) in out.iter_mut().enumerate() {
            let speed = |t: f64| 2.0 * ((1.0 - t) * (w[k] - p0[k]) + t * (p2[k] - w[k]));
            *o = self.lie * (t1 - t0) * speed(t0).abs().max(speed(t1).abs());
        }
    }

    fn control_points(&self) -> [&[f64]; 3] {
        [&self.p[0], &self.p[1], &self.p[2]]
    }
}

/// Curves through the planar robot's joint box, under both collision methods: every curve
/// reported free is free at 1500 configurations along it; a bound 20× too small lets through
/// some that are not; and a segment checked as a path gets the segment check's verdict.
#[test]
fn free_curves_have_no_colliding_configuration() {
    use argus_checker::{Method, Segment};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    for method in [Method::Paper, Method::Hull] {
        let (mut free, mut blocked, mut caught) = (0, 0, 0);
        for seed in 0..30 {
            let sc = random_scene_with(4100 + seed, 1, method);
            let ch = &sc.checker;
            let fg = foreground(ch, &sc.current, &sc.obstacles);
            let scene = ch.scene_from_foreground(fg, &sc.current).unwrap();
            let mut s = ch.scratch();
            let mut dense = ch.scratch();
            for _ in 0..40 {
                let p0 = [
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-3.0..3.0),
                ];
                // Two short random steps each way: curves up to 2 rad long per joint.
                let w = nearby_motion(&mut rng, p0);
                let w = nearby_motion(&mut rng, w);
                let p2 = nearby_motion(&mut rng, w);
                let p2 = nearby_motion(&mut rng, p2);
                let quad = Quad {
                    p: [p0, w, p2],
                    lie: 1.0,
                };
                let m = ch.check_path(&scene, &quad, &mut s).unwrap();
                let mut q = [0.0; 3];
                let hit = (0..=1500).any(|i| {
                    argus_checker::MotionPath::pose(&quad, i as f64 / 1500.0, &mut q);
                    !ch.is_free(&scene, &q, &mut dense).unwrap()
                });
                if m.free {
                    free += 1;
                    assert!(
                        !hit,
                        "{method:?} seed {seed}: free curve {:?} collides",
                        quad.p
                    );
                } else {
                    blocked += 1;
                }
                let lying = Quad {
                    p: quad.p,
                    lie: 0.05,
                };
                caught += usize::from(ch.check_path(&scene, &lying, &mut s).unwrap().free && hit);
                let segment = Segment { a: &p0, b: &p2 };
                assert_eq!(
                    ch.check_path(&scene, &segment, &mut s).unwrap().free,
                    ch.check_motion(&scene, &p0, &p2, &mut s).unwrap().free,
                    "{method:?} seed {seed}: {p0:?} -> {p2:?}"
                );
            }
        }
        println!(
            "{method:?} curves: {free} free, {blocked} blocked, {caught} let through by a broken bound"
        );
        assert!(free > 10 && blocked > 5, "{method:?}: {free} {blocked}");
        assert!(
            caught > 0,
            "{method:?}: a bound 20× too small went unnoticed"
        );
    }
}
