//! Reference bands built apart from the checker (in parallel, say) install only on a camera
//! of their size, and give the same foregrounds as `set_reference`.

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
        matches!(&e, CheckerError::ImageSize { camera, .. } if camera == "b"),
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
