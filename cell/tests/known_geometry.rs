//! Known-geometry validity on a small arm: self-collision pair exclusions (adjacent, rigid,
//! always colliding, user), a table and a floor as static objects, conservative motions,
//! explanations, and determinism for a seed.

use std::f64::consts::FRAC_PI_2;
use std::path::Path;
use std::sync::{Arc, Mutex};

use argus_cell::CellError;
use argus_cell::known_geometry::{
    CollisionKind, ContactSampling, DisableReason, KnownGeometry, SelfCollision, StaticGeometry,
};
use argus_checker::RobotModel;
use argus_checker::geometry::{PlacedShape, Shape, TriMesh};
use argus_checker::robot::LoadOptions;
use argus_planner::{
    And, DiscreteMotion, FnValidity, JointSpace, MotionValidity, PlannerError, StateValidity,
};
use nalgebra::{Isometry3, Point3, Vector3};

/// A base box standing on z = 0; `link0` a vertical column (yaw `j0`); `link1` a short
/// horizontal capsule at the column's top (pitch `j1`, about y); `link2` a 0.5 m capsule
/// (pitch `j2`). Folding `j2` towards ±2.8 swings `link2` back into the column `link0`.
const ARM: &str = r#"
<robot name="arm3">
  <link name="base">
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
  </link>
  <link name="link0">
    <collision><origin xyz="0 0 0.3"/><geometry><cylinder radius="0.04" length="0.6"/></geometry></collision>
  </link>
  <link name="link1">
    <collision><origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/><geometry><capsule radius="0.04" length="0.2"/></geometry></collision>
  </link>
  <link name="link2">
    <collision><origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/><geometry><capsule radius="0.04" length="0.5"/></geometry></collision>
  </link>
  <joint name="j0" type="revolute">
    <parent link="base"/><child link="link0"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" velocity="1" effort="1"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="link0"/><child link="link1"/><origin xyz="0 0 0.6"/><axis xyz="0 1 0"/>
    <limit lower="-1.57" upper="1.57" velocity="1" effort="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="0.2 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="2.8" velocity="1" effort="1"/>
  </joint>
EXTRA
</robot>
"#;

/// A `shroud` sphere around joint `j1` on a joint mimicking `j0` (so it is not rigid with
/// `link0`, yet `link1` always starts inside it), and a `tool` with a `tip` fixed to `link2`.
const EXTRA: &str = r#"
  <link name="shroud">
    <collision><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <joint name="j_shroud" type="revolute">
    <parent link="link0"/><child link="shroud"/><origin xyz="0 0 0.6"/><axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" velocity="1" effort="1"/><mimic joint="j0"/>
  </joint>
  <link name="tool">
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/><child link="tool"/><origin xyz="0.5 0 0"/>
  </joint>
  <link name="tip">
    <collision><geometry><box size="0.02 0.02 0.02"/></geometry></collision>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="tool"/><child link="tip"/><origin xyz="0.03 0 0"/>
  </joint>
"#;

const STRAIGHT: [f64; 3] = [0.0, 0.0, 0.0];
const FOLDED: [f64; 3] = [0.0, 0.0, 2.5];
const REACH_DOWN: [f64; 3] = [0.0, 0.5, 0.5];

fn sampling() -> ContactSampling {
    ContactSampling {
        samples: argus_cell::known_geometry::DEFAULT_SAMPLES,
        seed: 11,
    }
}

fn load(extra: &str) -> RobotModel {
    let xml = ARM.replace("EXTRA", extra);
    match RobotModel::from_urdf_str(&xml, Path::new("."), &LoadOptions::default()) {
        Ok(r) => r,
        Err(e) => panic!("test URDF does not load: {e}"),
    }
}

fn names(robot: &RobotModel, (a, b): (usize, usize)) -> (String, String) {
    let n = |i: usize| robot.links()[i].name.clone();
    (n(a), n(b))
}

fn pair(robot: &RobotModel, a: &str, b: &str) -> (usize, usize) {
    let (a, b) = (robot.link_index(a).unwrap(), robot.link_index(b).unwrap());
    (a.min(b), a.max(b))
}

fn reason(sc: &SelfCollision, robot: &RobotModel, a: &str, b: &str) -> Option<DisableReason> {
    let (a, b) = pair(robot, a, b);
    sc.disabled_pairs()
        .iter()
        .find(|d| (d.a, d.b) == (a, b))
        .map(|d| d.reason)
}

fn strings(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
    pairs
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect()
}

/// The floor (top at z = 0.005, so the base sinks 5 mm into it) and a table in front of the
/// arm (x 0.3..0.7, top at z = 0.5).
fn cell() -> Vec<(String, Shape, Isometry3<f64>)> {
    vec![
        (
            "floor".into(),
            Shape::Box {
                size: Vector3::new(3.0, 3.0, 0.02),
            },
            Isometry3::translation(0.0, 0.0, -0.005),
        ),
        (
            "table".into(),
            Shape::Box {
                size: Vector3::new(0.4, 0.6, 0.5),
            },
            Isometry3::translation(0.5, 0.0, 0.25),
        ),
    ]
}

fn known(robot: RobotModel) -> KnownGeometry {
    KnownGeometry::new(Arc::new(robot))
        .and_then(|k| k.with_self_collision(&[], &sampling()))
        .and_then(|k| k.with_statics(cell(), &[], &sampling()))
        .unwrap()
}

#[test]
fn adjacent_pairs_excluded_and_folding_detected() {
    let robot = load("");
    let sc = SelfCollision::with_sampling(&robot, &[], &sampling()).unwrap();
    for (a, b) in [("base", "link0"), ("link0", "link1"), ("link1", "link2")] {
        assert_eq!(
            reason(&sc, &robot, a, b),
            Some(DisableReason::Adjacent),
            "{a}-{b}"
        );
    }
    let mut checked: Vec<_> = sc
        .checked_pairs()
        .iter()
        .map(|&p| names(&robot, p))
        .collect();
    checked.sort();
    let expected = strings(&[("base", "link1"), ("base", "link2"), ("link0", "link2")]);
    assert_eq!(checked, expected);
    assert!(sc.is_free(&robot, &STRAIGHT));
    assert!(!sc.is_free(&robot, &FOLDED));
    assert!(!sc.is_free(&robot, &[0.0, 0.0]), "wrong length is not free");
    let mut poses = Vec::new();
    robot.link_poses(&FOLDED, &mut poses);
    let hit = sc.colliding_pair(&poses).map(|p| names(&robot, p));
    assert_eq!(hit, Some(("link0".into(), "link2".into())));
    // The same through KnownGeometry, with names.
    let k = known(robot);
    assert!(k.is_valid(&STRAIGHT));
    assert!(!k.is_valid(&FOLDED));
    let why = k.explain(&FOLDED).unwrap();
    assert_eq!(
        why.kind,
        CollisionKind::SelfCollision {
            a: "link0".into(),
            b: "link2".into()
        }
    );
    assert!(why.to_string().contains("link2"));
    assert_eq!(k.explain(&STRAIGHT), None);
}

#[test]
fn always_colliding_rigid_and_adjacent_through_fixed_joints() {
    let robot = load(EXTRA);
    let sc = SelfCollision::with_sampling(&robot, &[], &sampling()).unwrap();
    let r = |a, b| reason(&sc, &robot, a, b);
    assert_eq!(r("shroud", "link1"), Some(DisableReason::AlwaysColliding));
    assert_eq!(r("shroud", "link0"), Some(DisableReason::Adjacent));
    assert_eq!(r("link2", "tool"), Some(DisableReason::Adjacent));
    assert_eq!(r("tool", "tip"), Some(DisableReason::Adjacent));
    assert_eq!(r("link2", "tip"), Some(DisableReason::Rigid));
    // link1 is adjacent to the rigid body {link2, tool, tip} as a whole.
    assert_eq!(r("link1", "tool"), Some(DisableReason::Adjacent));
    assert_eq!(r("link1", "tip"), Some(DisableReason::Adjacent));
    // Sometimes free, sometimes not: checked.
    assert!(
        sc.checked_pairs()
            .contains(&pair(&robot, "shroud", "link2"))
    );
    assert!(sc.checked_pairs().contains(&pair(&robot, "link0", "tool")));
    assert!(
        sc.is_free(&robot, &STRAIGHT),
        "the always-colliding pair is not checked"
    );
    assert_eq!(
        SelfCollision::with_sampling(
            &robot,
            &[],
            &ContactSampling {
                samples: 0,
                seed: 1
            }
        )
        .err(),
        Some(CellError::Planner(PlannerError::InvalidParameter {
            name: "samples",
            value: 0.0,
            reason: "at least one configuration is needed to call a pair always colliding",
        }))
    );
}

#[test]
fn user_disabled_pairs_are_honoured_and_unknown_names_rejected() {
    let robot = load("");
    let sc =
        SelfCollision::with_sampling(&robot, &strings(&[("link2", "link0")]), &sampling()).unwrap();
    assert_eq!(
        reason(&sc, &robot, "link0", "link2"),
        Some(DisableReason::User)
    );
    let d = sc
        .disabled_pairs()
        .iter()
        .find(|d| d.reason == DisableReason::User)
        .unwrap();
    assert_eq!((d.a_name.as_str(), d.b_name.as_str()), ("link0", "link2"));
    assert!(!sc.checked_pairs().contains(&pair(&robot, "link0", "link2")));
    assert!(sc.is_free(&robot, &FOLDED));
    let err = SelfCollision::new(&robot, &strings(&[("link0", "nope")])).err();
    assert_eq!(
        err,
        Some(CellError::UnknownLink {
            name: "nope".into()
        })
    );
}

#[test]
fn table_hit_reaching_down_free_above_and_base_on_floor_ignored() {
    let k = known(load(""));
    assert!(k.is_valid(&STRAIGHT));
    assert!(!k.is_valid(&REACH_DOWN));
    assert_eq!(
        k.explain(&REACH_DOWN).map(|c| c.kind),
        Some(CollisionKind::Static {
            link: "link2".into(),
            object: "table".into()
        })
    );
    // The base stands in the floor in every configuration: ignored automatically, reported.
    let statics = k.statics().unwrap();
    let ignored: Vec<_> = statics
        .ignored()
        .iter()
        .map(|c| (c.link_name.as_str(), c.object_name.as_str(), c.reason))
        .collect();
    assert_eq!(ignored, [("base", "floor", DisableReason::AlwaysColliding)]);
    // Standalone StaticGeometry gives indices.
    let robot = k.robot();
    let mut poses = Vec::new();
    robot.link_poses(&REACH_DOWN, &mut poses);
    let bodies = k.self_collision().unwrap().bodies();
    let hit = statics.colliding(&poses, bodies);
    assert_eq!(hit, Some((robot.link_index("link2").unwrap(), 1)));
    // Without the automatic exclusion, the base hits the floor everywhere.
    let raw = StaticGeometry::new(cell()).unwrap();
    robot.link_poses(&STRAIGHT, &mut poses);
    assert_eq!(raw.colliding(&poses, bodies), Some((0, 0)));
}

#[test]
fn user_ignored_contacts_and_unknown_names() {
    let robot = Arc::new(load(""));
    let with = |ignored: &[(&str, &str)]| {
        KnownGeometry::new(robot.clone())
            .and_then(|k| k.with_statics(cell(), &strings(ignored), &sampling()))
    };
    let k = with(&[("link2", "table")]).unwrap();
    assert!(k.is_valid(&REACH_DOWN));
    let reasons: Vec<_> = k
        .statics()
        .unwrap()
        .ignored()
        .iter()
        .map(|c| c.reason)
        .collect();
    assert!(reasons.contains(&DisableReason::User));
    assert_eq!(
        with(&[("link2", "fence")]).err(),
        Some(CellError::UnknownObject {
            name: "fence".into()
        })
    );
    assert_eq!(
        with(&[("arm", "table")]).err(),
        Some(CellError::UnknownLink { name: "arm".into() })
    );
    let mut twice = cell();
    twice.push(twice[1].clone());
    assert!(matches!(
        with_objects(&robot, twice),
        Err(CellError::InvalidGeometry { owner, .. }) if owner == "object 'table'"
    ));
}

fn with_objects(
    robot: &Arc<RobotModel>,
    objects: Vec<(String, Shape, Isometry3<f64>)>,
) -> Result<KnownGeometry, CellError> {
    KnownGeometry::new(robot.clone()).and_then(|k| k.with_statics(objects, &[], &sampling()))
}

#[test]
fn motion_through_the_table_is_invalid_even_with_free_end_points() {
    let k = known(load(""));
    // Yawing from one side to the other sweeps the lowered link2 through the table.
    let a = [FRAC_PI_2, 0.5, 0.5];
    let b = [-FRAC_PI_2, 0.5, 0.5];
    assert!(k.is_valid(&a) && k.is_valid(&b));
    assert!(!k.is_motion_valid(&a, &b));
    // Above the table the same yaw is free.
    assert!(k.is_motion_valid(&[FRAC_PI_2, 0.0, 0.0], &[-FRAC_PI_2, 0.0, 0.0]));
    // And: the other side's own motion check is used too.
    let space = JointSpace::uniform(3, -3.2, 3.2).unwrap();
    let everything =
        DiscreteMotion::new(space.clone(), FnValidity(|_: &[f64]| true), 0.01).unwrap();
    let both = And(&k, &everything);
    assert!(!both.is_motion_valid(&a, &b));
    assert!(both.is_motion_valid(&STRAIGHT, &[0.3, 0.0, 0.0]));
    let no_positive_yaw =
        DiscreteMotion::new(space, FnValidity(|q: &[f64]| q[0] < 0.2), 0.01).unwrap();
    let both = And(&k, &no_positive_yaw);
    assert!(both.is_valid(&STRAIGHT));
    assert!(!both.is_motion_valid(&STRAIGHT, &[0.3, 0.0, 0.0]));
    assert!(!And(&k, &no_positive_yaw).is_valid(&REACH_DOWN));
}

#[test]
fn motion_margins_scale_with_travel() {
    // A shelf 2 mm under link2 in the straight configuration (link2's bottom is at 0.66).
    let shelf = (
        "shelf".to_string(),
        Shape::Box {
            size: Vector3::new(0.4, 0.6, 0.1),
        },
        Isometry3::translation(0.5, 0.0, 0.658 - 0.05),
    );
    let robot = Arc::new(load(""));
    let k = with_objects(&robot, vec![shelf]).unwrap();
    assert!(k.is_valid(&STRAIGHT));
    // A motion that does not move is its configuration: free, 2 mm clearance is enough.
    assert!(k.is_motion_valid(&STRAIGHT, &STRAIGHT));
    // Lowering link2 onto the shelf: the motion is refused.
    let down = [0.0, 0.05, 0.0];
    assert!(!k.is_valid(&down));
    assert!(!k.is_motion_valid(&STRAIGHT, &down));
    assert!(k.clone().with_max_step(0.0).is_err());
}

#[test]
fn explain_reports_limits_and_malformed_configurations() {
    let k = known(load(""));
    assert_eq!(
        k.explain(&[0.0, 2.0, 0.0]).map(|c| c.kind),
        Some(CollisionKind::Limits {
            joint: "j1".into(),
            value: 2.0
        })
    );
    assert!(!k.is_valid(&[0.0, 2.0, 0.0]));
    assert!(matches!(
        k.explain(&[0.0]).map(|c| c.kind),
        Some(CollisionKind::Invalid { .. })
    ));
    assert!(!k.is_valid(&[0.0]));
    assert!(!k.is_motion_valid(&STRAIGHT, &[0.0, 2.0, 0.0]));
}

/// A configuration outside the limits is invalid, no error; one of the wrong length or not
/// finite is malformed input: the first is kept as the failure (shared by clones), which the
/// planners report as an error instead of a collision.
#[test]
fn malformed_configurations_are_failures_not_collisions() {
    let k = known(load(""));
    assert!(!k.is_valid(&[0.0, 2.0, 0.0]));
    assert!(!k.is_motion_valid(&STRAIGHT, &[0.0, 2.0, 0.0]));
    assert_eq!(k.failure(), None, "out of limits is a verdict");
    let copy = k.clone();
    assert!(!k.is_motion_valid(&STRAIGHT, &[0.0, f64::NAN, 0.0]));
    let first = copy.failure().expect("a NaN joint is malformed");
    assert!(first.to_string().contains("j1"), "{first}");
    assert!(!k.is_valid(&[0.0]));
    assert_eq!(k.failure(), Some(first), "the first error is kept");
    let fresh = known(load(""));
    assert!(!fresh.is_valid(&[0.0]));
    assert!(fresh.failure().is_some());
    assert!(
        argus_planner::check_failure(&fresh).is_err(),
        "planners see an error"
    );
}

#[test]
fn degenerate_mesh_hull_is_an_error_naming_the_link() {
    let mut robot = load("");
    let p = Point3::new(0.1, 0.0, 0.0);
    let flat = TriMesh {
        vertices: vec![p; 4],
        triangles: vec![[0, 1, 2]],
    };
    robot
        .attach(
            "link2",
            PlacedShape {
                shape: Shape::Mesh(Arc::new(flat)),
                origin: Isometry3::identity(),
            },
        )
        .unwrap();
    match SelfCollision::new(&robot, &[]) {
        Err(CellError::InvalidGeometry { owner, .. }) => assert_eq!(owner, "link 'link2'"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn same_seed_same_exclusions_and_checks_are_sync() {
    fn assert_sync<T: Sync + Send>() {}
    assert_sync::<KnownGeometry>();
    assert_sync::<SelfCollision>();
    assert_sync::<StaticGeometry>();
    let robot = load(EXTRA);
    let one = SelfCollision::with_sampling(&robot, &[], &sampling()).unwrap();
    let two = SelfCollision::with_sampling(&robot, &[], &sampling()).unwrap();
    assert_eq!(one.checked_pairs(), two.checked_pairs());
    assert_eq!(one.disabled_pairs(), two.disabled_pairs());
    let (k1, k2) = (known(robot.clone()), known(robot));
    assert_eq!(
        k1.statics().unwrap().ignored(),
        k2.statics().unwrap().ignored()
    );
    // Checks from several threads agree with the single-threaded answers.
    let configs = [STRAIGHT, FOLDED, REACH_DOWN, [1.0, -0.3, 1.2]];
    let expected: Vec<bool> = configs.iter().map(|q| k1.is_valid(q)).collect();
    let results = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                let got: Vec<bool> = configs.iter().map(|q| k1.is_valid(q)).collect();
                results.lock().unwrap().push(got);
            });
        }
    });
    for got in results.into_inner().unwrap() {
        assert_eq!(got, expected);
    }
}

#[test]
fn motions_reported_free_are_free_when_sampled_densely() {
    use rand::{RngExt, SeedableRng};
    let k = known(load(""));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    let (mut free, mut blocked) = (0, 0);
    for _ in 0..300 {
        let a: Vec<f64> = (0..3).map(|_| rng.random_range(-1.5..1.5)).collect();
        let b: Vec<f64> = a
            .iter()
            .map(|x| (x + rng.random_range(-1.0..1.0f64)).clamp(-3.0, 3.0))
            .collect();
        if !(k.is_valid(&a) && k.is_valid(&b)) {
            continue;
        }
        if !k.is_motion_valid(&a, &b) {
            blocked += 1;
            continue;
        }
        free += 1;
        for i in 0..=500 {
            let t = (i as f64 + 0.5) / 501.0;
            let q: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect();
            assert!(
                k.is_valid(&q),
                "free motion {a:?} -> {b:?} collides at t = {t}"
            );
        }
    }
    assert!(free > 20 && blocked > 5, "free {free}, blocked {blocked}");
}

/// Differential test of the motion memo: on random motions of the arm in the cell (some
/// through the table, some free), asked in random order with repeats, reversals and end
/// points one bit apart, the memoised answer always equals the unmemoised check's, and both
/// verdicts occur among the repeats (so a memo answering a neighbour's verdict would be seen).
#[test]
fn memoised_motion_verdicts_equal_the_plain_check() {
    for slots in [4096, 7, 1] {
        memo_round(known(load("")).with_memo_slots(slots), slots);
    }
    // A builder call changes the geometry: nothing memoised before may answer after.
    let (a, b) = ([FRAC_PI_2, 0.5, 0.5], [-FRAC_PI_2, 0.5, 0.5]);
    let open = KnownGeometry::new(Arc::new(load(""))).unwrap();
    let open = open.with_statics(vec![], &[], &sampling()).unwrap();
    assert!(open.is_motion_valid(&a, &b));
    let blocked = open.with_statics(cell(), &[], &sampling()).unwrap();
    assert!(!blocked.is_motion_valid(&a, &b));
}

/// One run of the memo differential test with `slots` slots (few slots: many evictions and
/// motions sharing a slot).
fn memo_round(k: KnownGeometry, slots: usize) {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
    let mut motions: Vec<([f64; 3], [f64; 3])> = Vec::new();
    for _ in 0..60 {
        let a = [
            rng.random_range(-2.0..2.0),
            rng.random_range(-0.2..0.9),
            rng.random_range(-1.0..1.5),
        ];
        let b = [
            rng.random_range(-2.0..2.0),
            rng.random_range(-0.2..0.9),
            rng.random_range(-1.0..1.5),
        ];
        motions.push((a, b));
        motions.push((b, a));
        // One bit away from a stored key: must not be answered from the table.
        let mut c = b;
        c[2] = f64::from_bits(c[2].to_bits() + 1);
        motions.push((a, c));
    }
    let (mut valid, mut invalid, mut repeats) = (0, 0, 0);
    for round in 0..3 {
        for _ in 0..motions.len() {
            let (a, b) = motions[rng.random_range(0..motions.len())];
            let plain = k.is_motion_valid_unmemoised(&a, &b);
            assert_eq!(
                k.is_motion_valid(&a, &b),
                plain,
                "{slots} slots, round {round}: {a:?} -> {b:?}"
            );
            repeats += usize::from(round > 0);
            if plain {
                valid += 1;
            } else {
                invalid += 1;
            }
        }
    }
    assert!(
        valid > 20 && invalid > 20 && repeats > 100,
        "{valid} {invalid}"
    );
}

/// Motions through the edge of a collision (with the arm itself or the table), with free end
/// points: each passes a random
/// colliding configuration `c` on the boundary of the colliding set (end points `c + αu`
/// and `c − βu`). Every motion reported free stays free when sampled densely, and many that
/// collide only between their end points are refused (the margins are what refuses them:
/// with the pair margins or the link margins zeroed this test fails).
#[test]
fn motions_past_a_collision_are_refused() {
    use rand::{RngExt, SeedableRng};
    let k = known(load(""));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let (mut free, mut caught) = (0, 0);
    let random = |rng: &mut rand_chacha::ChaCha8Rng| {
        [
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.5..1.5),
            rng.random_range(-2.8..2.8f64),
        ]
    };
    let lerp = |a: &[f64], b: &[f64], t: f64| -> Vec<f64> {
        a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect()
    };
    for _ in 0..20_000 {
        // c: a colliding configuration on the boundary of the self-collision set.
        let (q0, q1) = (random(&mut rng), random(&mut rng));
        if !k.is_valid(&q0) || k.is_valid(&q1) {
            continue;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            if k.is_valid(&lerp(&q0, &q1, mid)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let c = lerp(&q0, &q1, hi);
        let u: Vec<f64> = (0..3).map(|_| rng.random_range(-0.3..0.3)).collect();
        let (alpha, beta) = (rng.random_range(0.2..1.0), rng.random_range(0.2..1.0));
        let a: Vec<f64> = c.iter().zip(&u).map(|(c, u)| c + alpha * u).collect();
        let b: Vec<f64> = c.iter().zip(&u).map(|(c, u)| c - beta * u).collect();
        if !(k.is_valid(&a) && k.is_valid(&b)) {
            continue;
        }
        let collides = (0..=2000).any(|i| !k.is_valid(&lerp(&a, &b, i as f64 / 2000.0)));
        if k.is_motion_valid(&a, &b) {
            assert!(!collides, "free motion {a:?} -> {b:?} collides");
            free += 1;
        } else if collides {
            caught += 1;
        }
    }
    // Motions this close to a collision are refused: none is reported free here (with the
    // margins zeroed, some are, and collide).
    assert!(caught > 20, "free {free}, caught {caught}");
}

/// A prismatic slide mimicking a continuous wheel has unbounded travel, which makes the bound
/// of the joint above it infinite. A motion that leaves that joint still must not turn
/// `∞ · 0` into NaN and certify itself: sliding the box through a plate is refused.
#[test]
fn an_unbounded_mimic_travel_never_certifies_a_motion() {
    let urdf = r#"<robot name="slider">
      <link name="base"/><link name="wheel_link"/><link name="arm"/>
      <link name="slider"><collision><geometry><box size="0.05 0.05 0.05"/></geometry></collision></link>
      <joint name="wheel" type="continuous"><parent link="base"/><child link="wheel_link"/><axis xyz="0 0 1"/></joint>
      <joint name="swing" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
      <joint name="slide" type="prismatic"><parent link="arm"/><child link="slider"/><axis xyz="1 0 0"/>
        <limit lower="-10" upper="10" velocity="1" effort="1"/><mimic joint="wheel" multiplier="0.1"/></joint>
    </robot>"#;
    let robot =
        Arc::new(RobotModel::from_urdf_str(urdf, Path::new("."), &LoadOptions::default()).unwrap());
    let plate = vec![(
        "plate".to_string(),
        Shape::Box {
            size: Vector3::new(0.01, 1.0, 1.0),
        },
        Isometry3::translation(0.8, 0.0, 0.0),
    )];
    let k = with_objects(&robot, plate).unwrap();
    let (a, b) = ([0.0, 0.0], [10.0, 0.0]);
    assert!(k.is_valid(&a) && k.is_valid(&b));
    assert!(!k.is_valid(&[8.0, 0.0]), "the plate is in the way");
    assert!(!k.is_motion_valid(&a, &b));
    assert!(!k.is_motion_valid(&a, &[10.0, 1e-9]));
}

/// A link described by its visual geometry only, in a robot checked by its collision
/// geometry, would be missing from every known-geometry check: refused.
#[test]
fn a_link_without_collision_geometry_is_refused() {
    let urdf = r#"<robot name="half">
      <link name="base"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
      <link name="tool"><visual><geometry><sphere radius="0.05"/></geometry></visual></link>
      <joint name="j" type="revolute"><parent link="base"/><child link="tool"/><axis xyz="0 0 1"/>
        <origin xyz="0.3 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    </robot>"#;
    let robot = RobotModel::from_urdf_str(urdf, Path::new("."), &LoadOptions::default()).unwrap();
    match KnownGeometry::new(Arc::new(robot)) {
        Err(CellError::InvalidGeometry { reason, .. }) => {
            assert!(reason.contains("tool"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
}

/// A sphere obstacle named `ball` at `c` of radius `r`.
fn ball(c: [f64; 3], r: f64) -> Vec<(String, Shape, Isometry3<f64>)> {
    vec![(
        "ball".into(),
        Shape::Sphere { radius: r },
        Isometry3::translation(c[0], c[1], c[2]),
    )]
}

/// Oracle of the clearance of moving obstacles: a sphere of radius r kept `c` away is the
/// sphere of radius r + c touched (exactly: the Minkowski sum of a sphere and a ball). On
/// random spheres and configurations the verdicts agree (away from the boundary), and every
/// motion reported free keeps the inflated sphere free when sampled densely.
#[test]
fn moving_obstacles_keep_their_clearance() {
    use rand::{RngExt, SeedableRng};
    let robot = Arc::new(load(""));
    let bare = KnownGeometry::new(robot).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let (mut valid, mut invalid, mut free_motions) = (0, 0, 0);
    for _ in 0..400 {
        let c = [
            rng.random_range(-0.8..0.8),
            rng.random_range(-0.8..0.8),
            rng.random_range(0.0..1.2),
        ];
        let r = rng.random_range(0.02..0.2);
        let clearance = rng.random_range(0.0..0.3);
        let kept = bare
            .clone()
            .with_moving_obstacles(ball(c, r), clearance)
            .unwrap();
        assert_eq!(kept.clearance_m(), clearance);
        let inflated = |dr: f64| {
            bare.clone()
                .with_moving_obstacles(ball(c, r + clearance + dr), 0.0)
                .unwrap()
        };
        let (exact, smaller, larger) = (inflated(0.0), inflated(-1e-6), inflated(1e-6));
        let a: Vec<f64> = (0..3).map(|_| rng.random_range(-1.5..1.5)).collect();
        let verdict = kept.is_valid(&a);
        if smaller.is_valid(&a) == larger.is_valid(&a) {
            assert_eq!(
                verdict,
                exact.is_valid(&a),
                "{a:?} ball {c:?} r {r} c {clearance}"
            );
        }
        if verdict {
            valid += 1;
        } else {
            invalid += 1;
        }
        let b: Vec<f64> = a
            .iter()
            .map(|x| (x + rng.random_range(-0.8..0.8f64)).clamp(-2.7, 2.7))
            .collect();
        if kept.is_motion_valid(&a, &b) {
            free_motions += 1;
            for i in 0..=300 {
                let t = i as f64 / 300.0;
                let q: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect();
                assert!(
                    exact.is_valid(&q),
                    "free motion {a:?} -> {b:?} comes within {clearance} of the ball at t = {t}"
                );
            }
        }
    }
    assert!(
        valid > 50 && invalid > 50 && free_motions > 30,
        "{valid} {invalid} {free_motions}"
    );
    // A clearance that is negative or not finite is refused.
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        assert!(
            bare.clone()
                .with_moving_obstacles(ball([0.0; 3], 0.1), bad)
                .is_err()
        );
    }
}

/// An arm whose `link1` has two parts: a hub sphere on the pitch axis, 15 mm above a plate,
/// and a capsule reaching out to 0.54 m. Each part is held only to its own travel bound, the
/// hub's far smaller than the capsule's.
const TWO_PART_ARM: &str = r#"
<robot name="two_parts">
  <link name="base">
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
  </link>
  <link name="link0">
    <collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.03" length="0.3"/></geometry></collision>
  </link>
  <link name="link1">
    <collision><geometry><sphere radius="0.06"/></geometry></collision>
    <collision><origin xyz="0.3 0 0" rpy="0 1.5707963267948966 0"/><geometry><capsule radius="0.04" length="0.4"/></geometry></collision>
  </link>
  <joint name="j0" type="revolute">
    <parent link="base"/><child link="link0"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" velocity="1" effort="1"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="link0"/><child link="link1"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" velocity="1" effort="1"/>
  </joint>
</robot>
"#;

/// A plate under the hub (the hub's bottom is at z = 0.54) and a thin bar across the path
/// of the capsule pitching down at yaw 0: it meets the bar at pitch 0.33 ± 0.1 rad.
fn plate_and_bar() -> Vec<(String, Shape, Isometry3<f64>)> {
    let pitch: f64 = 0.33;
    vec![
        (
            "plate".into(),
            Shape::Box {
                size: Vector3::new(0.06, 0.06, 0.02),
            },
            Isometry3::translation(0.0, 0.0, 0.515),
        ),
        (
            "bar".into(),
            Shape::Box {
                size: Vector3::new(0.005, 0.4, 0.005),
            },
            Isometry3::translation(0.45 * pitch.cos(), 0.0, 0.6 - 0.45 * pitch.sin()),
        ),
    ]
}

/// Each part is held to its own bound: the swing through the bar alone (no plate to stop the
/// hub) is refused only when the capsule gets the capsule's margin, not the hub's.
#[test]
fn each_part_is_held_to_its_own_margin() {
    let robot = RobotModel::from_urdf_str(TWO_PART_ARM, Path::new("."), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("test URDF does not load: {e}"));
    let bar_only = plate_and_bar().split_off(1);
    let k = with_objects(&Arc::new(robot), bar_only).unwrap();
    let (a, b) = ([0.0, -0.2], [0.0, 0.6]);
    assert!(k.is_valid(&a) && k.is_valid(&b) && !k.is_valid(&[0.0, 0.33]));
    assert!(
        !k.is_motion_valid(&a, &b),
        "a swing through the bar is certified"
    );
    // Beside the bar (yaw 1 rad) the same swing is free.
    assert!(k.is_motion_valid(&[1.0, -0.2], &[1.0, 0.6]));
}

#[test]
fn motions_of_a_link_with_parts_reported_free_are_free_when_sampled_densely() {
    use rand::{RngExt, SeedableRng};
    let robot = RobotModel::from_urdf_str(TWO_PART_ARM, Path::new("."), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("test URDF does not load: {e}"));
    let k = with_objects(&Arc::new(robot), plate_and_bar()).unwrap();
    let dense_hit = |a: &[f64], b: &[f64]| {
        (0..=2000).any(|i| {
            let t = (i as f64 + 0.5) / 2001.0;
            let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
            !k.is_valid(&q)
        })
    };
    // Pitching from -0.2 to 0.6 at yaw 0 sweeps the capsule through the bar between the
    // first intervals' midpoints (pitch -0.07, 0.2, 0.47): only margins as large as the
    // capsule's travel find it. Margins too small (or the hub's) let it through.
    let (a, b) = ([0.0, -0.2], [0.0, 0.6]);
    assert!(k.is_valid(&a) && k.is_valid(&b) && dense_hit(&a, &b));
    assert!(
        !k.is_motion_valid(&a, &b),
        "a swing through the bar is certified"
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(22);
    let (mut free, mut blocked) = (0, 0);
    for n in 0..400 {
        let (a, b): (Vec<f64>, Vec<f64>) = if n % 2 == 0 {
            let a = vec![rng.random_range(-3.0..3.0), rng.random_range(-1.2..1.2)];
            let b = vec![
                (a[0] + rng.random_range(-2.0..2.0f64)).clamp(-3.1, 3.1),
                (a[1] + rng.random_range(-1.0..1.0f64)).clamp(-1.2, 1.2),
            ];
            (a, b)
        } else {
            // Pitch swings past the bar near yaw 0: some through it, some beside it.
            let yaw = rng.random_range(-0.6..0.6);
            (
                vec![yaw, rng.random_range(-0.6..0.1)],
                vec![
                    yaw + rng.random_range(-0.3..0.3),
                    rng.random_range(0.5..1.0),
                ],
            )
        };
        if !(k.is_valid(&a) && k.is_valid(&b)) {
            continue;
        }
        if !k.is_motion_valid(&a, &b) {
            blocked += 1;
            continue;
        }
        free += 1;
        assert!(!dense_hit(&a, &b), "free motion {a:?} -> {b:?} collides");
    }
    assert!(free > 50 && blocked > 30, "free {free}, blocked {blocked}");
}
