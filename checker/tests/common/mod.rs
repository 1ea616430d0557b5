//! Shared fixtures for the checker's integration tests: a planar mobile robot in the ground
//! plane (as in the paper's Figures 3–5), camera rigs, and foreground masks built with the
//! checker's own silhouette code.
#![allow(dead_code)]

use std::path::Path;

use argus_checker::camera::{Camera, Intrinsics};
use argus_checker::geometry::{ConvexPiece, PlacedShape, Shape, WorkspaceBox};
use argus_checker::mask::Mask;
use argus_checker::robot::LoadOptions;
use argus_checker::silhouette::{LinkPiece, RobotGeometry};
use argus_checker::{Checker, CheckerConfig, RobotModel};
use nalgebra::{Isometry3, Point3, Vector3};

/// A mobile robot moving in the ground plane: x, y and yaw, with a tall box body (the scenario
/// library's `planar.urdf`, so the checker's tests and the scenarios share one description).
pub const PLANAR_URDF: &str = include_str!("../../../scenarios/library/robots/planar.urdf");

pub fn planar_robot() -> RobotModel {
    RobotModel::from_urdf_str(PLANAR_URDF, Path::new("."), &LoadOptions::default())
        .expect("planar URDF loads")
}

pub fn workspace() -> WorkspaceBox {
    WorkspaceBox::new(
        Point3::new(-1.5, -1.5, 0.0),
        Point3::new(1.5, 1.5, 1.2),
        0.02,
    )
    .unwrap()
}

/// A camera at `position` looking at `target`, `w` x `h`, focal length `f`.
pub fn camera(name: &str, position: [f64; 3], target: [f64; 3], w: u32, h: u32, f: f64) -> Camera {
    let pose = Camera::pose_look_at(position, target, [0.0, 0.0, 1.0]).unwrap();
    Camera::new(name, Intrinsics::centred(f, w, h), None, pose).unwrap()
}

/// Two cameras 90° apart, as in the paper's top views: Camera 0 on −x, Camera 1 on −y.
pub fn two_cameras() -> Vec<Camera> {
    vec![
        camera("cam0", [-4.0, 0.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
        camera("cam1", [0.0, -4.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
    ]
}

pub fn planar_checker(cameras: Vec<Camera>, config: CheckerConfig) -> Checker {
    Checker::new(planar_robot(), cameras, workspace(), config)
        .expect("checker")
        .0
}

/// An obstacle: a shape at a world pose.
#[derive(Clone, Debug)]
pub struct Obstacle {
    pub shape: Shape,
    pub pose: Isometry3<f64>,
}

pub fn cube_at(x: f64, y: f64, size: f64) -> Obstacle {
    Obstacle {
        shape: Shape::Box {
            size: Vector3::repeat(size),
        },
        pose: Isometry3::translation(x, y, size / 2.0 + 0.001),
    }
}

/// Silhouette of world-fixed obstacles in `cam` (pixel squares touching, no dilation).
pub fn obstacle_mask(cam: &Camera, obstacles: &[Obstacle]) -> Mask {
    let g = obstacle_geometry(obstacles);
    let mut s = g.scratch();
    g.mask(cam, &[Isometry3::identity()], 0.5, &mut s).0
}

/// World-fixed obstacles as one geometry (all pieces on "link" 0, posed by the identity).
pub fn obstacle_geometry(obstacles: &[Obstacle]) -> RobotGeometry {
    let pieces: Vec<LinkPiece> = obstacles
        .iter()
        .flat_map(|o| {
            ConvexPiece::from_placed(&PlacedShape {
                shape: o.shape.clone(),
                origin: o.pose,
            })
            .unwrap()
            .into_iter()
            .map(|piece| LinkPiece { link: 0, piece })
        })
        .collect();
    RobotGeometry::from_pieces(pieces)
}

/// Foreground of every camera: the robot at `current` (undilated) and the obstacles.
pub fn foreground(checker: &Checker, current: &[f64], obstacles: &[Obstacle]) -> Vec<Mask> {
    let mut poses = Vec::new();
    checker.robot().link_poses(current, &mut poses);
    checker
        .cameras()
        .iter()
        .map(|cam| {
            let mut s = checker.geometry().scratch();
            let (mut m, _) = checker.geometry().mask(cam, &poses, 0.5, &mut s);
            m.or_assign(&obstacle_mask(cam, obstacles));
            m
        })
        .collect()
}

/// Pixel of a world point in a camera.
pub fn pixel(cam: &Camera, p: [f64; 3]) -> (u32, u32) {
    let q = cam.project(&Point3::new(p[0], p[1], p[2])).unwrap();
    (q.x.round() as u32, q.y.round() as u32)
}

/// A random scene: cameras around the cell, obstacles inside the box, a current configuration.
pub struct RandomScene {
    pub checker: Checker,
    pub current: Vec<f64>,
    pub obstacles: Vec<Obstacle>,
}

/// Builds a random planar-robot scene from `seed` (small images keep the oracle fast).
pub fn random_scene(seed: u64) -> RandomScene {
    random_scene_scaled(seed, 1)
}

/// [`random_scene`] with image sizes and focal lengths multiplied by `scale` (same scene,
/// finer cameras: robot pieces many blocks tall).
pub fn random_scene_scaled(seed: u64, scale: u32) -> RandomScene {
    random_scene_with(seed, scale, argus_checker::Method::Paper)
}

/// [`random_scene_scaled`] with the checker's collision method.
pub fn random_scene_with(seed: u64, scale: u32, method: argus_checker::Method) -> RandomScene {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let c = rng.random_range(2..=4usize);
    let base = rng.random_range(0.0..std::f64::consts::TAU);
    let cameras: Vec<Camera> = (0..c)
        .map(|k| {
            let a =
                base + k as f64 * std::f64::consts::TAU / c as f64 + rng.random_range(-0.4..0.4);
            let r = rng.random_range(3.5..4.5);
            let pos = [r * a.cos(), r * a.sin(), rng.random_range(1.2..2.6)];
            let target = [
                rng.random_range(-0.2..0.2),
                rng.random_range(-0.2..0.2),
                rng.random_range(0.2..0.6),
            ];
            camera(
                &format!("cam{k}"),
                pos,
                target,
                [160, 200, 120][k % 3] * scale,
                [120, 150, 100][k % 3] * scale,
                rng.random_range(90.0..130.0) * scale as f64,
            )
        })
        .collect();
    let theta = rng.random_range(0..c);
    let config = CheckerConfig {
        theta,
        robot_margin_px: rng.random_range(0..3),
        epipolar_tolerance_px: [0.0, 0.5, 1.0, 1.5][rng.random_range(0..4)],
        method,
        ..CheckerConfig::default()
    };
    let checker = planar_checker(cameras, config);
    let current = vec![
        rng.random_range(-0.8..0.8),
        rng.random_range(-0.8..0.8),
        rng.random_range(-3.0..3.0),
    ];
    let n = rng.random_range(1..=4);
    let mut obstacles = Vec::new();
    while obstacles.len() < n {
        let (x, y) = if rng.random_bool(0.5) {
            // Near the robot, often hidden behind it from some camera.
            (
                current[0] + rng.random_range(-0.6..0.6),
                current[1] + rng.random_range(-0.6..0.6),
            )
        } else {
            (rng.random_range(-1.3..1.3), rng.random_range(-1.3..1.3))
        };
        let s = rng.random_range(0.06..0.3);
        let shape = match rng.random_range(0..3) {
            0 => Shape::Box {
                size: Vector3::new(s, rng.random_range(0.06..0.3), rng.random_range(0.06..0.5)),
            },
            1 => Shape::Sphere { radius: s / 2.0 },
            _ => Shape::Cylinder {
                radius: s / 2.0,
                length: rng.random_range(0.1..0.6),
            },
        };
        let zc = match &shape {
            Shape::Box { size } => size.z / 2.0,
            Shape::Sphere { radius } => *radius,
            Shape::Cylinder { length, .. } => length / 2.0,
            _ => 0.2,
        } + 0.002;
        let o = Obstacle {
            shape,
            pose: Isometry3::translation(x, y, zc),
        };
        // Obstacles must not touch the robot where the frames were taken.
        if truth::robot_distance(&checker, &current, std::slice::from_ref(&o)) > 0.02 {
            obstacles.push(o);
        }
    }
    RandomScene {
        checker,
        current,
        obstacles,
    }
}

/// Exact 3-D ground truth with parry3d.
pub mod truth {
    use super::Obstacle;
    use argus_checker::geometry::Shape;
    use argus_checker::{Checker, GeometrySource};
    use nalgebra::Isometry3;
    use parry3d_f64::shape::SharedShape;

    /// parry shape and the pose correction (the checker's one conversion).
    pub fn parry(shape: &Shape) -> (SharedShape, Isometry3<f64>) {
        argus_checker::geometry::to_parry(shape).expect("test shapes are not degenerate")
    }

    fn robot_shapes(checker: &Checker, q: &[f64]) -> Vec<(SharedShape, Isometry3<f64>)> {
        let mut poses = Vec::new();
        checker.robot().link_poses(q, &mut poses);
        checker
            .robot()
            .shapes(GeometrySource::Visual)
            .into_iter()
            .map(|(link, ps)| {
                let (s, fix) = parry(&ps.shape);
                (s, poses[link] * ps.origin * fix)
            })
            .collect()
    }

    /// Smallest distance between the robot at `q` and the obstacles (0 when intersecting).
    pub fn robot_distance(checker: &Checker, q: &[f64], obstacles: &[Obstacle]) -> f64 {
        let robot = robot_shapes(checker, q);
        let mut d = f64::INFINITY;
        for o in obstacles {
            let (s, fix) = parry(&o.shape);
            let po = o.pose * fix;
            for (rs, rp) in &robot {
                let dist =
                    parry3d_f64::query::distance(rp, rs.as_ref(), &po, s.as_ref()).unwrap_or(0.0);
                d = d.min(dist);
            }
        }
        d
    }

    /// Whether the robot at `q` intersects any of `obstacles`.
    pub fn robot_intersects(checker: &Checker, q: &[f64], obstacles: &[Obstacle]) -> bool {
        let robot = robot_shapes(checker, q);
        obstacles.iter().any(|o| {
            let (s, fix) = parry(&o.shape);
            let po = o.pose * fix;
            robot.iter().any(|(rs, rp)| {
                parry3d_f64::query::intersection_test(rp, rs.as_ref(), &po, s.as_ref())
                    .unwrap_or(true)
            })
        })
    }
}

/// In how many cameras each obstacle is masked at the scene's current configuration: some of
/// its pixels are inside the (dilated) current robot image or outside the image.
pub fn masked_counts(checker: &Checker, current: &[f64], obstacles: &[Obstacle]) -> Vec<usize> {
    obstacles
        .iter()
        .map(|o| {
            checker
                .cameras()
                .iter()
                .enumerate()
                .filter(|(k, cam)| {
                    let g = obstacle_geometry(std::slice::from_ref(o));
                    let mut s = g.scratch();
                    let (m, rep) = g.mask(cam, &[Isometry3::identity()], 0.5, &mut s);
                    let robot = checker.robot_image(*k, current).unwrap();
                    rep.unseen() || m.intersects(&robot)
                })
                .count()
        })
        .collect()
}

/// The obstacles masked in at most θ cameras at `current` ([`masked_counts`]): those no
/// configuration meeting may be reported free.
pub fn assumed_obstacles(
    checker: &Checker,
    current: &[f64],
    obstacles: &[Obstacle],
) -> Vec<Obstacle> {
    let theta = checker.config().theta;
    obstacles
        .iter()
        .zip(masked_counts(checker, current, obstacles))
        .filter(|(_, m)| *m <= theta)
        .map(|(o, _)| o.clone())
        .collect()
}

/// A short random motion from `a`, within the planar robot's limits.
pub fn nearby_motion(rng: &mut impl rand::Rng, a: [f64; 3]) -> [f64; 3] {
    use rand::RngExt;
    [
        (a[0] + rng.random_range(-0.5..0.5f64)).clamp(-1.2, 1.2),
        (a[1] + rng.random_range(-0.5..0.5f64)).clamp(-1.2, 1.2),
        (a[2] + rng.random_range(-0.5..0.5f64)).clamp(-3.1, 3.1),
    ]
}

/// The first of `n + 1` configurations along `a → b`, offset between the motion check's own
/// samples, that `checker` does not find free (`None`: all free).
pub fn dense_collision(
    checker: &Checker,
    scene: &argus_checker::Scene,
    a: &[f64],
    b: &[f64],
    n: usize,
) -> Option<f64> {
    let mut s = checker.scratch();
    (0..=n)
        .map(|i| (i as f64 + 0.37) / (n as f64 + 1.0))
        .find(|t| {
            let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
            !checker.is_free(scene, &q, &mut s).unwrap()
        })
}

/// The live scene of `sc`'s obstacles grown by `reach` (every camera captured at its instant,
/// 0 s), built from frames whose difference images give `sc`'s foreground, with the checker
/// holding those frames' references.
pub fn live_hull_scene(sc: &RandomScene, reach: f64) -> (Checker, argus_checker::LiveScene) {
    use argus_checker::{HealthConfig, HealthMonitor, LiveFrame, PeopleMotion};
    let fg = foreground(&sc.checker, &sc.current, &sc.obstacles);
    let frames: Vec<image::RgbImage> = fg
        .iter()
        .map(|m| {
            image::RgbImage::from_fn(m.width(), m.height(), |x, y| {
                if m.get(x, y) {
                    image::Rgb([200, 200, 200])
                } else {
                    image::Rgb([90, 90, 90])
                }
            })
        })
        .collect();
    let mut ch = sc.checker.clone();
    for (k, f) in frames.iter().enumerate() {
        let (w, h) = f.dimensions();
        let plain = image::RgbImage::from_pixel(w, h, image::Rgb([90, 90, 90]));
        ch.set_reference(k, &[plain]).unwrap();
    }
    let live_frames: Vec<LiveFrame<'_>> = frames
        .iter()
        .map(|f| LiveFrame {
            image: Some(f),
            stamp: 0.0,
            joints: None,
        })
        .collect();
    let health = HealthConfig {
        frozen_tolerance: None,
        min_contrast: 0,
        ..HealthConfig::default()
    };
    let mut monitor = HealthMonitor::new(frames.len());
    let live = ch
        .live_scene(
            &live_frames,
            0.0,
            &sc.current,
            PeopleMotion::reach(reach),
            &health,
            &mut monitor,
        )
        .unwrap();
    (ch, live)
}

/// A random configuration of the planar test robot.
pub fn random_q(rng: &mut impl rand::Rng) -> [f64; 3] {
    use rand::RngExt;
    [
        rng.random_range(-1.2..1.2),
        rng.random_range(-1.2..1.2),
        rng.random_range(-3.0..3.0),
    ]
}

/// Points of the robot's pieces at `q` (vertices and random interior points).
pub fn robot_points(ch: &Checker, q: &[f64], rng: &mut impl rand::Rng) -> Vec<Point3<f64>> {
    use rand::RngExt;
    let mut poses = Vec::new();
    ch.robot().link_poses(q, &mut poses);
    let mut out = Vec::new();
    for lp in ch.geometry().pieces() {
        let p: &argus_checker::geometry::ConvexPiece = &lp.piece;
        out.extend(p.vertices.iter().map(|v| poses[lp.link] * v));
        let (c, r) = p.bounding_sphere;
        let mut n = 0;
        while n < 150 {
            let x = c + Vector3::new(
                rng.random_range(-r..r),
                rng.random_range(-r..r),
                rng.random_range(-r..r),
            );
            if p.contains(&x, 0.0) {
                out.push(poses[lp.link] * x);
                n += 1;
            }
        }
    }
    out
}
