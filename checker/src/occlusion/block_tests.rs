//! The block bound against the per-pixel bound it must stay under, and against the exact
//! point test, on random static objects and cameras.

use nalgebra::{Isometry3, Point3, Vector3};
use rand::{RngExt, SeedableRng};

use super::tests::{InView, camera, point_in_view, random_shape};
use super::*;
use crate::silhouette::ROI_BLOCK;

/// Random static objects and a camera looking at them: far, close (faces reaching the camera
/// plane), or inside a large object.
fn random_case(rng: &mut impl RngExt, case: usize) -> (StaticGeometry, Camera, bool) {
    let n = rng.random_range(1..=3);
    let mut shapes: Vec<PlacedShape> = (0..n).map(|_| random_shape(rng)).collect();
    let a = rng.random_range(0.0..std::f64::consts::TAU);
    let r = if case.is_multiple_of(4) { 0.6 } else { 2.5 };
    if case % 9 == 8 {
        // A camera inside a large sphere or cylinder: rim blocks see only its entry.
        shapes.push(PlacedShape {
            shape: if case.is_multiple_of(2) {
                Shape::Sphere { radius: 4.0 }
            } else {
                Shape::Cylinder {
                    radius: 4.0,
                    length: 8.0,
                }
            },
            origin: Isometry3::translation(0.3, -0.2, 0.1),
        });
    }
    let boxes_only = shapes.iter().all(|s| matches!(s.shape, Shape::Box { .. }));
    let statics = StaticGeometry::new(&shapes).unwrap();
    // 100 × 72: the last block column and row are cut by the image's edge.
    let cam = camera(
        [r * a.cos(), r * a.sin(), rng.random_range(0.2..2.0)],
        [0.0, 0.0, 0.3],
        100,
        72,
        rng.random_range(60.0..140.0),
    );
    (statics, cam, boxes_only)
}

/// The least pixel bound of block `(bx, by)` (cut by the image's edge).
fn least_in_block(pixels: &HiddenDepth, bx: u32, by: u32) -> f32 {
    let rows = by * ROI_BLOCK..((by + 1) * ROI_BLOCK).min(pixels.height());
    let columns = bx * ROI_BLOCK..((bx + 1) * ROI_BLOCK).min(pixels.width());
    rows.flat_map(|y| columns.clone().map(move |x| pixels.get(x, y)))
        .fold(f32::INFINITY, f32::min)
}

/// Every block's bound is at or below every pixel bound in it (both pixel paths), so a test
/// of a rectangle by blocks never clears what the pixels would not; and it is within 5 µm of
/// the least of them (the same distance in exact arithmetic, rims included), on boxes alone
/// and on rounded objects and meshes.
#[test]
fn block_bounds_are_at_or_below_every_pixel_bound_in_the_block() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
    let (mut finite, mut box_blocks, mut unbounded_pixels) = (0usize, 0usize, 0usize);
    for case in 0..160 {
        let (statics, cam, boxes_only) = random_case(&mut rng, case);
        let blocks = statics.hidden_blocks(&cam);
        for path in [build::Path::Clip, build::Path::Fast] {
            let pixels = build::hidden_depth_with(&statics, &cam, path);
            let (Some(blocks), Some(pixels)) = (&blocks, &pixels) else {
                // Nothing hidden per pixel may still leave a sliver per block, never the
                // other way round.
                assert!(pixels.is_none(), "case {case}: pixels bounded, blocks not");
                continue;
            };
            let (nx, ny) = blocks.block_counts();
            assert_eq!((nx, ny), (7, 5));
            for by in 0..ny {
                for bx in 0..nx {
                    let least = least_in_block(pixels, bx, by);
                    let b = blocks.get(bx, by);
                    assert!(
                        b <= least,
                        "case {case} {path:?} block ({bx}, {by}): {b} above pixel {least}"
                    );
                    if least.is_finite() {
                        finite += 1;
                        box_blocks += usize::from(boxes_only);
                        assert!(
                            f64::from(least) - f64::from(b) <= 5e-6,
                            "case {case} {path:?} block ({bx}, {by}): {b}, pixels {least}"
                        );
                    } else {
                        unbounded_pixels += usize::from(b.is_finite());
                    }
                }
            }
            // The same lookups as the per-pixel bound's own blocks, or below them.
            let own = pixels.block_bounds();
            for _ in 0..200 {
                let (u0, v0) = (
                    rng.random_range(-20.0..110.0),
                    rng.random_range(-20.0..80.0),
                );
                let (u1, v1) = (
                    u0 + rng.random_range(0.0..60.0),
                    v0 + rng.random_range(0.0..40.0),
                );
                assert!(blocks.min_in_rect(u0, v0, u1, v1) <= own.min_in_rect(u0, v0, u1, v1));
            }
        }
    }
    println!(
        "{finite} bounded blocks, {box_blocks} among boxes alone; {unbounded_pixels} bounded blocks of unbounded pixels"
    );
    assert!(finite > 2500 && box_blocks > 100, "{finite} {box_blocks}");
}

/// Every point the exact test calls hidden (and not solid) lies at least its pixel's block
/// bound away from the camera; and the bound is not vacuous: most visible points in front of
/// static geometry are nearer than it.
#[test]
fn the_block_bound_holds_for_every_hidden_point() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
    let (mut hidden, mut in_front, mut cleared) = (0usize, 0usize, 0usize);
    for case in 0..60 {
        let (statics, cam, _) = random_case(&mut rng, case);
        let Some(blocks) = statics.hidden_blocks(&cam) else {
            continue;
        };
        let c = cam.center();
        for _ in 0..4000 {
            let Some(InView {
                x,
                image: px,
                pixel: (u, v),
            }) = point_in_view(&mut rng, &cam)
            else {
                continue;
            };
            let d = (x - c).norm();
            let b = f64::from(blocks.at_pixel(u, v));
            // The block of the pixel a point images in, whatever its rounding: the point's
            // rectangle of a pixel's width.
            let r = f64::from(blocks.min_in_rect(px.x - 0.5, px.y - 0.5, px.x + 0.5, px.y + 0.5));
            if statics.hides(&c, &x) {
                if statics.is_solid(&x) {
                    continue;
                }
                hidden += 1;
                assert!(
                    b <= d && r <= d,
                    "case {case}: hidden {x:?} at {d} m, bound {b} m"
                );
            } else if !statics.is_solid(&x) && statics.hides(&c, &(c + (x - c) * 3.0)) {
                in_front += 1;
                cleared += usize::from(b > d);
            }
        }
    }
    println!("{hidden} hidden points bounded; {cleared}/{in_front} in front nearer than the bound");
    assert!(hidden > 2000, "{hidden}");
    assert!(cleared * 100 >= in_front * 80, "{cleared}/{in_front}");
}

/// A box seen head-on: the block of a point just behind it is bounded by the least pixel
/// bound of the block (a few µm below it), which the point lies beyond; the blocks beside
/// the box are unbounded.
#[test]
fn a_box_bounds_its_blocks_by_its_back_faces() {
    let table = PlacedShape {
        shape: Shape::Box {
            size: Vector3::new(0.6, 1.2, 0.7),
        },
        origin: Isometry3::translation(0.5, 0.0, 0.35),
    };
    let statics = StaticGeometry::new(&[table]).unwrap();
    let cam = camera([3.0, 0.0, 0.35], [0.0, 0.0, 0.35], 128, 96, 100.0);
    let blocks = statics.hidden_blocks(&cam).unwrap();
    let pixels = statics.hidden_depth(&cam).unwrap();
    let behind = Point3::new(0.19, 0.0, 0.35);
    let px = cam.project(&behind).unwrap();
    let (u, v) = (px.x.round() as u32, px.y.round() as u32);
    let (bx, by) = (u / ROI_BLOCK, v / ROI_BLOCK);
    let least = least_in_block(&pixels, bx, by);
    let b = blocks.at_pixel(u, v);
    assert!(b <= least && f64::from(least - b) < 5e-6, "{b} {least}");
    assert!(
        f64::from(b) > 2.2 && f64::from(b) < (behind - cam.center()).norm(),
        "{b}"
    );
    // The table images within 24 pixels of the centre column: the first block column and
    // the last are clear of it.
    assert!((0..6).all(|by| blocks.get(0, by).is_infinite() && blocks.get(7, by).is_infinite()));
}
