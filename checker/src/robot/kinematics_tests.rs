//! Tests of forward kinematics and motion bounds.

use nalgebra::{Isometry3, Point3, Rotation3, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};

use crate::geometry::ConvexPiece;
use crate::robot::fixtures::{TWO_LINK_ARM, load_str};
use crate::robot::{GeometrySource, JointKind, JointLimits, LoadOptions, RobotModel};

/// Asserts that no point of `verts` moves more than `allowed` from pose `pa` to pose `pb`
/// (`what` names them in the message); the largest ratio of a move to `allowed` (0 when
/// nothing is allowed).
fn moved_within(
    pa: &Isometry3<f64>,
    pb: &Isometry3<f64>,
    verts: &[Point3<f64>],
    allowed: f64,
    what: &str,
) -> f64 {
    let mut worst: f64 = 0.0;
    for v in verts {
        let moved = (pb * v - pa * v).norm();
        assert!(moved <= allowed + 1e-9, "{what}: {moved} > {allowed}");
        if allowed > 0.0 {
            worst = worst.max(moved / allowed);
        }
    }
    worst
}

/// A configuration drawn uniformly within `limits`.
fn random_within(limits: &[JointLimits], rng: &mut impl RngExt) -> Vec<f64> {
    limits
        .iter()
        .map(|l| rng.random_range(l.lower..l.upper))
        .collect()
}

/// `q` moved by up to `step` per joint, clamped to `limits`.
fn step_within(q: &[f64], limits: &[JointLimits], step: f64, rng: &mut impl RngExt) -> Vec<f64> {
    q.iter()
        .zip(limits)
        .map(|(v, l)| (v + rng.random_range(-step..step)).clamp(l.lower, l.upper))
        .collect()
}

fn close(a: &Isometry3<f64>, b: &Isometry3<f64>) -> bool {
    (a.translation.vector - b.translation.vector).norm() < 1e-12
        && a.rotation.angle_to(&b.rotation) < 1e-9
}

fn poses(robot: &RobotModel, q: &[f64]) -> Vec<Isometry3<f64>> {
    let mut out = Vec::new();
    robot.link_poses(q, &mut out);
    out
}

#[test]
fn two_link_arm_matches_hand_computed_poses() {
    let robot = load_str(TWO_LINK_ARM, &LoadOptions::default());
    assert_eq!(robot.name(), "arm2");
    assert_eq!(robot.joint_names(), ["shoulder", "elbow"]);
    assert_eq!(robot.links()[0].name, "base");
    let (a, b) = (0.7, -1.2);
    let p = poses(&robot, &[a, b]);
    let rz = |t: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), t);
    let l1 = Isometry3::from_parts(Vector3::new(0.0, 0.0, 0.1).into(), rz(a));
    let l2 = Isometry3::from_parts(Vector3::new(a.cos(), a.sin(), 0.1).into(), rz(a + b));
    let c = a + b;
    let tool = Isometry3::from_parts(
        Vector3::new(a.cos() + 0.5 * c.cos(), a.sin() + 0.5 * c.sin(), 0.1).into(),
        rz(c),
    );
    let idx = |n: &str| robot.link_index(n).unwrap();
    assert!(close(&p[idx("base")], &Isometry3::identity()));
    assert!(close(&p[idx("link1")], &l1));
    assert!(close(&p[idx("link2")], &l2));
    assert!(close(&p[idx("tool")], &tool));
    // The elbow axis "0 0 2" is normalized.
    assert!((robot.joints()[1].axis.norm() - 1.0).abs() < 1e-15);
}

#[test]
fn base_pose_is_applied() {
    let base = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.0, 0.0, 0.5));
    let opts = LoadOptions {
        base,
        ..Default::default()
    };
    let robot = load_str(TWO_LINK_ARM, &opts);
    assert_eq!(*robot.base(), base);
    let plain = load_str(TWO_LINK_ARM, &LoadOptions::default());
    let q = [0.3, 0.4];
    for (a, b) in poses(&robot, &q).iter().zip(poses(&plain, &q)) {
        assert!(close(a, &(base * b)));
    }
}

#[test]
fn rpy_is_fixed_axis_roll_pitch_yaw() {
    let (r, p, y) = (0.3, -0.4, 1.1);
    let xml = format!(
        r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="fixed"><parent link="a"/><child link="b"/>
        <origin xyz="1 2 3" rpy="{r} {p} {y}"/></joint></robot>"#
    );
    let robot = load_str(&xml, &LoadOptions::default());
    let expected = Rotation3::from_axis_angle(&Vector3::z_axis(), y)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), p)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), r);
    let got = poses(&robot, &[])[1];
    assert!((got.rotation.to_rotation_matrix().matrix() - expected.matrix()).norm() < 1e-12);
    assert_eq!(got.translation.vector, Vector3::new(1.0, 2.0, 3.0));
    assert_eq!(robot.dof(), 0);
}

const PRISMATIC_ARM: &str = r#"
<robot name="slide">
  <link name="base"/><link name="carriage"/><link name="arm"/><link name="finger"/>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="carriage"/>
    <origin xyz="0 0 1" rpy="0 0 1.5707963267948966"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.8" velocity="1" effort="1"/>
  </joint>
  <joint name="turn" type="continuous">
    <parent link="carriage"/><child link="arm"/><origin xyz="0.2 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="finger_joint" type="prismatic">
    <parent link="arm"/><child link="finger"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.1" velocity="1" effort="1"/>
    <mimic joint="slide" multiplier="0.1" offset="0.02"/>
  </joint>
</robot>"#;

#[test]
fn prismatic_continuous_and_mimic_joints() {
    let robot = load_str(PRISMATIC_ARM, &LoadOptions::default());
    assert_eq!(robot.joint_names(), ["slide", "turn"]);
    assert_eq!(robot.joints()[1].kind, JointKind::Continuous);
    assert_eq!(robot.joints()[1].limits.lower, f64::NEG_INFINITY);
    let m = robot.joints()[2].mimic.unwrap();
    assert_eq!((m.joint, m.multiplier, m.offset), (0, 0.1, 0.02));
    let (s, t) = (0.4, 0.5);
    let p = poses(&robot, &[s, t]);
    // The slide axis is the base's y axis (yaw 90°); the carriage sits at (0, s, 1).
    assert!((p[1].translation.vector - Vector3::new(0.0, s, 1.0)).norm() < 1e-12);
    // Arm: 0.2 further along base y, rotated by 90° + t about z.
    assert!((p[2].translation.vector - Vector3::new(0.0, s + 0.2, 1.0)).norm() < 1e-12);
    // Finger: 0.3 + (0.1 s + 0.02) along the arm's x.
    let reach = 0.3 + 0.1 * s + 0.02;
    let dir = Vector3::new(
        (std::f64::consts::FRAC_PI_2 + t).cos(),
        (std::f64::consts::FRAC_PI_2 + t).sin(),
        0.0,
    );
    let expected = Vector3::new(0.0, s + 0.2, 1.0) + reach * dir;
    assert!((p[3].translation.vector - expected).norm() < 1e-12);
}

#[test]
fn mimic_follows_a_held_driver() {
    // Only `turn` is configured: `slide` is held at 0 (inside [-0.5, 0.8]), the finger
    // follows the held value: 0.1 * 0 + 0.02.
    let opts = LoadOptions {
        joints: Some(vec!["turn".into()]),
        ..Default::default()
    };
    let robot = load_str(PRISMATIC_ARM, &opts);
    assert_eq!(robot.dof(), 1);
    let p = poses(&robot, &[0.0]);
    let expected = Vector3::new(0.0, 0.2 + 0.32, 1.0);
    assert!((p[3].translation.vector - expected).norm() < 1e-12);
}

#[test]
fn link_poses_does_not_reallocate() {
    let robot = load_str(TWO_LINK_ARM, &LoadOptions::default());
    let mut out = Vec::new();
    robot.link_poses(&[0.1, 0.2], &mut out);
    let (cap, ptr) = (out.capacity(), out.as_ptr());
    for k in 0..10 {
        robot.link_poses(&[0.1 * k as f64, -0.2], &mut out);
        assert_eq!((out.capacity(), out.as_ptr()), (cap, ptr));
    }
    assert_eq!(out.len(), robot.links().len());
}

/// Three movable joints (revolute, prismatic, revolute) plus a mimic and a fixed joint, with
/// cylinders, spheres, capsules and boxes placed off the link origins.
const ARM3: &str = r#"
<robot name="arm3">
  <link name="base"><collision><geometry><box size="0.3 0.3 0.1"/></geometry></collision></link>
  <link name="l1">
    <visual><origin xyz="0 0 0.3"/><geometry><cylinder radius="0.05" length="0.6"/></geometry></visual>
    <collision><origin xyz="0.1 0 0.3" rpy="0.2 0.3 0"/><geometry><capsule radius="0.04" length="0.5"/></geometry></collision>
  </link>
  <link name="l2">
    <visual><origin xyz="0.2 0 0" rpy="0 1.57 0"/><geometry><cylinder radius="0.04" length="0.4"/></geometry></visual>
    <collision><geometry><box size="0.4 0.1 0.1"/></geometry></collision>
  </link>
  <link name="l3">
    <visual><origin xyz="0.15 0.05 0"/><geometry><sphere radius="0.06"/></geometry></visual>
    <collision><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.05 0.05"/></geometry></collision>
  </link>
  <link name="jaw">
    <visual><origin xyz="0 0.03 0"/><geometry><box size="0.05 0.02 0.08"/></geometry></visual>
  </link>
  <link name="tip"><visual><geometry><sphere radius="0.02"/></geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.6" rpy="0 0 0.3"/><axis xyz="1 0 0.5"/><limit lower="-0.2" upper="0.4" velocity="1" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 1"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <joint name="jaw_joint" type="revolute"><parent link="l3"/><child link="jaw"/>
    <origin xyz="0.2 0 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>
    <mimic joint="j1" multiplier="-0.5" offset="0.1"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="jaw"/><child link="tip"/><origin xyz="0 0 0.1"/></joint>
</robot>"#;

#[test]
fn motion_bounds_cover_every_piece_vertex() {
    let mut robot = load_str(ARM3, &LoadOptions::default());
    let tool = crate::geometry::PlacedShape {
        shape: crate::geometry::Shape::Cylinder {
            radius: 0.03,
            length: 0.2,
        },
        origin: Isometry3::translation(0.0, 0.0, 0.12),
    };
    robot.attach("tip", tool).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for source in [GeometrySource::Visual, GeometrySource::Collision] {
        let r = robot.motion_bounds(source);
        assert_eq!(r.len(), 3);
        assert_eq!(
            r[1], 1.0,
            "a lone prismatic joint moves points at unit speed"
        );
        let pieces: Vec<(usize, Vec<Point3<f64>>)> = robot
            .shapes(source)
            .into_iter()
            .map(|(l, s)| {
                let v = ConvexPiece::from_placed(s).unwrap();
                (l, v.into_iter().flat_map(|p| p.vertices).collect())
            })
            .collect();
        let limits: Vec<_> = (0..3).map(|k| robot.active_joint(k).limits).collect();
        let (mut pa, mut pb) = (Vec::new(), Vec::new());
        let mut worst: f64 = 0.0;
        let what = format!("{source:?}");
        for _ in 0..300 {
            let q = random_within(&limits, &mut rng);
            let step = if rng.random_bool(0.5) { 0.01 } else { 0.3 };
            let q2 = step_within(&q, &limits, step, &mut rng);
            robot.validate_config(&q2).unwrap();
            robot.link_poses(&q, &mut pa);
            robot.link_poses(&q2, &mut pb);
            let allowed: f64 = (0..3).map(|k| (q2[k] - q[k]).abs() * r[k]).sum();
            for (l, verts) in &pieces {
                worst = worst.max(moved_within(&pa[*l], &pb[*l], verts, allowed, &what));
            }
        }
        // The bound is not vacuous.
        assert!(worst > 0.2, "bound suspiciously loose: {worst}");
    }
}

/// Per link and per pair of links, the bounds hold vertex by vertex on random steps, are no
/// looser than the robot-wide bound, ignore the joints above a pair's common ancestor, and
/// are not vacuous.
#[test]
fn link_and_pair_motion_bounds_hold_on_random_steps() {
    let robot = load_str(ARM3, &LoadOptions::default());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let source = GeometrySource::Visual;
    let whole = robot.motion_bounds(source);
    let per_link = robot.link_motion_bounds(source);
    assert_eq!(per_link.len(), robot.links().len());
    for r in &per_link {
        assert!(r.iter().zip(&whole).all(|(l, w)| l <= w));
    }
    let idx = |name: &str| robot.links().iter().position(|l| l.name == name).unwrap();
    let (l2, l3, jaw) = (idx("l2"), idx("l3"), idx("jaw"));
    // l2 and l3 meet at l2: only j3 (index 2) moves one relative to the other.
    let r23 = robot.pair_motion_bounds(l2, l3, source);
    assert_eq!((r23[0], r23[1]), (0.0, 0.0));
    assert!(r23[2] > 0.0);
    // The jaw follows j1 through its mimic: j1 counts for (l3, jaw).
    assert!(robot.pair_motion_bounds(l3, jaw, source)[0] > 0.0);
    let verts: Vec<Vec<Point3<f64>>> = (0..robot.links().len())
        .map(|l| {
            robot
                .shapes(source)
                .into_iter()
                .filter(|(owner, _)| *owner == l)
                .flat_map(|(_, s)| ConvexPiece::from_placed(s).unwrap())
                .flat_map(|p| p.vertices)
                .collect()
        })
        .collect();
    let with_geometry: Vec<usize> = (0..verts.len()).filter(|&l| !verts[l].is_empty()).collect();
    let limits: Vec<_> = (0..3).map(|k| robot.active_joint(k).limits).collect();
    let (mut pa, mut pb) = (Vec::new(), Vec::new());
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let q = random_within(&limits, &mut rng);
        let q2 = step_within(&q, &limits, 0.3, &mut rng);
        robot.link_poses(&q, &mut pa);
        robot.link_poses(&q2, &mut pb);
        let allowed = |r: &[f64]| (0..3).map(|k| (q2[k] - q[k]).abs() * r[k]).sum::<f64>();
        for &l in &with_geometry {
            let a = allowed(&per_link[l]);
            for v in &verts[l] {
                assert!((pb[l] * v - pa[l] * v).norm() <= a + 1e-9);
            }
        }
        for (i, &a) in with_geometry.iter().enumerate() {
            for &b in &with_geometry[i + 1..] {
                let r = robot.pair_motion_bounds(a, b, source);
                let limit = allowed(&r);
                for va in &verts[a] {
                    for vb in &verts[b] {
                        let before = (pa[a] * va - pa[b] * vb).norm();
                        let after = (pb[a] * va - pb[b] * vb).norm();
                        let change = (after - before).abs();
                        assert!(change <= limit + 1e-9, "{a}-{b}: {change} > {limit}");
                        if limit > 0.0 {
                            worst = worst.max(change / limit);
                        }
                    }
                }
            }
        }
    }
    assert!(worst > 0.2, "pair bounds suspiciously loose: {worst}");
}

/// Shape bounds hold for every vertex of their own shape on random steps, a link's bound is
/// the largest of its shapes', and a shape on a joint's axis gets a far smaller lever than
/// one at the end of the link.
#[test]
fn shape_motion_bounds_hold_per_shape_and_are_tighter_near_the_axis() {
    const TWO_SHAPES: &str = r#"<robot name="two_shapes">
  <link name="base"/>
  <link name="l1">
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><origin xyz="0.5 0 0" rpy="0.3 0 0.2"/><geometry><box size="0.1 0.1 0.2"/></geometry></collision>
  </link>
  <link name="l2">
    <collision><origin xyz="0.2 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.03" length="0.4"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
</robot>"#;
    let robot = load_str(TWO_SHAPES, &LoadOptions::default());
    let source = GeometrySource::Collision;
    let per_shape = robot.shape_motion_bounds(source);
    let per_link = robot.link_motion_bounds(source);
    assert_eq!(per_shape.len(), robot.links().len());
    for (shapes, link) in per_shape.iter().zip(&per_link) {
        for k in 0..robot.dof() {
            let most = shapes.iter().map(|s| s[k]).fold(0.0, f64::max);
            assert_eq!(most, link[k]);
        }
    }
    // One shape at a time gives the same bounds, in `shapes` order.
    let mut index = vec![0usize; robot.links().len()];
    for (link, shape) in robot.shapes(source) {
        assert_eq!(
            robot.shape_motion_bound(link, shape),
            per_shape[link][index[link]]
        );
        index[link] += 1;
    }
    let l1 = robot.links().iter().position(|l| l.name == "l1").unwrap();
    assert_eq!(per_shape[l1].len(), 2);
    assert!(
        per_shape[l1][0][0] < 0.2 * per_shape[l1][1][0],
        "{:?}",
        per_shape[l1]
    );
    // Every vertex of each shape moves no more than its own bound allows.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    let limits: Vec<_> = (0..robot.dof())
        .map(|k| robot.active_joint(k).limits)
        .collect();
    let (mut pa, mut pb) = (Vec::new(), Vec::new());
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        let q = random_within(&limits, &mut rng);
        let q2 = step_within(&q, &limits, 0.5, &mut rng);
        robot.link_poses(&q, &mut pa);
        robot.link_poses(&q2, &mut pb);
        let mut index = vec![0usize; robot.links().len()];
        for (link, shape) in robot.shapes(source) {
            let r = &per_shape[link][index[link]];
            index[link] += 1;
            let allowed: f64 = (0..robot.dof()).map(|k| (q2[k] - q[k]).abs() * r[k]).sum();
            for piece in ConvexPiece::from_placed(shape).unwrap() {
                let what = format!("link {link}");
                let ratio = moved_within(&pa[link], &pb[link], &piece.vertices, allowed, &what);
                worst = worst.max(ratio);
            }
        }
    }
    assert!(worst > 0.3, "shape bounds suspiciously loose: {worst}");
}

/// A joint driven with multiplier 0 above a prismatic slide of unbounded travel: its lever
/// would be 0 · ∞ = NaN, which a maximum would drop to 0. It never moves, so it adds
/// nothing, and the slide's own travel per unit of the wheel stays in every bound.
#[test]
fn a_joint_driven_by_zero_adds_nothing_and_no_bound_drops_to_zero() {
    let urdf = r#"<robot name="zero_mimic">
      <link name="base"/><link name="wheel_link"/><link name="arm"/>
      <link name="slider"><collision><geometry><box size="0.05 0.05 0.05"/></geometry></collision></link>
      <joint name="wheel" type="continuous"><parent link="base"/><child link="wheel_link"/><axis xyz="0 0 1"/></joint>
      <joint name="hinge" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="wheel" multiplier="0"/></joint>
      <joint name="slide" type="prismatic"><parent link="arm"/><child link="slider"/><axis xyz="1 0 0"/>
        <origin xyz="0.2 0 0"/><limit lower="-10" upper="10" velocity="1" effort="1"/>
        <mimic joint="wheel" multiplier="0.1"/></joint>
    </robot>"#;
    let robot = load_str(urdf, &LoadOptions::default());
    let source = GeometrySource::Collision;
    let slider = robot
        .links()
        .iter()
        .position(|l| l.name == "slider")
        .unwrap();
    let levers = robot.link_levers(slider);
    assert!(
        levers.iter().all(|(a, b)| !a.is_nan() && !b.is_nan()),
        "{levers:?}"
    );
    let whole = robot.motion_bounds(source);
    assert_eq!(whole.len(), 1);
    assert!(whole[0] >= 0.1 - 1e-12, "{whole:?}");
    assert!(robot.link_motion_bounds(source)[slider][0] >= 0.1 - 1e-12);
    assert!(robot.shape_motion_bounds(source)[slider][0][0] >= 0.1 - 1e-12);
    // The maximum that folds bounds keeps a NaN as an infinite bound.
    assert_eq!(super::larger_bound(0.3, f64::NAN), f64::INFINITY);
    assert_eq!(super::larger_bound(f64::NAN, 0.3), f64::INFINITY);
    assert_eq!(super::larger_bound(0.3, 0.5), 0.5);
}
