//! Live scenes: frame health (missing, stale, frozen, blinded, dark) and growth of obstacle and
//! pseudo-obstacle pixels for motion between frames.

mod common;

use argus_checker::mask::Mask;
use argus_checker::{
    CameraHealth, Case, Checker, CheckerConfig, HealthConfig, HealthMonitor, LiveFrame, LiveScene,
    PeopleMotion,
};
use common::*;
use image::{Rgb, RgbImage};
use nalgebra::{Point3, Vector3};
use rand::{RngExt, SeedableRng};

fn three_cameras() -> Vec<argus_checker::Camera> {
    vec![
        camera("cam0", [-4.0, 0.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
        camera("cam1", [0.0, -4.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
        camera("cam2", [3.0, 3.0, 2.5], [0.0, 0.0, 0.4], 320, 240, 260.0),
    ]
}

/// A textured background (enough contrast for the health check).
fn background(w: u32, h: u32) -> RgbImage {
    RgbImage::from_fn(w, h, |x, y| {
        let v = ((x * 3 + y * 5) % 120 + 20) as u8;
        Rgb([v, v, v])
    })
}

/// Frames showing `fg` in white on the textured background.
fn frames(fg: &[Mask]) -> Vec<RgbImage> {
    fg.iter()
        .map(|m| {
            let mut img = background(m.width(), m.height());
            for (x, y) in m.iter_ones() {
                img.put_pixel(x, y, Rgb([250; 3]));
            }
            img
        })
        .collect()
}

fn setup() -> (Checker, Vec<f64>, Vec<RgbImage>) {
    let mut checker = planar_checker(
        three_cameras(),
        CheckerConfig {
            method: argus_checker::Method::Paper,
            ..CheckerConfig::default()
        },
    );
    for k in 0..3 {
        let c = &checker.cameras()[k];
        let bg = background(c.width(), c.height());
        checker.set_reference(k, &[bg]).unwrap();
    }
    let current = vec![-0.8, -0.8, 0.0];
    let fg = foreground(&checker, &current, &[cube_at(0.5, 0.5, 0.3)]);
    (checker, current, frames(&fg))
}

/// The live scene of `frames` at 1 s with the robot at rest at `current`, default health
/// limits.
fn at_rest(
    checker: &Checker,
    frames: &[LiveFrame<'_>],
    current: &[f64],
    monitor: &mut HealthMonitor,
) -> LiveScene {
    checker
        .live_scene(
            frames,
            1.0,
            current,
            PeopleMotion::reach(0.0),
            &HealthConfig::default(),
            monitor,
        )
        .unwrap()
}

fn live<'a>(images: &'a [RgbImage], stamp: f64) -> Vec<LiveFrame<'a>> {
    images
        .iter()
        .map(|image| LiveFrame {
            image: Some(image),
            stamp,
            joints: None,
        })
        .collect()
}

#[test]
fn healthy_frames_give_the_plain_scene() {
    let (checker, current, images) = setup();
    let mut monitor = HealthMonitor::new(3);
    let live_scene = at_rest(&checker, &live(&images, 1.0), &current, &mut monitor);
    assert!(
        live_scene.health.iter().all(CameraHealth::is_ok),
        "{:?}",
        live_scene.health
    );
    assert_eq!(live_scene.scene, checker.scene(&images, &current).unwrap());
}

#[test]
fn a_failed_camera_vouches_for_nothing() {
    let (checker, current, images) = setup();
    let cfg = HealthConfig::default();
    let mut monitor = HealthMonitor::new(3);
    at_rest(&checker, &live(&images, 1.0), &current, &mut monitor);
    // cam2 re-sends the same buffer; cam0 and cam1 have sensor noise (a changed pixel).
    let mut next = images.clone();
    for img in &mut next[..2] {
        img.get_pixel_mut(0, 0).0[0] ^= 1;
    }
    let frozen = checker
        .live_scene(
            &live(&next, 1.033),
            1.033,
            &current,
            PeopleMotion::reach(0.0),
            &cfg,
            &mut monitor,
        )
        .unwrap();
    assert_eq!(frozen.health[..2], [CameraHealth::Ok, CameraHealth::Ok]);
    assert_eq!(frozen.health[2], CameraHealth::Frozen);
    assert_eq!(frozen.untrusted().collect::<Vec<_>>(), vec![2]);
    let cam2 = &frozen.scene.cameras()[2];
    let all = (cam2.obstacle().width() * cam2.obstacle().height()) as usize;
    assert_eq!(
        (cam2.obstacle().count(), cam2.occupied().count()),
        (all, all)
    );

    let mut s = checker.scratch();
    // The robot standing still: free only because cam0 and cam1 see nothing in its way, never
    // because of cam2 (whose generated image lies inside its own robot image).
    let still = checker.check(&frozen.scene, &current, &mut s).unwrap();
    assert!(!still.collision, "{still:?}");
    assert!(still.cameras[2].obstacle && still.cameras[2].pseudo);
    // Driving onto the cube (seen by cam0 and cam1): a collision, whatever cam2 would say.
    let onto = checker
        .check(&frozen.scene, &[0.5, 0.5, 0.0], &mut s)
        .unwrap();
    assert!(onto.collision, "{onto:?}");
    assert_eq!(onto.case, Some(Case::D));

    // Missing, stale, dark and blinded frames fail as well.
    let white: Vec<RgbImage> = images
        .iter()
        .map(|i| {
            RgbImage::from_fn(i.width(), i.height(), |x, y| {
                Rgb([255, (x % 200) as u8, (y % 200) as u8])
            })
        })
        .collect();
    let black = RgbImage::new(320, 240);
    let cases: [(usize, Option<&RgbImage>, f64, &str); 4] = [
        (0, None, 2.0, "missing"),
        (1, Some(&next[1]), 1.5, "stale"),
        (2, Some(&black), 2.0, "no_contrast"),
        (2, Some(&white[2]), 2.0, "blinded"),
    ];
    for (cam, img, stamp, want) in cases {
        let mut monitor = HealthMonitor::new(3);
        let mut set = live(&next, 2.0);
        set[cam] = LiveFrame {
            image: img,
            stamp,
            joints: None,
        };
        let got = checker
            .live_scene(
                &set,
                2.0,
                &current,
                PeopleMotion::reach(0.0),
                &cfg,
                &mut monitor,
            )
            .unwrap();
        assert_eq!(got.health[cam].as_str(), want, "{:?}", got.health);
        assert_eq!(got.untrusted().collect::<Vec<_>>(), vec![cam]);
        assert_eq!(got.scene.cameras()[cam].occupied().count(), 320 * 240);
    }
}

#[test]
fn an_untrusted_camera_counts_as_seeing_hidden_objects() {
    // The cube is hidden from cam0 behind the robot; cam1 and cam2 see it, so cam0 marks it as
    // pseudo-obstacle (θ = 1, C = 3: two other cameras must see object pixels). With cam1's
    // frame missing, cam1 must count as seeing objects everywhere, or cam0 would lose them.
    let (mut checker, ..) = setup();
    let current = vec![-0.6, 0.0, 0.0];
    let cube = cube_at(0.2, 0.0, 0.3);
    let fg = foreground(&checker, &current, std::slice::from_ref(&cube));
    let images = frames(&fg);
    for k in 0..3 {
        let c = &checker.cameras()[k];
        let bg = background(c.width(), c.height());
        checker.set_reference(k, &[bg]).unwrap();
    }
    let plain = checker.scene(&images, &current).unwrap();
    let hidden = obstacle_mask(&checker.cameras()[0], std::slice::from_ref(&cube));
    let mut behind = hidden.clone();
    behind.and_not_assign(plain.cameras()[0].obstacle());
    assert!(
        !behind.is_empty(),
        "the cube must be (partly) hidden in cam0"
    );
    assert!(!plain.cameras()[0].pseudo().is_empty());
    let mut monitor = HealthMonitor::new(3);
    let mut set = live(&images, 1.0);
    set[1] = LiveFrame {
        image: None,
        stamp: 1.0,
        joints: None,
    };
    let got = at_rest(&checker, &set, &current, &mut monitor);
    let mut lost = plain.cameras()[0].pseudo().clone();
    lost.and_not_assign(got.scene.cameras()[0].pseudo());
    assert!(
        lost.is_empty(),
        "cam0 lost {} pseudo-obstacle pixels",
        lost.count()
    );
    let mut s = checker.scratch();
    assert!(
        !checker
            .is_free(&got.scene, &[0.2, 0.0, 0.0], &mut s)
            .unwrap()
    );
}

#[test]
fn growth_bounds_the_image_motion_of_any_point_moving_in_the_box() {
    let (checker, ..) = setup();
    let ws = checker.workspace();
    let (lo, hi) = (ws.grown_min(), ws.grown_max());
    let inside = |p: &Point3<f64>| (0..3).all(|j| p[j] >= lo[j] && p[j] <= hi[j]);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut tested = 0;
    for reach in [0.05, 0.2, 0.6] {
        let growth = checker.growth_px(reach);
        for (k, cam) in checker.cameras().iter().enumerate() {
            let g = growth[k].expect("cameras far from the box have a finite bound") as f64;
            for _ in 0..3000 {
                let end = Point3::new(
                    rng.random_range(lo.x..hi.x),
                    rng.random_range(lo.y..hi.y),
                    rng.random_range(lo.z..hi.z),
                );
                let dir = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                )
                .normalize();
                let start = end + dir * reach * rng.random_range(0.0..=1.0);
                if !inside(&start) {
                    continue;
                }
                let (Some(a), Some(b)) = (cam.project(&start), cam.project(&end)) else {
                    panic!("both points lie in front of {}", cam.name());
                };
                let in_image = |p: &nalgebra::Point2<f64>| {
                    p.x >= -0.5
                        && p.y >= -0.5
                        && p.x <= cam.width() as f64 - 0.5
                        && p.y <= cam.height() as f64 - 0.5
                };
                if !(in_image(&a) && in_image(&b)) {
                    continue;
                }
                tested += 1;
                let moved = (a.x - b.x).abs().max((a.y - b.y).abs());
                assert!(
                    moved <= g,
                    "{}: {moved} px > growth {g} for reach {reach}",
                    cam.name()
                );
            }
        }
        let inf = |g: &Option<u32>| g.map_or(f64::INFINITY, f64::from);
        let wider = checker.growth_px(reach * 2.0);
        assert!(wider.iter().zip(&growth).all(|(a, b)| inf(a) >= inf(b)));
    }
    assert!(tested > 10_000, "{tested}");
    assert!(checker.growth_px(0.0).iter().all(|g| *g == Some(0)));
    // A reach whose growth passes the image diagonal has no finite bound.
    assert!(checker.growth_px(50.0).iter().all(Option::is_none));
}

#[test]
fn grown_obstacles_stop_configurations_a_person_could_reach() {
    let (checker, current, images) = setup();
    let cfg = HealthConfig::default();
    // 8 cm beside the cube (cube half-size 0.15, body half-size 0.15).
    let beside = [0.5 - 0.38, 0.5, 0.0];
    let mut s = checker.scratch();
    let mut monitor = HealthMonitor::new(3);
    let still = at_rest(&checker, &live(&images, 1.0), &current, &mut monitor);
    assert!(checker.is_free(&still.scene, &beside, &mut s).unwrap());
    let mut monitor = HealthMonitor::new(3);
    let moving = checker
        .live_scene(
            &live(&images, 1.0),
            1.0,
            &current,
            PeopleMotion::reach(0.3),
            &cfg,
            &mut monitor,
        )
        .unwrap();
    assert!(moving.growth_px.iter().all(|g| g.is_some_and(|g| g > 0)));
    assert!(!checker.is_free(&moving.scene, &beside, &mut s).unwrap());
}
