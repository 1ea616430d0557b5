//! Reference bands built apart from the checker (in parallel, say) install only on the camera
//! they were built for (its name and size), and give the same foregrounds as
//! `set_reference`.

mod common;

use argus_checker::{CheckerConfig, CheckerError};
use common::*;
use image::{Rgb, RgbImage};

#[test]
fn a_band_installs_only_on_a_camera_of_its_size() {
    let cameras = vec![
        camera("a", [-2.0, 0.5, 1.0], [0.0, 0.3, 0.4], 160, 120, 150.0),
        camera("b", [0.0, -4.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
    ];
    let mut checker = planar_checker(cameras, CheckerConfig::default());
    let reference = RgbImage::from_pixel(160, 120, Rgb([40, 50, 60]));
    let band = checker
        .reference_band(0, std::slice::from_ref(&reference))
        .unwrap();
    let e = checker.set_reference_band(1, band.clone()).unwrap_err();
    assert!(
        matches!(&e, CheckerError::ReferenceCamera { band, camera } if band == "a" && camera == "b"),
        "{e}"
    );
    // Frames of the wrong size are refused when the band is built, naming the frame.
    let e = checker
        .reference_band(1, std::slice::from_ref(&reference))
        .unwrap_err();
    assert!(e.to_string().contains("reference frame 0"), "{e}");
    checker.set_reference_band(0, band).unwrap();
    let mut current = reference.clone();
    current.put_pixel(7, 9, Rgb([200, 50, 60]));
    let installed = checker.foreground(0, &current).unwrap();
    checker
        .set_reference(0, std::slice::from_ref(&reference))
        .unwrap();
    let set = checker.foreground(0, &current).unwrap();
    assert_eq!(installed.count(), 1);
    assert!((0..120).all(|y| (0..160).all(|x| installed.get(x, y) == set.get(x, y))));
}

#[test]
fn a_background_is_refreshed_whole_and_clones_share_the_rig() {
    let cameras = vec![
        camera("a", [-2.0, 0.5, 1.0], [0.0, 0.3, 0.4], 160, 120, 150.0),
        camera("b", [0.0, -4.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
    ];
    let mut checker = planar_checker(cameras, CheckerConfig::default());
    let grey = |w, h, v| RgbImage::from_pixel(w, h, Rgb([v, v, v]));
    for (k, (w, h)) in [(160, 120), (320, 240)].into_iter().enumerate() {
        checker.set_reference(k, &[grey(w, h, 40)]).unwrap();
    }
    assert!(checker.background().is_complete());
    let frame = grey(160, 120, 200);
    assert_eq!(checker.foreground(0, &frame).unwrap().count(), 160 * 120);

    // A background captured with the cell verified empty, under brighter light.
    let mut other = planar_checker(checker.cameras().to_vec(), CheckerConfig::default());
    for (k, (w, h)) in [(160, 120), (320, 240)].into_iter().enumerate() {
        other.set_reference(k, &[grey(w, h, 200)]).unwrap();
    }
    let clone = checker.clone();
    checker.set_background(other.background().clone()).unwrap();
    assert_eq!(checker.foreground(0, &frame).unwrap().count(), 0);
    // The clone keeps its own background, and shares the rig.
    assert_eq!(clone.foreground(0, &frame).unwrap().count(), 160 * 120);
    assert!(std::sync::Arc::ptr_eq(clone.rig(), checker.rig()));

    // A background of another camera count or band size is refused, the old one kept.
    let e = checker
        .set_background(argus_checker::Background::new(3))
        .unwrap_err();
    assert!(matches!(e, CheckerError::CameraCountMismatch { .. }), "{e}");
    // A background missing a camera's band.
    let mut partial = planar_checker(checker.cameras().to_vec(), CheckerConfig::default());
    partial.set_reference(0, &[grey(160, 120, 90)]).unwrap();
    let e = checker
        .set_background(partial.background().clone())
        .unwrap_err();
    assert!(
        matches!(&e, CheckerError::MissingReference { camera } if camera == "b"),
        "{e}"
    );
    // Bands of another size: a cell whose first camera is 320 x 240.
    let bigger = vec![
        camera("a", [-2.0, 0.5, 1.0], [0.0, 0.3, 0.4], 320, 240, 300.0),
        camera("b", [0.0, -4.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
    ];
    let mut foreign = planar_checker(bigger, CheckerConfig::default());
    foreign.set_reference(0, &[grey(320, 240, 90)]).unwrap();
    let e = checker
        .set_background(foreign.background().clone())
        .unwrap_err();
    assert!(
        matches!(&e, CheckerError::ImageSize { camera, .. } if camera == "a"),
        "{e}"
    );
    // Bands of the right sizes from a rig whose cameras are named the other way round: the
    // bands of cameras of one size would otherwise install on each other's camera.
    let swapped = vec![
        camera("b", [-2.0, 0.5, 1.0], [0.0, 0.3, 0.4], 160, 120, 150.0),
        camera("a", [0.0, -4.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
    ];
    let mut renamed = planar_checker(swapped, CheckerConfig::default());
    for (k, (w, h)) in [(160, 120), (320, 240)].into_iter().enumerate() {
        renamed.set_reference(k, &[grey(w, h, 90)]).unwrap();
    }
    let e = checker
        .set_background(renamed.background().clone())
        .unwrap_err();
    assert!(
        matches!(&e, CheckerError::ReferenceCamera { band, camera } if band == "b" && camera == "a"),
        "{e}"
    );
    assert_eq!(checker.foreground(0, &frame).unwrap().count(), 0);
}

/// The two 160×120 cameras of the blind-block tests.
fn two_small_cameras() -> Vec<argus_checker::Camera> {
    vec![
        camera("a", [-2.0, 0.5, 1.0], [0.0, 0.3, 0.4], 160, 120, 150.0),
        camera("b", [0.0, -4.0, 2.0], [0.0, 0.0, 0.4], 160, 120, 150.0),
    ]
}

/// `background` with the robot's colour in the block x 70..90, y 50..60, which no frame saw
/// free of the robot.
fn blind_block_reference(background: &RgbImage) -> argus_checker::BuiltReference {
    let mut image = background.clone();
    let mut never_free = argus_checker::mask::Mask::new(160, 120);
    for y in 50..60 {
        for x in 70..90 {
            image.put_pixel(x, y, Rgb([220, 220, 220]));
            never_free.set(x, y, true);
        }
    }
    never_free.update_bbox();
    argus_checker::BuiltReference { image, never_free }
}

#[test]
fn pixels_a_built_reference_never_saw_free_are_unseen_not_obstacles() {
    use argus_checker::hull::PixelSet;
    use argus_checker::mask::Mask;
    let config = CheckerConfig {
        theta: 0,
        ..CheckerConfig::default()
    };
    let mut checker = planar_checker(two_small_cameras(), config);
    let plain_b = RgbImage::from_pixel(160, 120, Rgb([40, 50, 60]));
    checker
        .set_reference(1, std::slice::from_ref(&plain_b))
        .unwrap();
    // The reference holds the robot's colour in a block no frame saw free.
    let built = blind_block_reference(&plain_b);
    checker.set_built_reference(0, &built).unwrap();
    assert!(checker.background().band(0).unwrap().blind().is_some());
    // The robot has left: the block shows the background, which differs from the reference.
    // A bare foreground mask counts the block (nothing beside it says "unseen")...
    let current = RgbImage::from_pixel(160, 120, Rgb([40, 50, 60]));
    assert_eq!(checker.foreground(0, &current).unwrap().count(), 200);
    // ...but a scene takes it as unseen, where the same reference installed plainly shows an
    // obstacle (a phantom of the robot).
    let mut plain = checker.clone();
    plain
        .set_reference(0, std::slice::from_ref(&built.image))
        .unwrap();
    let q = [1.0, 1.0, 0.0];
    let frames = [current.clone(), plain_b];
    let cam = &checker.cameras()[0];
    let at = cam.center() + (cam.pixel_ray(80.0, 55.0) * 2.0);
    let scene = checker.scene(&frames, &q).unwrap();
    assert_eq!(
        checker.pixel_sets(&scene, &at)[0],
        PixelSet::Unseen,
        "{at:?}"
    );
    let phantom = plain.scene(&frames, &q).unwrap();
    assert_eq!(plain.pixel_sets(&phantom, &at)[0], PixelSet::Obstacle);
    // A blind mask of another size is refused.
    let band = checker
        .reference_band(0, std::slice::from_ref(&built.image))
        .unwrap();
    assert!(band.with_blind(Mask::new(10, 10)).is_err());
}

#[test]
fn under_the_paper_method_blind_pixels_grow_with_the_reach() {
    use argus_checker::{HealthConfig, HealthMonitor, LiveFrame, Method, PeopleMotion};
    let config = CheckerConfig {
        theta: 1,
        method: Method::Paper,
        ..CheckerConfig::default()
    };
    let mut checker = planar_checker(two_small_cameras(), config);
    // A gradient: frames with contrast, as the health checks want.
    let plain = RgbImage::from_fn(160, 120, |x, y| Rgb([40 + x as u8, 60 + y as u8, 120]));
    checker
        .set_reference(1, std::slice::from_ref(&plain))
        .unwrap();
    checker
        .set_built_reference(0, &blind_block_reference(&plain))
        .unwrap();
    // A person hidden in the blind block may walk out of it: with a reach, the pixels next to
    // the block are no longer vouched for (they were free without one).
    let frames = [LiveFrame::new(&plain, 1.0), LiveFrame::new(&plain, 1.0)];
    let q = [1.0, 1.0, 0.0];
    let scene = |reach: f64| {
        checker
            .live_scene(
                &frames,
                1.0,
                &q,
                PeopleMotion::reach(reach),
                &HealthConfig::default(),
                &mut HealthMonitor::new(2),
            )
            .unwrap()
    };
    let still = scene(0.0);
    assert!(still.health.iter().all(|h| h.is_ok()), "{:?}", still.health);
    let still = still.scene;
    assert!(!still.cameras()[0].pseudo_or_unseen().get(95, 55));
    assert!(still.cameras()[0].pseudo_or_unseen().get(80, 55));
    let moving = scene(0.5).scene;
    assert!(moving.cameras()[0].pseudo_or_unseen().get(95, 55));
}
