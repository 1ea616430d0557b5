//! The curve check of [`KnownGeometry`] against dense sampling, with a mutant whose margins are
//! too small to show the oracle can see a broken bound.

use std::path::Path;
use std::sync::Arc;

use argus_checker::RobotModel;
use argus_checker::geometry::Shape;
use argus_checker::robot::LoadOptions;
use argus_planner::{Blend, MotionValidity, StateValidity};
use nalgebra::Isometry3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::super::sweep::{Line, Sweep, Variations};
use super::KnownGeometry;
use crate::blend_piece::BlendPiece;

/// A yawing column with two pitching capsules of 0.4 m.
const ARM: &str = r#"
<robot name="arm3">
  <link name="base"/>
  <link name="l0">
    <collision><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.03" length="0.5"/></geometry></collision>
  </link>
  <link name="l1">
    <collision><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/><geometry><capsule radius="0.03" length="0.4"/></geometry></collision>
  </link>
  <link name="l2">
    <collision><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/><geometry><capsule radius="0.03" length="0.4"/></geometry></collision>
  </link>
  <joint name="j0" type="revolute"><parent link="base"/><child link="l0"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" velocity="1" effort="1"/></joint>
  <joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" velocity="1" effort="1"/></joint>
</robot>
"#;

fn arm() -> Arc<RobotModel> {
    let robot = RobotModel::from_urdf_str(ARM, Path::new("."), &LoadOptions::default());
    Arc::new(robot.unwrap())
}

/// A blend whose margins are the true ones times a factor.
struct Scaled<'a>(BlendPiece<'a>, f64);

impl Sweep for Scaled<'_> {
    fn pose(&self, t: f64, q: &mut Vec<f64>) {
        Sweep::pose(&self.0, t, q);
    }

    fn total(&self, bounds: &[Vec<f64>], tv: &mut Variations, out: &mut Vec<f64>) {
        self.0.total(bounds, tv, out);
    }

    fn half_margins(
        &self,
        bounds: &[Vec<f64>],
        t: &[f64],
        interval: (f64, f64),
        tv: &mut Variations,
        out: &mut Vec<f64>,
    ) {
        self.0.half_margins(bounds, t, interval, tv, out);
        out.iter_mut().for_each(|m| *m *= self.1);
    }

    fn interval_travel(
        &self,
        bounds: &[Vec<f64>],
        largest: f64,
        interval: (f64, f64),
        tv: &mut Variations,
    ) -> f64 {
        self.0.interval_travel(bounds, largest, interval, tv)
    }
}

fn curve(blend: &Blend) -> BlendPiece<'_> {
    BlendPiece::new(blend, 0.0, 1.0).unwrap()
}

/// Whether `blend` keeps clear of everything at 4001 points (robot travel between two is
/// under a millimetre here).
fn sampled_free(k: &KnownGeometry, blend: &Blend) -> bool {
    let mut q = vec![0.0; blend.dof()];
    (0..=4000).all(|i| {
        blend.point(i as f64 / 4000.0, &mut q);
        k.is_valid(&q)
    })
}

/// Random corners of the arm near a ball: every blend the check certifies is free when
/// sampled densely (at the default step, at 5 cm, and kept 2 cm from a ball 2 cm smaller),
/// while margins 5× too small certify
/// some that are not; both verdicts occur.
#[test]
fn certified_blends_are_free_and_too_small_margins_are_caught() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let bare = KnownGeometry::new(arm()).unwrap();
    let (mut certified, mut refused, mut mutant_wrong) = (0, 0, 0);
    let robot = arm();
    let mut poses = Vec::new();
    for _ in 0..2000 {
        let mut p = || -> Vec<f64> { (0..3).map(|_| rng.random_range(-2.0..2.0)).collect() };
        let (a, w, b) = (p(), p(), p());
        let dist = |x: &[f64], y: &[f64]| -> f64 {
            x.iter()
                .zip(y)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let d = dist(&a, &w).min(dist(&w, &b)) * rng.random_range(0.2..1.0);
        let Some(blend) = Blend::corner(&a, &w, &b, d) else {
            continue;
        };
        // A ball grazing a random point of a capsule at a random place along the curve.
        let mut q = vec![0.0; 3];
        blend.point(rng.random_range(0.0..1.0), &mut q);
        robot.link_poses(&q, &mut poses);
        let on_link = poses[rng.random_range(2..4)]
            * nalgebra::Point3::new(rng.random_range(0.0..0.4), 0.0, 0.0);
        let dir = nalgebra::Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        )
        .normalize();
        let radius = rng.random_range(0.03..0.1);
        let c = on_link + dir * (radius + 0.03 + rng.random_range(-0.01..0.05));
        let ball = |r: f64| {
            vec![(
                "ball".to_string(),
                Shape::Sphere { radius: r },
                Isometry3::translation(c.x, c.y, c.z),
            )]
        };
        let k = bare
            .clone()
            .with_moving_obstacles(ball(radius), 0.0)
            .unwrap();
        let kept = bare
            .clone()
            .with_moving_obstacles(ball(radius - 0.02), 0.02)
            .unwrap();
        let coarse = k.clone().with_max_step(0.05).unwrap();
        let mut ends = vec![0.0; 3];
        blend.point(0.0, &mut ends);
        if !k.is_valid(&ends) {
            continue;
        }
        let truth = sampled_free(&k, &blend);
        if k.is_curve_valid(&blend, 0.0, 1.0) {
            certified += 1;
            assert!(truth, "certified blend {blend:?} collides");
        } else {
            refused += 1;
        }
        if kept.is_curve_valid(&blend, 0.0, 1.0) {
            assert!(
                truth,
                "blend {blend:?} certified 2 cm from a ball 2 cm smaller collides"
            );
        }
        if coarse.is_curve_valid(&blend, 0.0, 1.0) {
            assert!(truth, "certified blend {blend:?} collides (5 cm steps)");
        }
        if coarse.certify(&Scaled(curve(&blend), 0.2)) && !truth {
            mutant_wrong += 1;
        }
    }
    assert!(certified > 100 && refused > 100, "{certified} {refused}");
    // The levers bound the link speeds loosely on this arm: a bound 5× too small is seen
    // (11 times in 2000), one 2× too small is not, and neither is a check that bounds each
    // interval by its chord as if it were a segment (0 in 2000) — the reason it is unsound,
    // a joint turning inside an interval, is covered by the next test and by the curve's own
    // tests of its variation.
    assert!(
        mutant_wrong > 0,
        "the oracle cannot see a bound 5× too small"
    );
}

#[test]
fn a_turn_that_reaches_an_obstacle_is_refused_though_its_chord_is_free() {
    // j1 swings up from -0.6 to about 0.1 at u = 0.59 and back to -0.25 while j0 turns.
    let blend = Blend::corner(&[0.0, -0.6, 0.0], &[0.0, 0.6, 0.0], &[1.2, -0.6, 0.0], 1.2);
    let blend = blend.unwrap();
    let mut tip_at_turn = vec![0.0; 3];
    blend.point(0.5, &mut tip_at_turn);
    // A ball just below where the arm reaches at the turn, above the chord's reach.
    let robot = arm();
    let mut poses = Vec::new();
    robot.link_poses(&tip_at_turn, &mut poses);
    let tip = poses[3] * nalgebra::Point3::new(0.4, 0.0, 0.0);
    let ball = vec![(
        "ball".to_string(),
        Shape::Sphere { radius: 0.05 },
        Isometry3::translation(tip.x, tip.y, tip.z - 0.06),
    )];
    let k = KnownGeometry::new(robot)
        .unwrap()
        .with_moving_obstacles(ball, 0.0)
        .unwrap();
    assert!(!sampled_free(&k, &blend), "the turn reaches the ball");
    assert!(!k.is_curve_valid(&blend, 0.0, 1.0));
    assert!(
        k.is_motion_valid(blend.start(), blend.end()),
        "the chord misses it"
    );
    assert!(k.certify(&Line {
        a: blend.start(),
        b: blend.end()
    }));
    assert!(
        k.is_curve_valid(&blend, 0.0, 0.1),
        "the start of the curve is far from it"
    );
    assert!(!k.is_curve_valid(&blend, 0.4, 0.6));
    assert!(!k.is_curve_valid(&blend, 0.6, 0.4), "a reversed range");
}
