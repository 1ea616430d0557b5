//! The warning about cameras whose view the static objects hide for the most part.

mod common;

use argus_checker::geometry::{PlacedShape, Shape};
use argus_checker::{CheckerConfig, Warning};
use common::*;
use nalgebra::{Isometry3, Point3, Vector3};

/// Whether a sample point, at its nearest pixel, counts as hidden.
type Hidden<'a> = dyn Fn(&Point3<f64>, (u32, u32)) -> bool + 'a;

/// The fraction of the box's sample points camera `k` sees past the statics, a point counting
/// as hidden where `hidden` says so.
fn fraction(ch: &argus_checker::Checker, k: usize, hidden: &Hidden<'_>) -> f64 {
    ch.cameras()[k]
        .workspace_view_where(ch.workspace(), &|p, px| !hidden(p, px))
        .fraction_seen
}

/// A wall just in front of one camera blinds it (warned), and not the other; a wall hiding
/// half of a camera's view is counted exactly (by the ray test), as by the bound per pixel,
/// and the block bound alone would count more hidden (it only decides which points need
/// the ray test).
#[test]
fn a_camera_behind_a_wall_is_warned_about_and_counted_exactly() {
    let wall = |x: f64, y_half: f64| PlacedShape {
        shape: Shape::Box {
            size: Vector3::new(0.05, 2.0 * y_half, 6.0),
        },
        origin: Isometry3::translation(x, y_half - 3.0, 2.0),
    };
    // In front of cam0 (at x = −4), covering its whole view.
    let blind = planar_checker(two_cameras(), CheckerConfig::default())
        .with_static_geometry(&[wall(-3.6, 3.0)])
        .unwrap();
    let warned = |ch: &argus_checker::Checker| -> Vec<(String, f64)> {
        ch.static_view_warnings()
            .into_iter()
            .filter_map(|w| match w {
                Warning::HiddenByStatics { camera, fraction } => Some((camera, fraction)),
                _ => None,
            })
            .collect()
    };
    let w = warned(&blind);
    assert!(w.len() == 1 && w[0].0 == "cam0" && w[0].1 < 0.05, "{w:?}");
    // Half: the wall covers y < 0 only (not warned); 6 cm more, and 12 cm past the axis it
    // hides nine tenths (warned).
    for (y_half, warn) in [(1.5, false), (1.56, true)] {
        let half = planar_checker(two_cameras(), CheckerConfig::default())
            .with_static_geometry(&[wall(-3.6, y_half)])
            .unwrap();
        let eye = half.cameras()[0].center();
        let statics = half.static_geometry();
        let exact = fraction(&half, 0, &|p, _| {
            statics.hides(&eye, p) && !statics.is_solid(p)
        });
        let pixels = half.hidden_depth(0).unwrap();
        let per_pixel = fraction(&half, 0, &|p, (u, v)| {
            (p - eye).norm() >= f64::from(pixels.get(u, v))
        });
        let blocks = half.hidden_blocks(0).unwrap();
        let per_block = fraction(&half, 0, &|p, (u, v)| {
            (p - eye).norm() >= f64::from(blocks.at_pixel(u, v))
        });
        println!("seen: exact {exact:.4}, per pixel {per_pixel:.4}, per block {per_block:.4}");
        assert!(per_block < per_pixel - 0.02 && per_pixel <= exact);
        let w = warned(&half);
        assert_eq!(
            w.iter().find(|(c, _)| c == "cam0").map(|(_, f)| *f),
            warn.then_some(exact),
            "{w:?}"
        );
        assert_eq!(warn, exact < argus_checker::STATIC_VIEW_WARNING);
    }
}
