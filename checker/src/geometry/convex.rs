//! Convex polytopes that contain a shape: what the silhouette rasterizer projects.
//!
//! Every shape becomes one or more [`ConvexPiece`]s that *contain* it (circumscribed, never
//! inscribed): boxes exactly, cylinders as prisms over a circumscribed polygon, spheres and
//! capsules as hulls of circumscribed icospheres, meshes as their convex hull (a large hull as
//! an outer polytope of it with a bounded number of vertices, see `bounded`). Containment
//! is what makes every silhouette downstream conservative.

use std::sync::OnceLock;

use nalgebra::{Isometry3, Point3, Vector3};

use super::shape::{PlacedShape, Shape};
use crate::{CheckerError, Result};

pub(super) mod bounded;

/// Sides of the polygon circumscribing a cylinder's circle.
pub(super) const CYLINDER_SIDES: usize = 12;

/// One face plane of a piece: `normal · x <= offset` inside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Face {
    /// Outward unit normal.
    pub normal: Vector3<f64>,
    /// Plane offset.
    pub offset: f64,
}

/// One edge of a piece with the two faces it separates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    /// Vertex indices.
    pub v: [u16; 2],
    /// Face indices on either side.
    pub f: [u16; 2],
}

/// A convex polytope in its owner's frame (a link frame or the world), with its face planes and
/// edge adjacency (silhouettes use only the vertices: the projection is their 2-D hull).
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexPiece {
    /// Vertices.
    pub vertices: Vec<Point3<f64>>,
    /// Face planes.
    pub faces: Vec<Face>,
    /// Edges with adjacent faces.
    pub edges: Vec<Edge>,
    /// Centre and radius of a sphere containing every vertex.
    pub bounding_sphere: (Point3<f64>, f64),
}

impl ConvexPiece {
    /// The pieces that together contain `placed` (in the parent frame of `placed.origin`); a
    /// mesh with a large hull as a bounded outer polytope of it (module `bounded`), for queries
    /// whose cost grows with the vertices.
    pub fn from_placed(placed: &PlacedShape) -> Result<Vec<ConvexPiece>> {
        Self::from_placed_with(placed, true)
    }

    /// [`ConvexPiece::from_placed`] with a mesh's exact convex hull whatever its size: for what
    /// must not grow beyond the hull (the robot image the scene masks obstacles with, static
    /// objects' solids).
    pub fn from_placed_exact(placed: &PlacedShape) -> Result<Vec<ConvexPiece>> {
        Self::from_placed_with(placed, false)
    }

    fn from_placed_with(placed: &PlacedShape, bound: bool) -> Result<Vec<ConvexPiece>> {
        let local = match &placed.shape {
            Shape::Box { size } => vec![box_piece(*size)],
            Shape::Cylinder { radius, length } => vec![cylinder_piece(*radius, *length)],
            Shape::Sphere { radius } => vec![sphere_hull(*radius, &[Vector3::zeros()])?],
            Shape::Capsule { radius, length } => {
                let h = Vector3::new(0.0, 0.0, 0.5 * length);
                vec![sphere_hull(*radius, &[h, -h])?]
            }
            Shape::Mesh(mesh) if bound => vec![bounded::bounded_hull(&mesh.vertices)?],
            Shape::Mesh(mesh) => vec![hull_piece(&mesh.vertices)?],
        };
        Ok(local
            .into_iter()
            .map(|p| p.transformed(&placed.origin))
            .collect())
    }

    /// A piece *contained in* `placed` (inscribed: the exact box, a prism inscribed in a
    /// cylinder, an icosphere hull inscribed in a sphere or capsule), or `None` for meshes,
    /// whose volume need not be convex. What lies inside it is certainly solid.
    pub fn inscribed(placed: &PlacedShape) -> Result<Option<ConvexPiece>> {
        // Shrunk a hair so that rounding cannot put a vertex outside the shape.
        const IN: f64 = 1.0 - 1e-9;
        let local = match &placed.shape {
            Shape::Box { size } => box_piece(*size),
            Shape::Cylinder { radius, length } => {
                let cos = (std::f64::consts::PI / CYLINDER_SIDES as f64).cos();
                cylinder_piece(radius * cos * IN, *length * IN)
            }
            Shape::Sphere { radius } => raw_hull(&sphere_points(radius * IN, &[Vector3::zeros()]))?,
            Shape::Capsule { radius, length } => {
                let h = Vector3::new(0.0, 0.0, 0.5 * length);
                raw_hull(&sphere_points(radius * IN, &[h, -h]))?
            }
            Shape::Mesh(_) => return Ok(None),
        };
        Ok(Some(local.transformed(&placed.origin)))
    }

    /// The vertices on face `face`'s plane, in counter-clockwise order seen from outside (about
    /// the outward normal). For a hull piece whose faces are triangles, coplanar triangles
    /// give the same polygon.
    pub fn face_polygon(&self, face: usize) -> Vec<Point3<f64>> {
        let f = self.faces[face];
        let scale = self.bounding_sphere.1.max(1e-9);
        let pts: Vec<Point3<f64>> = self
            .vertices
            .iter()
            .copied()
            .filter(|v| (f.normal.dot(&v.coords) - f.offset).abs() <= 1e-9 * scale)
            .collect();
        if pts.len() < 3 {
            return pts;
        }
        let centre =
            Point3::from(pts.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / pts.len() as f64);
        let e1 = (pts[0] - centre)
            .try_normalize(0.0)
            .unwrap_or_else(|| f.normal.cross(&Vector3::x()).normalize());
        let e2 = f.normal.cross(&e1);
        let mut by_angle: Vec<(f64, Point3<f64>)> = pts
            .into_iter()
            .map(|p| {
                let d = p - centre;
                (d.dot(&e2).atan2(d.dot(&e1)), p)
            })
            .collect();
        by_angle.sort_by(|a, b| a.0.total_cmp(&b.0));
        by_angle.into_iter().map(|(_, p)| p).collect()
    }

    /// This piece moved by `iso`.
    pub fn transformed(&self, iso: &Isometry3<f64>) -> ConvexPiece {
        let vertices: Vec<_> = self.vertices.iter().map(|p| iso * p).collect();
        let faces = self
            .faces
            .iter()
            .map(|f| {
                let n = iso.rotation * f.normal;
                Face {
                    normal: n,
                    offset: f.offset + n.dot(&iso.translation.vector),
                }
            })
            .collect();
        let (c, r) = self.bounding_sphere;
        ConvexPiece {
            vertices,
            faces,
            edges: self.edges.clone(),
            bounding_sphere: (iso * c, r),
        }
    }

    /// Whether `p` is inside or on the piece, up to `slack`.
    pub fn contains(&self, p: &Point3<f64>, slack: f64) -> bool {
        self.faces
            .iter()
            .all(|f| f.normal.dot(&p.coords) <= f.offset + slack)
    }

    /// Whether the axis-aligned box of centre `c` and half-extents `h` may meet the piece: no
    /// face plane separates them (a superset of the boxes that do; near edges and corners a
    /// box that misses may pass).
    pub fn may_meet_box(&self, c: &Point3<f64>, h: &Vector3<f64>) -> bool {
        self.faces
            .iter()
            .all(|f| f.normal.dot(&c.coords) <= f.offset + f.normal.abs().dot(h))
    }

    /// Builds a piece from hull triangles (outward orientation is enforced here).
    fn from_triangles(vertices: Vec<Point3<f64>>, triangles: &[[u32; 3]]) -> Result<ConvexPiece> {
        if vertices.len() > u16::MAX as usize || triangles.len() > u16::MAX as usize {
            return Err(CheckerError::InvalidParameter {
                what: "convex hull".into(),
                value: format!("{} vertices", vertices.len()),
                reason: "too many vertices for one piece".into(),
            });
        }
        let centroid = Point3::from(
            vertices.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / vertices.len() as f64,
        );
        let mut faces = Vec::with_capacity(triangles.len());
        let mut edge_faces: std::collections::BTreeMap<(u16, u16), Vec<u16>> = Default::default();
        for (fi, t) in triangles.iter().enumerate() {
            let (a, b, c) = (
                vertices[t[0] as usize],
                vertices[t[1] as usize],
                vertices[t[2] as usize],
            );
            let mut n = (b - a).cross(&(c - a));
            let len = n.norm();
            if len < 1e-18 {
                // A sliver triangle: its edges still bound something, give it the normal of
                // the direction away from the centroid so facing tests stay defined.
                n = (a - centroid).try_normalize(0.0).unwrap_or(Vector3::z());
            } else {
                n /= len;
            }
            if n.dot(&(a - centroid)) < 0.0 {
                n = -n;
            }
            faces.push(Face {
                normal: n,
                offset: n.dot(&a.coords),
            });
            for k in 0..3 {
                let (u, v) = (t[k] as u16, t[(k + 1) % 3] as u16);
                edge_faces
                    .entry((u.min(v), u.max(v)))
                    .or_default()
                    .push(fi as u16);
            }
        }
        let edges = edge_faces
            .into_iter()
            .map(|((u, v), fs)| {
                // A closed hull has exactly two faces per edge; anything else (a flat hull)
                // gets the same face twice, which makes the edge always a candidate below.
                let f1 = fs[0];
                let f2 = if fs.len() == 2 { fs[1] } else { f1 };
                Edge {
                    v: [u, v],
                    f: [f1, f2],
                }
            })
            .collect();
        let mut piece = ConvexPiece {
            vertices,
            faces,
            edges,
            bounding_sphere: (centroid, 0.0),
        };
        piece.bounding_sphere.1 = piece
            .vertices
            .iter()
            .map(|p| (p - centroid).norm())
            .fold(0.0, f64::max);
        Ok(piece)
    }

    /// Scales the piece about its centroid until every point of `must_contain` is inside.
    ///
    /// The points are grouped into small clusters with bounding spheres (consecutive in
    /// Morton order); a face skips a cluster whose sphere lies inside its half-space, which
    /// the cluster's points then do too. The scale is the one testing every point against
    /// every face gives.
    fn inflate_to_contain(&mut self, must_contain: &[Point3<f64>]) {
        let c = self.bounding_sphere.0;
        let clusters = Clusters::new(must_contain);
        let mut worst: f64 = 1.0;
        for f in &self.faces {
            let h = f.offset - f.normal.dot(&c.coords);
            if h <= 0.0 {
                continue;
            }
            for (centre, radius, points) in clusters.iter() {
                if f.normal.dot(&centre.coords) + radius <= f.offset {
                    continue;
                }
                for p in points {
                    let over = f.normal.dot(&p.coords) - f.offset;
                    if over > 0.0 {
                        worst = worst.max(1.0 + over / h);
                    }
                }
            }
        }
        if worst > 1.0 {
            let s = worst * (1.0 + 1e-12);
            for p in &mut self.vertices {
                *p = c + (*p - c) * s;
            }
            for f in &mut self.faces {
                f.offset = f.normal.dot(&c.coords) + (f.offset - f.normal.dot(&c.coords)) * s;
            }
            self.bounding_sphere.1 *= s;
        }
    }
}

/// Points in clusters of at most [`Clusters::SIZE`], consecutive in Morton order, each with a
/// bounding sphere (centre, radius) that contains all of its points.
struct Clusters {
    points: Vec<Point3<f64>>,
    spheres: Vec<(Point3<f64>, f64)>,
}

impl Clusters {
    const SIZE: usize = 32;

    fn new(points: &[Point3<f64>]) -> Self {
        let (mut lo, mut hi) = (Point3::origin(), Point3::origin());
        if let Some(first) = points.first() {
            (lo, hi) = (*first, *first);
        }
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let extent = (hi - lo).map(|e| if e > 0.0 { e } else { 1.0 });
        let key = |p: &Point3<f64>| -> u64 {
            let q = |a: usize| (((p[a] - lo[a]) / extent[a]) * 1023.0).clamp(0.0, 1023.0) as u64;
            let spread = |mut v: u64| {
                let mut out = 0;
                for bit in 0..10 {
                    out |= (v & 1) << (3 * bit);
                    v >>= 1;
                }
                out
            };
            spread(q(0)) | spread(q(1)) << 1 | spread(q(2)) << 2
        };
        let mut sorted = points.to_vec();
        sorted.sort_by_cached_key(key);
        let spheres = sorted
            .chunks(Self::SIZE)
            .map(|chunk| {
                let centre = Point3::from(
                    chunk.iter().map(|p| p.coords).sum::<Vector3<f64>>() / chunk.len() as f64,
                );
                let radius = chunk
                    .iter()
                    .map(|p| (p - centre).norm())
                    .fold(0.0, f64::max);
                // Rounding of the few flops above: never smaller than the points need.
                (centre, radius * (1.0 + 1e-12) + 1e-12)
            })
            .collect();
        Clusters {
            points: sorted,
            spheres,
        }
    }

    /// Each cluster's sphere and points.
    fn iter(&self) -> impl Iterator<Item = (&Point3<f64>, f64, &[Point3<f64>])> {
        self.spheres
            .iter()
            .zip(self.points.chunks(Self::SIZE))
            .map(|((c, r), p)| (c, *r, p))
    }
}

fn box_piece(size: Vector3<f64>) -> ConvexPiece {
    let h = size * 0.5;
    let vertices = super::box_corners(Point3::from(-h), Point3::from(h)).to_vec();
    // Faces: -x, +x, -y, +y, -z, +z.
    let faces: Vec<_> = (0..6)
        .map(|f| {
            let axis = f / 2;
            let sign = if f % 2 == 0 { -1.0 } else { 1.0 };
            let mut n = Vector3::zeros();
            n[axis] = sign;
            Face {
                normal: n,
                offset: h[axis],
            }
        })
        .collect();
    let mut edges = Vec::with_capacity(12);
    for a in 0..8u16 {
        for axis in 0..3 {
            let bit = 1u16 << axis;
            if a & bit == 0 {
                let b = a | bit;
                let (o1, o2) = ((axis + 1) % 3, (axis + 2) % 3);
                let face = |o: usize| (2 * o + usize::from(a & (1 << o) != 0)) as u16;
                edges.push(Edge {
                    v: [a, b],
                    f: [face(o1), face(o2)],
                });
            }
        }
    }
    let r = h.norm();
    ConvexPiece {
        vertices,
        faces,
        edges,
        bounding_sphere: (Point3::origin(), r),
    }
}

fn cylinder_piece(radius: f64, length: f64) -> ConvexPiece {
    let n = CYLINDER_SIDES;
    let rc = radius / (std::f64::consts::PI / n as f64).cos();
    let hz = 0.5 * length;
    let mut vertices = Vec::with_capacity(2 * n);
    for z in [-hz, hz] {
        for k in 0..n {
            let a = 2.0 * std::f64::consts::PI * (k as f64 + 0.5) / n as f64;
            vertices.push(Point3::new(rc * a.cos(), rc * a.sin(), z));
        }
    }
    let mut faces = Vec::with_capacity(n + 2);
    for k in 0..n {
        let a = 2.0 * std::f64::consts::PI * (k as f64 + 1.0) / n as f64;
        faces.push(Face {
            normal: Vector3::new(a.cos(), a.sin(), 0.0),
            offset: radius,
        });
    }
    let (bottom, top) = (n as u16, n as u16 + 1);
    faces.push(Face {
        normal: -Vector3::z(),
        offset: hz,
    });
    faces.push(Face {
        normal: Vector3::z(),
        offset: hz,
    });
    let mut edges = Vec::with_capacity(3 * n);
    for k in 0..n {
        let k1 = (k + 1) % n;
        // Side face k lies between vertices k and k+1 (its normal at angle (k+1) * 2π/n).
        let side = k as u16;
        let prev_side = ((k + n - 1) % n) as u16;
        edges.push(Edge {
            v: [k as u16, k1 as u16],
            f: [side, bottom],
        });
        edges.push(Edge {
            v: [(n + k) as u16, (n + k1) as u16],
            f: [side, top],
        });
        edges.push(Edge {
            v: [k as u16, (n + k) as u16],
            f: [prev_side, side],
        });
    }
    let r = (rc * rc + hz * hz).sqrt();
    ConvexPiece {
        vertices,
        faces,
        edges,
        bounding_sphere: (Point3::origin(), r),
    }
}

/// Unit icosphere (icosahedron subdivided once, 42 vertices) and its inradius.
fn icosphere() -> &'static (Vec<Point3<f64>>, f64) {
    static ICO: OnceLock<(Vec<Point3<f64>>, f64)> = OnceLock::new();
    ICO.get_or_init(|| {
        let t = (1.0 + 5f64.sqrt()) / 2.0;
        let base = [
            [-1.0, t, 0.0],
            [1.0, t, 0.0],
            [-1.0, -t, 0.0],
            [1.0, -t, 0.0],
            [0.0, -1.0, t],
            [0.0, 1.0, t],
            [0.0, -1.0, -t],
            [0.0, 1.0, -t],
            [t, 0.0, -1.0],
            [t, 0.0, 1.0],
            [-t, 0.0, -1.0],
            [-t, 0.0, 1.0],
        ];
        let mut pts: Vec<Vector3<f64>> = base
            .iter()
            .map(|p| Vector3::new(p[0], p[1], p[2]).normalize())
            .collect();
        // Subdivide once: add the normalized midpoint of every edge of the icosahedron
        // (edges are the vertex pairs at the minimal distance).
        let d_edge = (pts[0] - pts[1]).norm();
        let n0 = pts.len();
        for a in 0..n0 {
            for b in a + 1..n0 {
                if ((pts[a] - pts[b]).norm() - d_edge).abs() < 1e-9 {
                    pts.push((pts[a] + pts[b]).normalize());
                }
            }
        }
        let pts: Vec<Point3<f64>> = pts.into_iter().map(Point3::from).collect();
        let (hv, ht) = parry3d_f64::transformation::convex_hull(&pts);
        let piece = ConvexPiece::from_triangles(hv, &ht).expect("icosphere hull is small");
        let inradius = piece
            .faces
            .iter()
            .map(|f| f.offset)
            .fold(f64::INFINITY, f64::min);
        (pts, inradius)
    })
}

/// Hull of icospheres circumscribing the balls of `radius` at `centres`.
fn sphere_hull(radius: f64, centres: &[Vector3<f64>]) -> Result<ConvexPiece> {
    let (_, inradius) = icosphere();
    hull_piece(&sphere_points(radius / inradius, centres))
}

/// The unit icosphere's vertices scaled to `radius` about each of `centres` (on the spheres).
fn sphere_points(radius: f64, centres: &[Vector3<f64>]) -> Vec<Point3<f64>> {
    let (unit, _) = icosphere();
    centres
        .iter()
        .flat_map(|c| {
            unit.iter()
                .map(move |p| Point3::from(p.coords * radius + c))
        })
        .collect()
}

/// The convex hull of `points` as a piece, inflated if the hull routine lost any point.
fn hull_piece(points: &[Point3<f64>]) -> Result<ConvexPiece> {
    let piece = raw_hull(points)?;
    // A flat (or nearly flat) point set gives a two-sided polygon whose faces have no
    // reliable outward direction, which would break the front/back silhouette test and the
    // inflation. Thicken it into a thin slab along its plane normal (conservative: larger).
    let size = piece.bounding_sphere.1.max(1e-9);
    let c = piece.bounding_sphere.0;
    let thinnest = piece
        .faces
        .iter()
        .map(|f| (f.offset - f.normal.dot(&c.coords)).abs())
        .fold(f64::INFINITY, f64::min);
    let mut piece = if thinnest < 1e-6 * size {
        let normal = piece
            .faces
            .iter()
            .min_by(|a, b| {
                let ha = (a.offset - a.normal.dot(&c.coords)).abs();
                let hb = (b.offset - b.normal.dot(&c.coords)).abs();
                ha.total_cmp(&hb)
            })
            .map_or(Vector3::z(), |f| f.normal);
        let eps = (1e-3 * size).max(1e-4);
        let slab: Vec<Point3<f64>> = points
            .iter()
            .flat_map(|p| [p + normal * eps, p - normal * eps])
            .collect();
        raw_hull(&slab)?
    } else {
        piece
    };
    piece.inflate_to_contain(points);
    Ok(piece)
}

/// The convex hull of `points` as a piece, without any containment repair.
fn raw_hull(points: &[Point3<f64>]) -> Result<ConvexPiece> {
    let (hv, ht) = parry3d_f64::transformation::try_convex_hull(points).map_err(|e| {
        CheckerError::InvalidParameter {
            what: "convex hull".into(),
            value: format!("{} points", points.len()),
            reason: format!("{e:?}"),
        }
    })?;
    if ht.is_empty() || hv.len() < 3 {
        return Err(CheckerError::InvalidParameter {
            what: "convex hull".into(),
            value: format!("{} points", points.len()),
            reason: "degenerate (all points on a line)".into(),
        });
    }
    ConvexPiece::from_triangles(hv, &ht)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// The clustered containment repair scales exactly as testing every point against every
    /// face does, on random clouds with points outside the hull of a subset.
    #[test]
    fn clustered_inflation_equals_the_brute_force_scale() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        for _ in 0..20 {
            let n = rng.random_range(50..3000);
            let points: Vec<Point3<f64>> = (0..n)
                .map(|_| {
                    Point3::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-0.3..0.3),
                        rng.random_range(-2.0..2.0),
                    )
                })
                .collect();
            let base = raw_hull(&points[..n / 3]).unwrap();
            let mut fast = base.clone();
            fast.inflate_to_contain(&points);
            // Brute force: the largest over faces and points of 1 + over / h.
            let c = base.bounding_sphere.0;
            let mut worst: f64 = 1.0;
            for f in &base.faces {
                let h = f.offset - f.normal.dot(&c.coords);
                if h > 0.0 {
                    for p in &points {
                        let over = f.normal.dot(&p.coords) - f.offset;
                        if over > 0.0 {
                            worst = worst.max(1.0 + over / h);
                        }
                    }
                }
            }
            assert!(worst > 1.0, "some points lie outside");
            let s = worst * (1.0 + 1e-12);
            for (a, b) in fast.vertices.iter().zip(&base.vertices) {
                assert_eq!(*a, c + (*b - c) * s);
            }
            for p in &points {
                assert!(
                    fast.faces
                        .iter()
                        .all(|f| f.normal.dot(&p.coords) <= f.offset + 1e-12)
                );
            }
        }
    }

    fn unit_dirs(n: usize, seed: u64) -> Vec<Vector3<f64>> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                )
                .normalize()
            })
            .collect()
    }

    fn check_closed(p: &ConvexPiece) {
        for e in &p.edges {
            assert_ne!(e.f[0], e.f[1], "closed polytope edges separate two faces");
        }
        for v in &p.vertices {
            assert!(p.contains(v, 1e-9), "vertex outside its own hull");
        }
    }

    /// Each edge's two faces both contain the edge's vertices on their planes.
    fn check_edges_on_faces(p: &ConvexPiece) {
        for e in &p.edges {
            for f in e.f {
                let f = p.faces[f as usize];
                for v in e.v {
                    assert!(
                        (f.normal.dot(&p.vertices[v as usize].coords) - f.offset).abs() < 1e-12
                    );
                }
            }
        }
    }

    #[test]
    fn box_contains_itself_and_has_adjacency() {
        let p = box_piece(Vector3::new(1.0, 2.0, 3.0));
        assert_eq!((p.vertices.len(), p.faces.len(), p.edges.len()), (8, 6, 12));
        check_closed(&p);
        check_edges_on_faces(&p);
    }

    #[test]
    fn cylinder_prism_contains_the_cylinder() {
        let p = cylinder_piece(0.3, 1.0);
        check_closed(&p);
        check_edges_on_faces(&p);
        for d in unit_dirs(500, 1) {
            let radial = Vector3::new(d.x, d.y, 0.0).normalize() * 0.3;
            for z in [-0.5, 0.0, 0.5] {
                assert!(p.contains(&Point3::new(radial.x, radial.y, z), 1e-12));
            }
        }
    }

    #[test]
    fn sphere_and_capsule_hulls_contain_the_solid() {
        let s = sphere_hull(0.25, &[Vector3::zeros()]).unwrap();
        check_closed(&s);
        let c = sphere_hull(
            0.1,
            &[Vector3::new(0.0, 0.0, 0.4), Vector3::new(0.0, 0.0, -0.4)],
        )
        .unwrap();
        check_closed(&c);
        for d in unit_dirs(2000, 2) {
            assert!(s.contains(&Point3::from(d * 0.25), 1e-12));
            for z in [-0.4, -0.1, 0.2, 0.4] {
                assert!(c.contains(&(Point3::new(0.0, 0.0, z) + d * 0.1), 1e-12));
            }
        }
        // Not absurdly loose: the circumscribed icosphere stays within 10 % of the radius.
        assert!(s.bounding_sphere.1 < 0.25 * 1.1 && s.bounding_sphere.1 > 0.25);
    }

    #[test]
    fn mesh_hull_contains_all_vertices() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let pts: Vec<_> = (0..300)
            .map(|_| {
                Point3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-0.5..0.5),
                    rng.random_range(0.0..2.0),
                )
            })
            .collect();
        let p = hull_piece(&pts).unwrap();
        check_closed(&p);
        for q in &pts {
            assert!(p.contains(q, 1e-9));
        }
    }

    #[test]
    fn flat_meshes_become_thin_closed_slabs() {
        // A tilted square plate: every point must be inside, every edge between two faces
        // with well-defined outward normals (the silhouette test depends on them).
        let rot = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 0.2);
        let pts: Vec<_> = [
            (-1.0, -1.0),
            (1.0, -1.0),
            (1.0, 1.0),
            (-1.0, 1.0),
            (0.3, 0.2),
        ]
        .iter()
        .map(|&(x, y)| {
            Point3::from(rot * Vector3::new(x * 0.1, y * 0.05, 0.0)) + Vector3::new(0.4, 0.0, 1.0)
        })
        .collect();
        let p = hull_piece(&pts).unwrap();
        check_closed(&p);
        for q in &pts {
            assert!(p.contains(q, 1e-12));
        }
        // Not absurdly inflated.
        assert!(p.bounding_sphere.1 < 0.2, "{}", p.bounding_sphere.1);
        for f in &p.faces {
            let h = f.offset - f.normal.dot(&p.bounding_sphere.0.coords);
            assert!(h > 1e-7, "face through the centroid: {h}");
        }
    }

    #[test]
    fn transformed_piece_keeps_planes_consistent() {
        let iso = Isometry3::new(Vector3::new(1.0, -2.0, 0.5), Vector3::new(0.3, -0.7, 1.1));
        let p = cylinder_piece(0.2, 0.5).transformed(&iso);
        check_closed(&p);
    }
}
