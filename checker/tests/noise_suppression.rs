//! Pixels removed by noise suppression count as masked: an obstacle thin enough to be opened
//! away in one camera, seen in the other, still makes a configuration touching it a collision.

mod common;

use argus_checker::geometry::Shape;
use argus_checker::{Case, CheckerConfig};
use common::*;
use image::{Rgb, RgbImage};
use nalgebra::{Isometry3, Vector3};

#[test]
fn a_pole_opened_away_in_one_camera_is_still_an_obstacle() {
    let cameras = vec![
        camera("near", [-2.0, 0.5, 1.0], [0.0, 0.3, 0.4], 1280, 960, 1800.0),
        camera("far", [0.0, -4.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
    ];
    let config = CheckerConfig {
        theta: 1,
        opening_px: 2,
        method: argus_checker::Method::Paper,
        ..CheckerConfig::default()
    };
    let mut checker = planar_checker(cameras, config);
    // A 2 cm pole: about 3.5 px wide in "near", 1.3 px in "far" (a 3x3 opening removes it).
    let pole = Obstacle {
        shape: Shape::Box {
            size: Vector3::new(0.02, 0.02, 1.0),
        },
        pose: Isometry3::translation(0.6, 0.5, 0.501),
    };
    let current = [0.0, 0.0, 0.0];
    let fg = foreground(&checker, &current, std::slice::from_ref(&pole));
    let frames: Vec<RgbImage> = fg
        .iter()
        .map(|m| {
            RgbImage::from_fn(m.width(), m.height(), |x, y| {
                if m.get(x, y) {
                    Rgb([255; 3])
                } else {
                    Rgb([0; 3])
                }
            })
        })
        .collect();
    for (k, f) in frames.iter().enumerate() {
        checker
            .set_reference(k, &[RgbImage::new(f.width(), f.height())])
            .unwrap();
    }
    let scene = checker.scene(&frames, &current).unwrap();
    // The pole survives in "near" and is opened away in "far".
    let pole_far = obstacle_mask(&checker.cameras()[1], std::slice::from_ref(&pole));
    assert!(
        !scene.cameras()[0].obstacle().is_empty(),
        "near camera keeps the pole"
    );
    let mut left = pole_far.clone();
    left.and_assign(scene.cameras()[1].obstacle());
    assert!(
        left.is_empty(),
        "far camera loses the pole to the opening: {left:?} of {pole_far:?} left, first {:?}",
        left.iter_ones().next()
    );
    // The removed pixels count as unseen there.
    let mut removed = pole_far.clone();
    removed.and_not_assign(scene.cameras()[1].robot());
    let mut covered = removed.clone();
    covered.and_not_assign(scene.cameras()[1].pseudo_or_unseen());
    assert!(
        covered.is_empty(),
        "removed pole pixels must count as unseen"
    );
    // The robot driving onto the pole: a collision (case c), not case a.
    let mut s = checker.scratch();
    let v = checker.check(&scene, &[0.6, 0.5, 0.0], &mut s).unwrap();
    assert_eq!((v.collision, v.case), (true, Some(Case::C)), "{v:?}");
    assert!(!checker.is_free(&scene, &[0.6, 0.5, 0.0], &mut s).unwrap());
}
