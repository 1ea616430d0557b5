//! Cameras that captured at different instants (streams that are not synchronised): the live
//! θ-hull at the frame-set time against a brute-force model of moving obstacles.
//!
//! Each obstacle moves at a constant velocity no faster than the person speed; camera j
//! captured `Δ_j` before the frame-set time and saw every obstacle point `x` at
//! `x − v·Δ_j`, with the robot at its own joint state then. A point whose positions are
//! masked (robot pixel at that camera's joint state, outside the image, hidden by static
//! geometry) in at most θ cameras must lie in the hull at the frame-set time. The same frames
//! stamped as if every camera had captured at the frame-set time miss such points: the test
//! can fail.

mod common;

use argus_checker::geometry::{PlacedShape, Shape};
use argus_checker::hull::PixelSet;
use argus_checker::{
    Checker, CheckerError, HealthConfig, HealthMonitor, LiveFrame, Method, PeopleMotion, Scene,
};
use common::*;
use image::{Rgb, RgbImage};
use nalgebra::{Isometry3, Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SPEED: f64 = 1.6;

/// One random scene in motion: the checker (references installed), the frame-set joint state,
/// the obstacles at the frame-set time with their velocities, and per camera its capture
/// offset and joint state.
struct Moving {
    checker: Checker,
    current: Vec<f64>,
    obstacles: Vec<(Obstacle, Vector3<f64>)>,
    offsets: Vec<f64>,
    joints: Vec<Vec<f64>>,
}

impl Moving {
    fn new(seed: u64, statics: bool) -> Moving {
        let sc = random_scene_with(seed, 1, Method::Hull);
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
        let c = sc.checker.cameras().len();
        let mut checker = if statics {
            // Static boxes between cameras and obstacles, hiding parts of them from some camera.
            let shapes: Vec<PlacedShape> = (0..3)
                .map(|k| {
                    let cam = &sc.checker.cameras()[k % c];
                    let o = sc.obstacles[k % sc.obstacles.len()].pose.translation.vector;
                    let at = o + (cam.center().coords - o) * rng.random_range(0.1..0.3);
                    PlacedShape {
                        shape: Shape::Box {
                            size: Vector3::from_fn(|_, _| rng.random_range(0.05..0.3)),
                        },
                        origin: Isometry3::translation(at.x, at.y, at.z.max(0.0)),
                    }
                })
                .collect();
            sc.checker.with_static_geometry(&shapes).unwrap()
        } else {
            sc.checker.clone()
        };
        for k in 0..c {
            let cam = &checker.cameras()[k];
            let plain = RgbImage::from_pixel(cam.width(), cam.height(), Rgb([90, 90, 90]));
            checker.set_reference(k, &[plain]).unwrap();
        }
        // One camera at the frame-set time, the others 30 to 150 ms before it.
        let offsets: Vec<f64> = (0..c)
            .map(|k| {
                if k == 0 {
                    0.0
                } else {
                    rng.random_range(0.03..0.15)
                }
            })
            .collect();
        // The robot moved too: each camera saw it at its own joint state.
        let joints = offsets
            .iter()
            .map(|dt| {
                let d = rng.random_range(-1.0..1.0) * dt;
                vec![
                    (sc.current[0] + 2.0 * d).clamp(-1.2, 1.2),
                    (sc.current[1] - 1.5 * d).clamp(-1.2, 1.2),
                    (sc.current[2] + 4.0 * d).clamp(-3.0, 3.0),
                ]
            })
            .collect();
        let obstacles = sc
            .obstacles
            .into_iter()
            .map(|o| {
                let a = rng.random_range(0.0..std::f64::consts::TAU);
                let s = SPEED * rng.random_range(0.5..1.0);
                (o, Vector3::new(s * a.cos(), s * a.sin(), 0.0))
            })
            .collect();
        Moving {
            checker,
            current: sc.current,
            obstacles,
            offsets,
            joints,
        }
    }

    /// The obstacles as camera `k` saw them.
    fn obstacles_seen_by(&self, k: usize) -> Vec<Obstacle> {
        self.obstacles
            .iter()
            .map(|(o, v)| Obstacle {
                shape: o.shape.clone(),
                pose: {
                    let d = v * -self.offsets[k];
                    Isometry3::translation(d.x, d.y, d.z) * o.pose
                },
            })
            .collect()
    }

    /// Camera `k`'s frame: the robot at its joint state and the obstacles where it saw them.
    fn frame(&self, k: usize) -> RgbImage {
        let ch = &self.checker;
        let cam = &ch.cameras()[k];
        let mut poses = Vec::new();
        ch.robot().link_poses(&self.joints[k], &mut poses);
        let mut s = ch.geometry().scratch();
        let (mut m, _) = ch.geometry().mask(cam, &poses, 0.5, &mut s);
        m.or_assign(&obstacle_mask(cam, &self.obstacles_seen_by(k)));
        RgbImage::from_fn(m.width(), m.height(), |x, y| {
            if m.get(x, y) {
                Rgb([200, 200, 200])
            } else {
                Rgb([90, 90, 90])
            }
        })
    }

    /// The live scene at frame-set time 10 s, with people moving at `speed`.
    fn live(&self, frames: &[RgbImage], speed: f64) -> argus_checker::Result<Scene> {
        self.live_stamped(frames, speed, true)
    }

    /// [`Moving::live`], the frames stamped with their capture times or (the mutant that
    /// ignores the offsets) all with the frame-set time.
    fn live_stamped(
        &self,
        frames: &[RgbImage],
        speed: f64,
        stamped: bool,
    ) -> argus_checker::Result<Scene> {
        let t = 10.0;
        let set: Vec<LiveFrame<'_>> = frames
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let stamp = if stamped { t - self.offsets[k] } else { t };
                LiveFrame::new(f, stamp).with_joints(&self.joints[k])
            })
            .collect();
        let health = HealthConfig {
            max_frame_age: 0.2,
            frozen_tolerance: None,
            min_contrast: 0,
            ..HealthConfig::default()
        };
        let mut monitor = HealthMonitor::new(frames.len());
        let people = PeopleMotion { reach: 0.0, speed };
        self.checker
            .live_scene(&set, t, &self.current, people, &health, &mut monitor)
            .map(|l| l.scene)
    }
}

/// Random points inside the obstacles at the frame-set time, with their velocities.
fn obstacle_points(
    m: &Moving,
    rng: &mut ChaCha8Rng,
    per: usize,
) -> Vec<(Point3<f64>, Vector3<f64>)> {
    let mut out = Vec::new();
    for (o, v) in &m.obstacles {
        let g = obstacle_geometry(std::slice::from_ref(o));
        for lp in g.pieces() {
            let (c, r) = lp.piece.bounding_sphere;
            let mut n = 0;
            while n < per {
                let x = c + Vector3::from_fn(|_, _| rng.random_range(-r..r));
                if lp.piece.contains(&x, 0.0) {
                    out.push((x, *v));
                    n += 1;
                }
            }
        }
    }
    out
}

/// In how many cameras the point `x` (velocity `v`) was masked at that camera's capture:
/// its position then projects onto a robot pixel of that camera's scene image, outside the
/// image, or is hidden by static geometry. `None` when some camera saw it nowhere (a frame
/// that does not show an obstacle where it was: the model is broken).
fn masked_at_capture(
    m: &Moving,
    scene: &Scene,
    x: &Point3<f64>,
    v: &Vector3<f64>,
) -> Option<usize> {
    let mut masked = 0;
    for k in 0..m.checker.cameras().len() {
        let seen = x - v * m.offsets[k];
        match m.checker.pixel_sets(scene, &seen)[k] {
            PixelSet::Obstacle => {}
            PixelSet::Robot | PixelSet::Unseen => masked += 1,
            PixelSet::Free => return None,
        }
    }
    Some(masked)
}

#[test]
fn points_masked_in_at_most_theta_cameras_at_their_own_instants_are_in_the_hull() {
    let mut rng = ChaCha8Rng::seed_from_u64(71);
    let (mut covered, mut missed_without_lag, mut lagged) = (0usize, 0usize, 0usize);
    for seed in 0..16u64 {
        let m = Moving::new(8100 + seed, seed % 2 == 1);
        let frames: Vec<RgbImage> = (0..m.checker.cameras().len()).map(|k| m.frame(k)).collect();
        let scene = m.live(&frames, SPEED).unwrap();
        let hull = scene.hull().expect("a hull scene");
        lagged += scene.lags().iter().filter(|l| **l > 0.0).count();
        for (k, (l, dt)) in scene.lags().iter().zip(&m.offsets).enumerate() {
            assert!(
                (l - SPEED * dt).abs() < 1e-12,
                "seed {seed} camera {k}: lag {l}"
            );
        }
        // The mutant: every camera taken as captured at the frame-set time.
        let unlagged = m.live_stamped(&frames, SPEED, false).unwrap();
        let theta = m.checker.config().theta;
        for (x, v) in obstacle_points(&m, &mut rng, 120) {
            let Some(masked) = masked_at_capture(&m, &scene, &x, &v) else {
                // Noise suppression may remove a few foreground pixels: unseen, never free.
                panic!("seed {seed}: obstacle point {x:?} is free in a camera that saw it");
            };
            if masked > theta {
                continue;
            }
            covered += 1;
            assert!(
                hull.contains(&x),
                "seed {seed}: {x:?} masked in {masked} <= θ = {theta} cameras, not in the hull"
            );
            missed_without_lag += usize::from(!unlagged.hull().unwrap().contains(&x));
        }
    }
    println!(
        "{covered} obstacle points masked in at most θ cameras, all in the hull; \
         {missed_without_lag} missed when the capture offsets are ignored"
    );
    assert!(lagged > 10, "cameras with a lag: {lagged}");
    assert!(
        covered > 3000,
        "the sample must reach the obstacles ({covered})"
    );
    assert!(
        missed_without_lag > 100,
        "ignoring the offsets must miss moving obstacles ({missed_without_lag})"
    );
}

#[test]
fn a_lag_without_an_image_bound_makes_the_camera_vouch_for_nothing() {
    let m = Moving::new(8200, false);
    let frames: Vec<RgbImage> = (0..m.checker.cameras().len()).map(|k| m.frame(k)).collect();
    let lagged: Vec<usize> = (0..m.offsets.len())
        .filter(|&k| m.offsets[k] > 0.0)
        .collect();
    assert!(!lagged.is_empty());
    // 1000 m/s: the lags exceed every image diagonal.
    let scene = m.live(&frames, 1000.0).unwrap();
    let (lo, hi) = (
        m.checker.workspace().grown_min(),
        m.checker.workspace().grown_max(),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..2000 {
        let p = Point3::from(Vector3::from_fn(|a, _| rng.random_range(lo[a]..hi[a])));
        let sets = m.checker.footprint_sets(&scene, &p, &p);
        for &k in &lagged {
            assert_eq!(sets[k], PixelSet::Obstacle, "camera {k} at {p:?}");
        }
    }
}

#[test]
fn the_papers_predicate_refuses_cameras_captured_at_other_instants() {
    let mut m = Moving::new(8300, false);
    m.checker = m.checker.with_method(Method::Paper);
    let frames: Vec<RgbImage> = (0..m.checker.cameras().len()).map(|k| m.frame(k)).collect();
    let k = (0..m.offsets.len()).find(|&k| m.offsets[k] > 0.0).unwrap();
    let err = m.live(&frames, SPEED).unwrap_err();
    match err {
        CheckerError::CaptureOffset { camera, offset_s } => {
            assert_eq!(camera, m.checker.cameras()[k].name());
            assert!((offset_s - m.offsets[k]).abs() < 1e-9, "{offset_s}");
        }
        e => panic!("{e}"),
    }
    // Frames all stamped at the frame-set time are taken; a speed of 0 cannot bound how far
    // a person moved between captures.
    assert!(m.live_stamped(&frames, SPEED, false).is_ok());
    assert!(matches!(
        m.live(&frames, 0.0),
        Err(CheckerError::InvalidParameter { .. })
    ));
    assert!(matches!(
        m.live(&frames, f64::NAN),
        Err(CheckerError::InvalidParameter { .. })
    ));
}

#[test]
fn an_obstacle_that_came_out_from_behind_static_geometry_since_a_capture_is_in_the_hull() {
    use argus_checker::CheckerConfig;
    // cam_side (on −x) captured 0.15 s early, when the cube was behind a wall; cam_top saw it
    // at the frame-set time, 37.5 cm nearer cam_side, well in front of the wall.
    let cameras = vec![
        camera(
            "cam_top",
            [-0.5, -3.0, 2.5],
            [0.0, 0.0, 0.4],
            320,
            240,
            260.0,
        ),
        camera(
            "cam_side",
            [-6.0, 0.0, 1.5],
            [0.0, 0.0, 0.4],
            320,
            240,
            260.0,
        ),
    ];
    let config = CheckerConfig {
        theta: 1,
        method: Method::Hull,
        ..CheckerConfig::default()
    };
    let wall = PlacedShape {
        shape: Shape::Box {
            size: Vector3::new(0.04, 1.0, 1.0),
        },
        origin: Isometry3::translation(0.0, 0.0, 0.5),
    };
    let mut ch = planar_checker(cameras, config)
        .with_static_geometry(std::slice::from_ref(&wall))
        .unwrap();
    for k in 0..2 {
        let cam = &ch.cameras()[k];
        let plain = RgbImage::from_pixel(cam.width(), cam.height(), Rgb([90, 90, 90]));
        ch.set_reference(k, &[plain]).unwrap();
    }
    let current = vec![1.2, -1.2, 0.0];
    let now = Obstacle {
        shape: Shape::Box {
            size: Vector3::repeat(0.06),
        },
        pose: Isometry3::translation(-0.275, 0.0, 0.4),
    };
    let v = Vector3::new(-2.5, 0.0, 0.0);
    let m = Moving {
        checker: ch,
        current: current.clone(),
        obstacles: vec![(now, v)],
        offsets: vec![0.0, 0.15],
        joints: vec![current.clone(), current],
    };
    let mut frames: Vec<RgbImage> = (0..2).map(|k| m.frame(k)).collect();
    // cam_side's frame truly shows the wall, not the cube behind it.
    let hidden = &m.obstacles_seen_by(1);
    let cube = obstacle_mask(&m.checker.cameras()[1], hidden);
    for (x, y, p) in frames[1].enumerate_pixels_mut() {
        if cube.get(x, y) {
            *p = Rgb([90, 90, 90]);
        }
    }
    let scene = m.live(&frames, 2.5).unwrap();
    let hull = scene.hull().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let points = obstacle_points(&m, &mut rng, 400);
    for (x, v) in &points {
        let seen = x - v * 0.15;
        assert_eq!(
            m.checker.pixel_sets(&scene, &seen)[1],
            PixelSet::Unseen,
            "the cube was behind the wall for cam_side"
        );
        assert!(hull.contains(x), "{x:?} not in the hull");
    }
}
