//! Renderer tests: projection agrees with the camera model; reference and current frames
//! differ exactly where objects were added; rendered objects stay inside the checker's
//! conservative silhouettes.

use super::*;
use argus_checker::camera::{Camera, Distortion, Intrinsics, NEAR_PLANE};
use argus_checker::geometry::{ConvexPiece, PlacedShape, Shape};
use argus_checker::silhouette::{LinkPiece, RobotGeometry};
use nalgebra::{Isometry3, Point3, Vector3};

fn cam(distortion: Option<Distortion>) -> Camera {
    let pose = Camera::pose_look_at([3.0, 0.5, 1.5], [0.0, 0.0, 0.5], [0.0, 0.0, 1.0]).unwrap();
    Camera::new("c", Intrinsics::centred(300.0, 320, 240), distortion, pose).unwrap()
}

fn object(shape: Shape, pose: Isometry3<f64>, color: [u8; 3]) -> RenderObject {
    let mut o = RenderObject::new(color);
    o.push_shape(&shape, &pose);
    o
}

#[test]
fn a_known_point_lands_where_the_camera_model_says() {
    let c = cam(None);
    let shape = Shape::Sphere { radius: 0.1 };
    let centre = Point3::new(0.2, -0.1, 0.6);
    let img = render_view(
        &c,
        &[object(
            shape,
            Isometry3::translation(centre.x, centre.y, centre.z),
            [200, 10, 10],
        )],
        [50, 50, 50],
    );
    let p = c.project(&centre).unwrap();
    assert_eq!(
        img.get_pixel(p.x.round() as u32, p.y.round() as u32).0,
        [200, 10, 10]
    );
    // A distorted camera puts it at the distorted position of that pixel.
    let d = cam(Some(Distortion::PlumbBob {
        k1: -0.25,
        k2: 0.05,
        p1: 0.001,
        p2: -0.001,
        k3: 0.0,
    }));
    let img = render_view(
        &d,
        &[object(
            Shape::Sphere { radius: 0.1 },
            Isometry3::translation(centre.x, centre.y, centre.z),
            [200, 10, 10],
        )],
        [50, 50, 50],
    );
    let pd = d.distorted_pixel(p.x, p.y);
    assert_eq!(
        img.get_pixel(pd.x.round() as u32, pd.y.round() as u32).0,
        [200, 10, 10]
    );
}

#[test]
fn reference_and_current_differ_exactly_where_objects_were_added() {
    let c = cam(None);
    let table = object(
        Shape::Box {
            size: Vector3::new(1.0, 1.0, 0.4),
        },
        Isometry3::translation(0.0, 0.0, 0.2),
        [100, 100, 100],
    );
    // Partly behind the table, partly above it.
    let added_shape = Shape::Cylinder {
        radius: 0.15,
        length: 0.9,
    };
    let added_pose = Isometry3::translation(-0.3, 0.2, 0.45);
    let added = object(added_shape.clone(), added_pose, [30, 60, 220]);
    let reference = render_view(&c, std::slice::from_ref(&table), [50, 50, 50]);
    let current = render_view(&c, &[table, added], [50, 50, 50]);
    let pieces: Vec<LinkPiece> = ConvexPiece::from_placed(&PlacedShape {
        shape: added_shape,
        origin: added_pose,
    })
    .unwrap()
    .into_iter()
    .map(|piece| LinkPiece { link: 0, piece })
    .collect();
    let g = RobotGeometry::from_pieces(pieces);
    let mut s = g.scratch();
    let (bound, _) = g.mask(&c, &[Isometry3::identity()], 0.5, &mut s);
    let mut changed = 0;
    for (x, y, p) in current.enumerate_pixels() {
        let differs = p.0 != reference.get_pixel(x, y).0;
        assert_eq!(
            differs,
            p.0 == [30, 60, 220],
            "pixel ({x},{y}) changed without the object there, or vice versa"
        );
        if differs {
            changed += 1;
            assert!(
                bound.get(x, y),
                "rendered object outside its conservative silhouette at ({x},{y})"
            );
        }
    }
    assert!(changed > 200);
    // The part behind the table is hidden: fewer pixels changed than the silhouette holds.
    assert!(changed < bound.count());
}

#[test]
fn noise_is_seeded() {
    let c = cam(None);
    let mut a = render_view(&c, &[], [100, 100, 100]);
    let mut b = a.clone();
    add_noise(&mut a, 3.0, 7);
    add_noise(&mut b, 3.0, 7);
    assert_eq!(a, b);
    let mut d = render_view(&c, &[], [100, 100, 100]);
    add_noise(&mut d, 3.0, 8);
    assert_ne!(a, d);
}

/// Skipping the back faces of convex runs changes no pixel: random primitives (overlapping,
/// some cameras inside one, some cut into one by the near plane), rendered with the runs
/// and with them forgotten.
#[test]
fn skipping_back_faces_of_convex_solids_changes_no_pixel() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let (mut differing, mut drawn, mut inside, mut near) = (0usize, 0usize, 0usize, 0usize);
    for case in 0..40 {
        let mut objects = Vec::new();
        for k in 0..rng.random_range(1..5) {
            let s = |rng: &mut rand_chacha::ChaCha8Rng| rng.random_range(0.05..0.5);
            let shape = match k % 4 {
                0 => Shape::Box {
                    size: Vector3::new(s(&mut rng), s(&mut rng), s(&mut rng)),
                },
                1 => Shape::Sphere {
                    radius: s(&mut rng),
                },
                2 => Shape::Cylinder {
                    radius: s(&mut rng),
                    length: s(&mut rng),
                },
                _ => Shape::Capsule {
                    radius: s(&mut rng),
                    length: s(&mut rng),
                },
            };
            let mut v = || rng.random_range(-0.6..0.6);
            let pose = Isometry3::new(
                Vector3::new(v(), v(), v() + 0.5),
                Vector3::new(v(), v(), v()),
            );
            objects.push(object(shape, pose, [40 * k as u8 + 10, 200, 30]));
        }
        // The first object's vertices' mean lies inside it.
        let first = objects[0].triangles();
        let centroid = first
            .iter()
            .flatten()
            .fold(Vector3::zeros(), |a, p| a + p.coords)
            / (3 * first.len()) as f64;
        let (eye, target) = match case % 5 {
            // Inside the first object.
            0 => {
                inside += 1;
                (centroid, Vector3::new(0.01, 0.02, 0.5))
            }
            // Just outside a vertex of it, looking at it: the near plane cuts it open.
            1 => {
                near += 1;
                let v = first[first.len() / 2][0].coords;
                let out = (v - centroid).normalize();
                (v + out * (NEAR_PLANE / 2.0), centroid)
            }
            _ => {
                let a = rng.random_range(0.0..std::f64::consts::TAU);
                let eye = Vector3::new(2.0 * a.cos(), 2.0 * a.sin(), rng.random_range(0.2..2.0));
                (eye, Vector3::new(0.01, 0.02, 0.5))
            }
        };
        let pose = Camera::pose_look_at(eye.into(), target.into(), [0.0, 0.0, 1.0]).unwrap();
        let c = Camera::new("c", Intrinsics::centred(250.0, 160, 120), None, pose).unwrap();
        let culled = render_view(&c, &objects, [50, 50, 50]);
        let objects: Vec<RenderObject> = objects
            .iter()
            .map(|o| {
                let mut plain = RenderObject::new(o.color());
                plain.push_triangles(o.triangles().iter().copied());
                plain
            })
            .collect();
        let all = render_view(&c, &objects, [50, 50, 50]);
        differing += culled
            .pixels()
            .zip(all.pixels())
            .filter(|(a, b)| a != b)
            .count();
        drawn += all.pixels().filter(|p| p.0 != [50, 50, 50]).count();
    }
    assert!(
        drawn > 50_000 && inside > 0 && near > 0,
        "{drawn} pixels drawn"
    );
    assert_eq!(differing, 0, "pixels differing, of {drawn} drawn");
}

/// An empty view is the background in every pixel, for every background and camera size
/// (the canvas fills one row and copies it).
#[test]
fn an_empty_view_is_the_background_everywhere() {
    for (w, h) in [(1u32, 1u32), (7, 3), (320, 240)] {
        let pose = Camera::pose_look_at([3.0, 0.5, 1.5], [0.0, 0.0, 0.5], [0.0, 0.0, 1.0]).unwrap();
        let c = Camera::new("c", Intrinsics::centred(300.0, w, h), None, pose).unwrap();
        for bg in [[0, 0, 0], [50, 60, 70], [255, 0, 1]] {
            let img = render_view(&c, &[], bg);
            assert_eq!(img.dimensions(), (w, h));
            assert!(img.pixels().all(|p| p.0 == bg), "{w}x{h} {bg:?}");
        }
    }
}
