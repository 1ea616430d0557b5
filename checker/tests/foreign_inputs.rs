//! A scratch or scene made for another checker is handled: the scratch is replaced, the scene
//! refused with an error, never a panic or a wrong answer.

mod common;

use argus_checker::{CheckerConfig, CheckerError};
use common::*;

#[test]
fn foreign_scratch_is_replaced_and_foreign_scene_refused() {
    let small = planar_checker(
        vec![
            camera("a", [-4.0, 0.0, 2.0], [0.0, 0.0, 0.4], 80, 60, 65.0),
            camera("b", [0.0, -4.0, 2.0], [0.0, 0.0, 0.4], 80, 60, 65.0),
        ],
        CheckerConfig::default(),
    );
    let big = planar_checker(two_cameras(), CheckerConfig::default());
    let q = [0.0, 0.0, 0.0];
    let scene = big
        .scene_from_foreground(foreground(&big, &q, &[cube_at(0.6, 0.0, 0.15)]), &q)
        .unwrap();
    let mut foreign = small.scratch();
    let with_own = big
        .check(&scene, &[0.6, 0.0, 0.0], &mut big.scratch())
        .unwrap();
    let with_foreign = big.check(&scene, &[0.6, 0.0, 0.0], &mut foreign).unwrap();
    assert_eq!(with_own, with_foreign);
    let three = planar_checker(
        vec![
            camera("a", [-4.0, 0.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
            camera("b", [0.0, -4.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
            camera("c", [4.0, 0.0, 2.0], [0.0, 0.0, 0.4], 320, 240, 260.0),
        ],
        CheckerConfig::default(),
    );
    let e = three.is_free(&scene, &q, &mut three.scratch()).unwrap_err();
    assert!(
        matches!(
            e,
            CheckerError::CameraCountMismatch {
                given: 2,
                cameras: 3,
                ..
            }
        ),
        "{e}"
    );
    let e = small
        .check_motion(&scene, &q, &q, &mut small.scratch())
        .unwrap_err();
    assert!(matches!(e, CheckerError::ImageSize { .. }), "{e}");
}
