//! The robot's cover for θ-hull queries: a tree of spheres per convex piece, built once.
//!
//! Every piece of [`RobotGeometry`] is a convex polytope containing its part of the robot
//! (a mesh's piece is its convex hull, so every triangle and the solid it bounds lie inside).
//! The piece's oriented bounding box (principal axes of its vertices) is split recursively into
//! boxes no longer than the leaf edge; a box is dropped only when one face plane of the piece
//! has the whole box outside, which proves it disjoint from the piece. The kept leaf boxes
//! therefore cover the whole solid piece, surface and interior, and each leaf sphere (the box's
//! circumscribed sphere) contains its box. An inner node's sphere contains its box, hence the
//! piece's points in every box below it (not necessarily the spheres below it: a child's
//! sphere may reach out of its parent's); the root is the piece's own bounding sphere. A query
//! that finds an inner sphere clear of the hull skips its subtree; a piece is clear when every
//! leaf is.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};
use rayon::prelude::*;

use crate::silhouette::RobotGeometry;

/// One sphere of a piece's tree, in the link frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoverSphere {
    /// Centre, link frame.
    pub centre: Point3<f64>,
    /// Radius, metres.
    pub radius: f64,
    /// Index of the first child in the piece's node list (children are consecutive).
    first: u32,
    /// Number of children.
    children: u8,
    /// A leaf box (an inner node whose children all proved disjoint from the piece has no
    /// children and is no leaf: it covers nothing).
    leaf: bool,
}

impl CoverSphere {
    /// Children indices.
    pub fn children(&self) -> std::ops::Range<usize> {
        self.first as usize..self.first as usize + self.children as usize
    }

    /// Whether the sphere is a leaf (the piece's points in its box lie in it).
    pub fn is_leaf(&self) -> bool {
        self.leaf
    }
}

/// One piece's sphere tree (node 0 is the root).
#[derive(Clone, Debug, PartialEq)]
pub struct PieceCover {
    /// Link index of the piece.
    pub link: usize,
    /// The nodes.
    pub nodes: Vec<CoverSphere>,
}

/// The sphere trees of every piece, with per-link reach for motion bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotCover {
    pieces: Vec<PieceCover>,
    /// Per link: the largest distance of a cover sphere centre from the link origin.
    reach: Vec<f64>,
    leaf: f64,
}

/// An oriented box: centre, axes (columns), half extents.
#[derive(Clone, Copy, Debug)]
struct Obb {
    centre: Point3<f64>,
    axes: Matrix3<f64>,
    half: Vector3<f64>,
}

impl Obb {
    fn corners(&self) -> impl Iterator<Item = Point3<f64>> + '_ {
        (0..8).map(move |s| {
            let sg = |b: u32| if s >> b & 1 == 1 { 1.0 } else { -1.0 };
            self.centre
                + self.axes.column(0) * (self.half.x * sg(0))
                + self.axes.column(1) * (self.half.y * sg(1))
                + self.axes.column(2) * (self.half.z * sg(2))
        })
    }
}

/// The principal-axes box of `vertices`, containing them all.
fn principal_box(vertices: &[Point3<f64>]) -> Obb {
    let n = vertices.len().max(1) as f64;
    let mean = vertices.iter().fold(Vector3::zeros(), |a, v| a + v.coords) / n;
    let mut cov = Matrix3::zeros();
    for v in vertices {
        let d = v.coords - mean;
        cov += d * d.transpose();
    }
    let eig = SymmetricEigen::new(cov / n);
    let mut axes = eig.eigenvectors;
    // Degenerate input (NaN) falls back to the link axes.
    if !axes.iter().all(|x| x.is_finite()) {
        axes = Matrix3::identity();
    }
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for v in vertices {
        let p = axes.transpose() * v.coords;
        lo = lo.inf(&p);
        hi = hi.sup(&p);
    }
    let mid = (lo + hi) * 0.5;
    Obb {
        centre: Point3::from(axes * mid),
        axes,
        half: (hi - lo) * 0.5,
    }
}

impl RobotCover {
    /// Leaf boxes of at most `leaf` metres per side (or a 64th of the piece's longest side,
    /// when larger) for every piece of `geometry` (`links`:
    /// number of robot links).
    pub fn new(geometry: &RobotGeometry, links: usize, leaf: f64) -> Self {
        let pieces: Vec<PieceCover> = geometry
            .pieces()
            .par_iter()
            .map(|lp| {
                let p = &lp.piece;
                let obb = principal_box(&p.vertices);
                // At most 64 leaf boxes along the piece's longest side (memory: at most 64³
                // leaves per piece).
                let leaf = leaf.max(obb.half.max() * 2.0 / 64.0);
                let (bc, br) = p.bounding_sphere;
                let mut nodes = vec![CoverSphere {
                    centre: bc,
                    radius: br,
                    first: 0,
                    children: 0,
                    leaf: false,
                }];
                split(p, obb, leaf, 0, &mut nodes);
                PieceCover {
                    link: lp.link,
                    nodes,
                }
            })
            .collect();
        let mut reach = vec![0.0f64; links];
        for pc in &pieces {
            for n in &pc.nodes {
                reach[pc.link] = reach[pc.link].max(n.centre.coords.norm());
            }
        }
        RobotCover {
            pieces,
            reach,
            leaf,
        }
    }

    /// The sphere trees, in piece order.
    pub fn pieces(&self) -> &[PieceCover] {
        &self.pieces
    }

    /// Per link, the largest distance of a cover sphere centre from the link origin.
    pub fn reach(&self) -> &[f64] {
        &self.reach
    }

    /// The leaf box edge, metres.
    pub fn leaf(&self) -> f64 {
        self.leaf
    }

    /// Leaf spheres of piece `k`.
    pub fn leaves(&self, k: usize) -> impl Iterator<Item = &CoverSphere> {
        self.pieces[k].nodes.iter().filter(|n| n.is_leaf())
    }
}

/// Whether a face plane of `piece` has every corner of `b` outside (then `b` misses it).
fn separated(piece: &crate::geometry::ConvexPiece, b: &Obb) -> bool {
    piece.faces.iter().any(|f| {
        let scale = 1e-9 * (1.0 + f.offset.abs());
        b.corners()
            .all(|c| f.normal.dot(&c.coords) > f.offset + scale)
    })
}

/// Splits `b` (node `at`) into children until its sides are at most `leaf`.
fn split(
    piece: &crate::geometry::ConvexPiece,
    b: Obb,
    leaf: f64,
    at: usize,
    nodes: &mut Vec<CoverSphere>,
) {
    let longest = b.half.max() * 2.0;
    if longest <= leaf {
        if at != 0 {
            return;
        }
        // A piece no larger than a leaf: one leaf box below the root.
        let first = nodes.len();
        nodes.push(CoverSphere {
            centre: b.centre,
            radius: b.half.norm(),
            first: 0,
            children: 0,
            leaf: true,
        });
        nodes[at].first = first as u32;
        nodes[at].children = 1;
        return;
    }
    // Halve every side longer than half the longest one (and than a leaf).
    let cuts: [bool; 3] =
        [0, 1, 2].map(|a| b.half[a] * 2.0 > leaf && b.half[a] >= 0.5 * b.half.max());
    let mut kids = Vec::with_capacity(8);
    for s in 0..8u32 {
        if (0..3).any(|a| !cuts[a] && s >> a & 1 == 1) {
            continue;
        }
        let mut half = b.half;
        let mut centre = b.centre;
        for a in 0..3 {
            if cuts[a] {
                half[a] *= 0.5;
                let sg = if s >> a & 1 == 1 { 1.0 } else { -1.0 };
                centre += b.axes.column(a) * (half[a] * sg);
            }
        }
        let child = Obb {
            centre,
            axes: b.axes,
            half,
        };
        if !separated(piece, &child) {
            kids.push(child);
        }
    }
    let first = nodes.len();
    for k in &kids {
        nodes.push(CoverSphere {
            centre: k.centre,
            radius: k.half.norm(),
            first: 0,
            children: 0,
            leaf: k.half.max() * 2.0 <= leaf,
        });
    }
    nodes[at].first = first as u32;
    nodes[at].children = kids.len() as u8;
    for (i, k) in kids.into_iter().enumerate() {
        if k.half.max() * 2.0 > leaf {
            split(piece, k, leaf, first + i, nodes);
        }
    }
}
