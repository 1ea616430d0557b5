//! How far a robot piece reaches from a camera among its points imaged in a pixel window.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::camera::Intrinsics;
use crate::geometry::{ConvexPiece, Edge};

/// One piece in a camera's optical frame (the camera at the origin), for [`far_in_window`].
#[derive(Clone, Debug, Default)]
pub struct OpticalPiece {
    vertices: Vec<Point3<f64>>,
    faces: Vec<(Vector3<f64>, f64)>,
}

impl OpticalPiece {
    /// Buffers for pieces of up to `vertices` vertices and `faces` faces.
    pub fn with_capacity(vertices: usize, faces: usize) -> Self {
        OpticalPiece {
            vertices: Vec::with_capacity(vertices),
            faces: Vec::with_capacity(faces),
        }
    }

    /// Loads `piece` moved by `optical_from_link` (into the camera's optical frame).
    pub fn load(&mut self, piece: &ConvexPiece, optical_from_link: &Isometry3<f64>) {
        self.vertices.clear();
        self.vertices
            .extend(piece.vertices.iter().map(|v| optical_from_link * v));
        self.faces.clear();
        self.faces.extend(piece.faces.iter().map(|f| {
            let n = optical_from_link.rotation * f.normal;
            (n, f.offset + n.dot(&optical_from_link.translation.vector))
        }));
    }
}

/// `d + slack` rounded up to an `f32` (a longer reach only makes the test more conservative).
pub fn reach_bound(d: f64, slack: f64) -> f32 {
    ((d + slack) * (1.0 + 1e-6)) as f32
}

/// An upper bound of the distance from the origin over the points of `piece` (optical frame)
/// imaged in the window `[u0, u1] × [v0, v1]`; `−∞` when there are none. The points form a
/// convex polytope (the piece cut by the window's pyramid), and distance is convex, so the
/// maximum is at one of its vertices: a vertex of the piece inside the pyramid, a piece edge
/// crossing a side plane of the pyramid, or a corner ray of the window leaving the piece. All
/// three kinds are tried (`edges`: the piece's edges) with lenient inside tests (extra candidates only raise the bound).
pub fn far_in_window(piece: &OpticalPiece, edges: &[Edge], k: &Intrinsics, w: [f64; 4]) -> f64 {
    let [u0, u1, v0, v1] = w;
    // Side planes a · p >= 0 of the pyramid.
    let planes = [
        Vector3::new(k.fx, 0.0, -(u0 - k.cx)),
        Vector3::new(-k.fx, 0.0, u1 - k.cx),
        Vector3::new(0.0, k.fy, -(v0 - k.cy)),
        Vector3::new(0.0, -k.fy, v1 - k.cy),
    ];
    let tol = |p: &Point3<f64>| -1e-9 * (k.fx + k.fy) * (1.0 + p.coords.norm());
    let inside = |p: &Point3<f64>, skip: usize| {
        planes
            .iter()
            .enumerate()
            .all(|(i, a)| i == skip || a.dot(&p.coords) >= tol(p))
    };
    let mut best = f64::NEG_INFINITY;
    for v in &piece.vertices {
        if inside(v, usize::MAX) {
            best = best.max(v.coords.norm());
        }
    }
    for e in edges {
        let (p, q) = (
            piece.vertices[e.v[0] as usize],
            piece.vertices[e.v[1] as usize],
        );
        for (pl, a) in planes.iter().enumerate() {
            let (sp, sq) = (a.dot(&p.coords), a.dot(&q.coords));
            if (sp >= 0.0) == (sq >= 0.0) {
                continue;
            }
            let x = p + (q - p) * (sp / (sp - sq));
            if inside(&x, pl) {
                best = best.max(x.coords.norm());
            }
        }
    }
    for (u, v) in [(u0, v0), (u1, v0), (u1, v1), (u0, v1)] {
        let d = Vector3::new((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
        for (n, o) in &piece.faces {
            let nd = n.dot(&d);
            if nd > 1e-300 {
                hi = hi.min(o / nd);
            } else if nd < -1e-300 {
                lo = lo.max(o / nd);
            } else if *o < 0.0 {
                hi = f64::NEG_INFINITY;
            }
        }
        if hi.is_finite() && hi >= lo - 1e-9 * (1.0 + hi.abs()) {
            best = best.max(hi * d.norm());
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{PlacedShape, Shape};
    use rand::{RngExt, SeedableRng};

    /// On a dense grid of rays across random windows, no ray leaves a random piece beyond the
    /// window bound, and the farthest comes within 5 mm of it (the bound is the maximum, not
    /// just an upper limit).
    #[test]
    fn far_in_window_bounds_every_point_imaged_in_the_window() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let k = Intrinsics {
            fx: 300.0,
            fy: 320.0,
            cx: 80.0,
            cy: 60.0,
            width: 160,
            height: 120,
        };
        let (mut windows, mut tight) = (0, 0);
        for _ in 0..300 {
            let shape = match rng.random_range(0..3) {
                0 => Shape::Box {
                    size: nalgebra::Vector3::new(
                        rng.random_range(0.05..0.4),
                        rng.random_range(0.05..0.4),
                        rng.random_range(0.05..0.4),
                    ),
                },
                1 => Shape::Cylinder {
                    radius: rng.random_range(0.03..0.2),
                    length: rng.random_range(0.05..0.5),
                },
                _ => Shape::Capsule {
                    radius: rng.random_range(0.03..0.15),
                    length: rng.random_range(0.05..0.4),
                },
            };
            let origin = Isometry3::new(
                Vector3::new(
                    rng.random_range(-0.4..0.4),
                    rng.random_range(-0.3..0.3),
                    rng.random_range(1.0..3.0),
                ),
                Vector3::new(
                    rng.random_range(-2.0..2.0),
                    rng.random_range(-2.0..2.0),
                    rng.random_range(-2.0..2.0),
                ),
            );
            let piece = ConvexPiece::from_placed(&PlacedShape { shape, origin })
                .unwrap()
                .remove(0);
            let mut optical = OpticalPiece::with_capacity(0, 0);
            optical.load(&piece, &Isometry3::identity());
            // Windows around the image of a random point near the piece.
            let c = piece.bounding_sphere.0
                + Vector3::new(
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.2..0.2),
                );
            let (u, v) = (k.fx * c.x / c.z + k.cx, k.fy * c.y / c.z + k.cy);
            let (hu, hv) = (rng.random_range(0.5..6.0), rng.random_range(0.5..3.0));
            let w = [u - hu, u + hu, v - hv, v + hv];
            let bound = far_in_window(&optical, &piece.edges, &k, w);
            // Independent reference: a dense grid of rays across the window, each leaving the
            // piece at its farthest point on that ray (exit by the face planes).
            let mut best = f64::NEG_INFINITY;
            const G: usize = 48;
            for i in 0..=G {
                for j in 0..=G {
                    let pu = w[0] + (w[1] - w[0]) * i as f64 / G as f64;
                    let pv = w[2] + (w[3] - w[2]) * j as f64 / G as f64;
                    let d = Vector3::new((pu - k.cx) / k.fx, (pv - k.cy) / k.fy, 1.0);
                    let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
                    for f in &piece.faces {
                        let nd = f.normal.dot(&d);
                        if nd > 0.0 {
                            hi = hi.min(f.offset / nd);
                        } else if nd < 0.0 {
                            lo = lo.max(f.offset / nd);
                        }
                    }
                    if lo <= hi {
                        let p = d * hi;
                        let dist = p.norm();
                        assert!(dist <= bound + 1e-9, "point at {dist} beyond bound {bound}");
                        best = best.max(dist);
                    }
                }
            }
            if best > f64::NEG_INFINITY {
                windows += 1;
                tight += usize::from(best >= bound - 0.005);
            }
        }
        println!("{tight} of {windows} windows whose densest ray reaches within 5 mm of the bound");
        assert!(
            windows > 30 && tight * 100 >= windows * 95,
            "{tight}/{windows}"
        );
    }
}
