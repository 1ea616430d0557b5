//! The hidden-depth bound against the exact point test, on random static objects and cameras.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};
use rand::{RngExt, SeedableRng};

use super::*;
use crate::camera::{Camera, Intrinsics};
use crate::geometry::TriMesh;

pub(super) fn camera(position: [f64; 3], target: [f64; 3], w: u32, h: u32, f: f64) -> Camera {
    let pose = Camera::pose_look_at(position, target, [0.0, 0.0, 1.0]).unwrap();
    let k = Intrinsics {
        fx: f,
        fy: f * 1.1,
        cx: (w as f64 - 1.0) / 2.0 + 3.0,
        cy: (h as f64 - 1.0) / 2.0 - 2.0,
        width: w,
        height: h,
    };
    Camera::new("cam", k, None, pose).unwrap()
}

pub(super) fn random_shape(rng: &mut impl RngExt) -> PlacedShape {
    let s = |rng: &mut dyn FnMut() -> f64| 0.05 + 0.4 * rng();
    let mut u = || rng.random_range(0.0..1.0);
    let shape = match (u() * 5.0) as usize {
        0 => Shape::Box {
            size: Vector3::new(s(&mut u), s(&mut u), s(&mut u)),
        },
        1 => Shape::Sphere {
            radius: s(&mut u) / 2.0,
        },
        2 => Shape::Cylinder {
            radius: s(&mut u) / 2.0,
            length: s(&mut u),
        },
        3 => Shape::Capsule {
            radius: s(&mut u) / 3.0,
            length: s(&mut u),
        },
        _ => {
            // A non-convex mesh: an L of two boxes' corners.
            let mut vertices = Vec::new();
            for (ox, sx, sz) in [(0.0, 0.3, 0.1), (0.0, 0.1, 0.3)] {
                for k in 0..8 {
                    vertices.push(Point3::new(
                        ox + if k & 1 == 0 { 0.0 } else { sx },
                        if k & 2 == 0 { 0.0 } else { 0.2 },
                        if k & 4 == 0 { 0.0 } else { sz },
                    ));
                }
            }
            let triangles = vec![[0, 1, 2], [8, 9, 10]];
            Shape::Mesh(Arc::new(TriMesh {
                vertices,
                triangles,
            }))
        }
    };
    let origin = Isometry3::new(
        Vector3::new(u() - 0.5, u() - 0.5, u() * 0.8),
        Vector3::new(u() * 2.0 - 1.0, u() * 2.0 - 1.0, u() * 2.0 - 1.0),
    );
    PlacedShape { shape, origin }
}

/// A sample point that a camera images.
pub(super) struct InView {
    pub(super) x: Point3<f64>,
    /// Its image.
    pub(super) image: nalgebra::Point2<f64>,
    /// The pixel nearest to its image.
    pub(super) pixel: (u32, u32),
}

/// A random point of the region around the objects that `cam` images (`None`: behind the
/// camera or outside the image).
pub(super) fn point_in_view(rng: &mut impl RngExt, cam: &Camera) -> Option<InView> {
    let x = Point3::new(
        rng.random_range(-1.2..1.2),
        rng.random_range(-1.2..1.2),
        rng.random_range(-0.4..1.6),
    );
    let image = cam.project(&x)?;
    let (u, v) = (image.x.round(), image.y.round());
    (u >= 0.0 && v >= 0.0 && u < cam.width() as f64 && v < cam.height() as f64).then_some(InView {
        x,
        image,
        pixel: (u as u32, v as u32),
    })
}

/// Every point the exact test calls hidden (and not solid) lies at least the bound away from
/// the camera, in the pixel it projects to; and the bound is not vacuous: most visible points
/// in front of static geometry are nearer than it.
#[test]
fn the_bound_holds_for_every_hidden_point_and_is_tight_in_front() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let (mut hidden, mut visible_in_front, mut in_front_cleared) = (0usize, 0usize, 0usize);
    for case in 0..24 {
        let n = rng.random_range(1..=3);
        let shapes: Vec<PlacedShape> = (0..n).map(|_| random_shape(&mut rng)).collect();
        let statics = StaticGeometry::new(&shapes).unwrap();
        let a = rng.random_range(0.0..std::f64::consts::TAU);
        let cam = camera(
            [2.5 * a.cos(), 2.5 * a.sin(), rng.random_range(0.5..2.5)],
            [0.0, 0.0, 0.3],
            96,
            72,
            rng.random_range(60.0..140.0),
        );
        let Some(bound) = statics.hidden_depth(&cam) else {
            continue;
        };
        let c = cam.center();
        for _ in 0..6000 {
            let Some(InView {
                x, pixel: (u, v), ..
            }) = point_in_view(&mut rng, &cam)
            else {
                continue;
            };
            let d = (x - c).norm();
            let b = f64::from(bound.get(u, v));
            if statics.hides(&c, &x) {
                if statics.is_solid(&x) {
                    continue;
                }
                hidden += 1;
                assert!(
                    b <= d,
                    "case {case}: hidden point {x:?} at {d} m, bound {b} m"
                );
            } else if !statics.is_solid(&x) && statics.hides(&c, &(c + (x - c) * 3.0)) {
                // In front of static geometry: its ray goes on to meet it.
                visible_in_front += 1;
                in_front_cleared += usize::from(b > d);
            }
        }
    }
    println!(
        "{hidden} hidden points bounded; {in_front_cleared}/{visible_in_front} visible ones in front of static geometry nearer than the bound"
    );
    assert!(hidden > 2000, "{hidden}");
    assert!(
        in_front_cleared * 100 >= visible_in_front * 95,
        "{in_front_cleared}/{visible_in_front}"
    );
}

/// The fast path for pixels inside a face's image (module `interior`) against clipping every
/// pixel (the reference): on random static objects and cameras — some of them close, so that
/// faces reach the camera plane — its bound is never above the reference's, never more than
/// 3 µm below it, and finite on exactly the same pixels.
#[test]
fn the_interior_fast_path_is_the_clipped_bound_or_below_it_by_microns() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    let (mut finite, mut lowered) = (0usize, 0usize);
    for case in 0..60 {
        let n = rng.random_range(1..=3);
        let mut shapes: Vec<PlacedShape> = (0..n).map(|_| random_shape(&mut rng)).collect();
        let a = rng.random_range(0.0..std::f64::consts::TAU);
        let r = if case % 4 == 0 { 0.6 } else { 2.5 };
        let (eye, target) = if case % 6 == 5 {
            // Head-on to a box's back face, whose plane's nearest point is in view.
            shapes = vec![PlacedShape {
                shape: Shape::Box {
                    size: Vector3::new(0.4, 0.5, 0.6),
                },
                origin: Isometry3::translation(0.0, 0.0, 0.3),
            }];
            ([2.0, 0.01 * a.cos(), 0.3 + 0.01 * a.sin()], [0.0, 0.0, 0.3])
        } else {
            (
                [r * a.cos(), r * a.sin(), rng.random_range(0.2..2.0)],
                [0.0, 0.0, 0.3],
            )
        };
        let statics = StaticGeometry::new(&shapes).unwrap();
        let cam = camera(eye, target, 96, 72, rng.random_range(60.0..140.0));
        let clip = build::hidden_depth_with(&statics, &cam, build::Path::Clip);
        let fast = build::hidden_depth_with(&statics, &cam, build::Path::Fast);
        let (Some(clip), Some(fast)) = (&clip, &fast) else {
            assert_eq!(clip.is_some(), fast.is_some(), "case {case}");
            continue;
        };
        for y in 0..72 {
            for x in 0..96 {
                let (c, f) = (clip.get(x, y), fast.get(x, y));
                assert!(f <= c, "case {case} ({x}, {y}): fast {f} above clipped {c}");
                if c.is_finite() {
                    finite += 1;
                    lowered += usize::from(f < c);
                    assert!(
                        f64::from(c) - f64::from(f) <= 3e-6,
                        "case {case} ({x}, {y}): fast {f}, clipped {c}"
                    );
                } else {
                    assert!(
                        f.is_infinite(),
                        "case {case} ({x}, {y}): fast {f}, clipped {c}"
                    );
                }
            }
        }
    }
    println!("{lowered} of {finite} bounded pixels by the fast path");
    // The fast path ran: its extra micron shows on the pixels inside faces' images (a
    // quarter and more of these small objects' pixels; the rest are on their outlines).
    assert!(
        finite > 20_000 && lowered * 4 > finite,
        "{lowered} of {finite}"
    );
}

/// A point on the back face of a box, straight behind its front face, is hidden and on the
/// bound; one just in front of the box is seen and nearer than the bound.
#[test]
fn a_box_hides_what_is_behind_its_back_face() {
    let table = PlacedShape {
        shape: Shape::Box {
            size: Vector3::new(0.6, 1.2, 0.7),
        },
        origin: Isometry3::translation(0.5, 0.0, 0.35),
    };
    let statics = StaticGeometry::new(&[table]).unwrap();
    let cam = camera([3.0, 0.0, 0.35], [0.0, 0.0, 0.35], 128, 96, 100.0);
    let bound = statics.hidden_depth(&cam).unwrap();
    let c = cam.center();
    let behind = Point3::new(0.19, 0.0, 0.35);
    let front = Point3::new(0.81, 0.0, 0.35);
    assert!(statics.hides(&c, &behind) && !statics.hides(&c, &front));
    let px = cam.project(&behind).unwrap();
    let b = f64::from(bound.get(px.x.round() as u32, px.y.round() as u32));
    // The back face is 2.8 m away along the axis; the bound is within a few mm of that.
    assert!(b <= 2.8 && b > 2.79, "{b}");
    assert!(b > (front - c).norm());
}

/// A camera inside a static object sees nothing beyond it: every pixel is bounded by the exit.
#[test]
fn a_camera_inside_static_geometry_is_bounded_everywhere() {
    let room = PlacedShape {
        shape: Shape::Sphere { radius: 10.0 },
        origin: Isometry3::identity(),
    };
    let statics = StaticGeometry::new(&[room]).unwrap();
    let cam = camera([1.0, 0.5, 0.5], [0.0, 0.0, 0.0], 40, 30, 30.0);
    let bound = statics.hidden_depth(&cam).unwrap();
    for y in 0..30 {
        for x in 0..40 {
            assert!(bound.get(x, y) < 12.0);
        }
    }
}

/// Large static objects reaching behind the camera plane (a camera above a wide bench): faces
/// cut by the camera plane keep every part in front of it (a crossing vertex rounded to a
/// tiny negative depth once made a band of pixels unbounded).
#[test]
fn faces_crossing_the_camera_plane_keep_their_bound() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
    let mut hidden = 0usize;
    for case in 0..40 {
        let size = Vector3::new(
            rng.random_range(2.0..5.0),
            rng.random_range(2.0..5.0),
            rng.random_range(0.05..0.3),
        );
        let (centre, yaw) = (
            Vector3::new(
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
                rng.random_range(0.5..0.9),
            ),
            rng.random_range(-1.0..1.0),
        );
        let origin = Isometry3::new(centre, Vector3::new(0.0, 0.0, yaw));
        let bench = PlacedShape {
            shape: Shape::Box { size },
            origin,
        };
        let statics = StaticGeometry::new(&[bench]).unwrap();
        let eye = [
            rng.random_range(-0.5..0.5),
            rng.random_range(-0.5..0.5),
            centre.z + rng.random_range(0.6..1.5),
        ];
        let look = [
            eye[0] + rng.random_range(-1.5..1.5),
            eye[1] + rng.random_range(-1.5..1.5),
            0.0,
        ];
        let cam = camera(eye, look, 160, 120, 130.0);
        let bound = statics.hidden_depth(&cam).unwrap();
        let c = cam.center();
        let bottom = centre.z - size.z / 2.0;
        for _ in 0..20000 {
            // Under the bench, where every point is hidden from the camera above it.
            let local = Vector3::new(
                rng.random_range(-0.5..0.5) * size.x,
                rng.random_range(-0.5..0.5) * size.y,
                0.0,
            );
            let mut x = origin * Point3::from(local);
            x.z = rng.random_range(0.0..bottom - 0.01);
            let Some(px) = cam.project(&x) else {
                continue;
            };
            let (u, v) = (px.x.round(), px.y.round());
            if !(u >= 0.0 && v >= 0.0 && u < 160.0 && v < 120.0) {
                continue;
            }
            if statics.hides(&c, &x) {
                hidden += 1;
                let b = f64::from(bound.get(u as u32, v as u32));
                assert!(b <= (x - c).norm(), "case {case}: {x:?} bound {b}");
            }
        }
    }
    assert!(hidden > 100_000, "{hidden}");
}

#[test]
fn a_mesh_is_solid_nowhere_even_inside_its_hull() {
    // An L-shaped prism: its convex hull covers the empty corner, where an obstacle fits.
    let l = [
        [0.0, 0.0],
        [1.0, 0.0],
        [1.0, 0.2],
        [0.2, 0.2],
        [0.2, 1.0],
        [0.0, 1.0],
    ];
    let mut vertices = Vec::new();
    for z in [0.0, 0.5] {
        vertices.extend(l.iter().map(|p| Point3::new(p[0], p[1], z)));
    }
    // Side quads and fan-triangulated caps (the cap of an L from its reflex corner 3).
    let mut triangles = Vec::new();
    for k in 0..6u32 {
        let n = (k + 1) % 6;
        triangles.push([k, n, n + 6]);
        triangles.push([k, n + 6, k + 6]);
    }
    for [a, b, c] in [[3u32, 4, 5], [3, 5, 0], [3, 0, 1], [3, 1, 2]] {
        triangles.push([a, c, b]);
        triangles.push([a + 6, b + 6, c + 6]);
    }
    let mesh = PlacedShape {
        shape: Shape::Mesh(Arc::new(TriMesh {
            vertices,
            triangles,
        })),
        origin: Isometry3::identity(),
    };
    let boxed = PlacedShape {
        shape: Shape::Box {
            size: Vector3::new(0.2, 0.2, 0.2),
        },
        origin: Isometry3::translation(3.0, 0.0, 0.1),
    };
    let statics = StaticGeometry::new(&[mesh, boxed]).unwrap();
    // In the empty corner (inside the hull, outside the mesh), in the mesh's material, in
    // the box.
    assert!(!statics.is_solid(&Point3::new(0.4, 0.4, 0.25)));
    assert!(!statics.is_solid(&Point3::new(0.1, 0.5, 0.25)));
    assert!(statics.is_solid(&Point3::new(3.0, 0.0, 0.1)));
    // Hiding still counts the mesh by its hull: more hidden, never less.
    assert!(statics.hides(&Point3::new(0.4, 0.4, 5.0), &Point3::new(0.4, 0.4, -1.0)));
}
