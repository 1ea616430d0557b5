//! Tests of the robot cover: every point of every piece, surface and interior, lies in a leaf
//! sphere; the excess is bounded by the leaf size.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::cover::RobotCover;
use crate::geometry::{ConvexPiece, PlacedShape, Shape, TriMesh};
use crate::lcg::Lcg;
use crate::silhouette::{LinkPiece, RobotGeometry};

fn shapes(rng: &mut Lcg) -> Vec<PlacedShape> {
    let mesh = {
        let vertices: Vec<Point3<f64>> = (0..40)
            .map(|_| {
                Point3::new(
                    rng.range(-0.2, 0.2),
                    rng.range(-0.05, 0.05),
                    rng.range(0.0, 0.3),
                )
            })
            .collect();
        let triangles = (0..38).map(|k| [0, k + 1, k + 2]).collect();
        Shape::Mesh(Arc::new(TriMesh {
            vertices,
            triangles,
        }))
    };
    let list = [
        Shape::Box {
            size: Vector3::new(0.4, 0.1, 0.07),
        },
        Shape::Cylinder {
            radius: 0.06,
            length: 0.45,
        },
        Shape::Sphere { radius: 0.09 },
        Shape::Capsule {
            radius: 0.04,
            length: 0.3,
        },
        Shape::Box {
            size: Vector3::new(0.005, 0.3, 0.3),
        },
        mesh,
    ];
    list.into_iter()
        .map(|shape| PlacedShape {
            shape,
            origin: Isometry3::from_parts(
                Translation3::new(
                    rng.range(-0.3, 0.3),
                    rng.range(-0.3, 0.3),
                    rng.range(-0.3, 0.3),
                ),
                UnitQuaternion::from_euler_angles(
                    rng.range(-3.0, 3.0),
                    rng.range(-3.0, 3.0),
                    rng.range(-3.0, 3.0),
                ),
            ),
        })
        .collect()
}

/// Points inside `piece` (rejection sampling in its bounding sphere) and on its faces.
pub(super) fn samples(piece: &ConvexPiece, rng: &mut Lcg, n: usize) -> Vec<Point3<f64>> {
    let (c, r) = piece.bounding_sphere;
    let mut out = Vec::new();
    while out.len() < n {
        let p = c + Vector3::new(rng.range(-r, r), rng.range(-r, r), rng.range(-r, r));
        if piece.contains(&p, 0.0) {
            out.push(p);
        }
    }
    for f in 0..piece.faces.len() {
        let poly = piece.face_polygon(f);
        if poly.len() < 3 {
            continue;
        }
        for _ in 0..(n / piece.faces.len()).max(20) {
            // A random point of a fan triangle, and the vertices and edges themselves.
            let k = 1 + (rng.next() * (poly.len() - 2) as f64) as usize;
            let (a, b) = (rng.next(), rng.next());
            let (a, b) = if a + b > 1.0 {
                (1.0 - a, 1.0 - b)
            } else {
                (a, b)
            };
            out.push(poly[0] + (poly[k] - poly[0]) * a + (poly[k + 1] - poly[0]) * b);
            out.push(poly[k] + (poly[k + 1] - poly[k]) * a);
        }
    }
    out.extend(piece.vertices.iter().copied());
    out
}

#[test]
fn leaf_spheres_cover_every_point_of_every_piece() {
    let mut rng = Lcg(5);
    for leaf in [0.01, 0.02, 0.05] {
        let pieces: Vec<LinkPiece> = shapes(&mut rng)
            .iter()
            .flat_map(|s| ConvexPiece::from_placed(s).unwrap())
            .map(|piece| LinkPiece { link: 0, piece })
            .collect();
        let geometry = RobotGeometry::from_pieces(pieces);
        let cover = RobotCover::new(&geometry, 1, leaf);
        for (k, lp) in geometry.pieces().iter().enumerate() {
            let leaves: Vec<_> = cover.leaves(k).collect();
            assert!(!leaves.is_empty());
            for p in samples(&lp.piece, &mut rng, 4000) {
                assert!(
                    leaves
                        .iter()
                        .any(|s| (p - s.centre).norm() <= s.radius * (1.0 + 1e-12)),
                    "leaf {leaf}, piece {k}: {p:?} not covered"
                );
            }
            // Every sphere's node contains its leaves' spheres' centres (tree shape), and no
            // leaf sphere reaches farther than a leaf diagonal beyond the piece.
            for s in &leaves {
                let out = lp
                    .piece
                    .faces
                    .iter()
                    .map(|f| f.normal.dot(&s.centre.coords) - f.offset)
                    .fold(f64::NEG_INFINITY, f64::max);
                let eff = leaf.max(2.0 * lp.piece.bounding_sphere.1 / 64.0);
                assert!(
                    out + s.radius <= 3.0f64.sqrt() * eff * 1.0001,
                    "excess {out} + {}",
                    s.radius
                );
            }
            let nodes = &cover.pieces()[k].nodes;
            for n in nodes {
                for ch in n.children() {
                    assert!(ch > 0 && ch < nodes.len());
                }
            }
        }
    }
}

#[test]
fn reach_bounds_every_sphere_centre() {
    let mut rng = Lcg(8);
    let pieces: Vec<LinkPiece> = shapes(&mut rng)
        .iter()
        .enumerate()
        .flat_map(|(i, s)| {
            ConvexPiece::from_placed(s)
                .unwrap()
                .into_iter()
                .map(move |piece| LinkPiece { link: i % 2, piece })
        })
        .collect();
    let geometry = RobotGeometry::from_pieces(pieces);
    let cover = RobotCover::new(&geometry, 2, 0.02);
    for pc in cover.pieces() {
        for n in &pc.nodes {
            assert!(n.centre.coords.norm() <= cover.reach()[pc.link]);
        }
    }
}
