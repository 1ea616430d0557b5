//! Occlusion by known static geometry (tables, pedestals, fixtures): which points each camera
//! cannot see because a static object stands between it and them.
//!
//! A point `x` is *hidden* from a camera with optical centre `c` when the segment from `c` to
//! `x`, short of `x`, meets static geometry ([`StaticGeometry::hides`]). An obstacle there
//! shows the static object's colour in that camera, which the reference frames already hold:
//! the camera cannot vouch for `x`, exactly as for a point outside its image. Points inside
//! static geometry are *solid*: no obstacle can be there.
//!
//! Two users, one definition:
//! - camera coverage ([`crate::coverage`]) asks [`StaticGeometry::hides`] point by point;
//! - the predicate asks, per camera, whether the robot at a configuration has a point that may
//!   be hidden. It uses the [`HiddenDepth`] bound: per pixel, a distance from the optical
//!   centre that every hidden point whose image lies in the pixel's square is at least as far
//!   as. A robot piece all of whose points are nearer than the bound in every pixel it covers
//!   has no hidden point (module `build` gives the argument, and the tests check the bound
//!   against [`StaticGeometry::hides`] on dense random points);
//! - the θ-hull asks whether a voxel's footprint, a rectangle of pixels, may hold a hidden
//!   point: the [`HiddenBlocks`] bound, one distance per block of pixels, answers that
//!   without a bound per pixel.

mod blocks;
mod build;
mod hidden;
mod interior;
mod window;

use std::sync::Arc;

use nalgebra::{Isometry3, Point3};
use parry3d_f64::query::Ray;
use parry3d_f64::shape::SharedShape;

use crate::Result;
use crate::camera::Camera;
use crate::geometry::{ConvexPiece, PlacedShape, Shape, to_parry};

pub use blocks::HiddenBlocks;
pub use hidden::HiddenDepth;
pub use window::{OpticalPiece, far_in_window, reach_bound};

/// One static object: its exact solid, and convex pieces containing it and contained in it.
#[derive(Clone)]
pub(crate) struct StaticObject {
    /// Exact parry solid for primitives; `None` for meshes (their hull `outer` stands in).
    exact: Option<(SharedShape, Isometry3<f64>)>,
    /// A convex polytope containing the object.
    pub(crate) outer: ConvexPiece,
    /// A convex polytope contained in it (`None` for meshes).
    pub(crate) inner: Option<ConvexPiece>,
    /// Whether `inner` and `outer` are the object itself (boxes).
    pub(crate) exact_polytope: bool,
}

/// The known static geometry of a cell, ready for occlusion queries.
#[derive(Clone, Default)]
pub struct StaticGeometry {
    objects: Vec<StaticObject>,
}

impl std::fmt::Debug for StaticGeometry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "StaticGeometry({} objects)", self.objects.len())
    }
}

impl StaticGeometry {
    /// Compiles `shapes` (world poses). Errors: a shape that is invalid or has no convex
    /// container (a degenerate mesh).
    pub fn new(shapes: &[PlacedShape]) -> Result<Self> {
        let objects = shapes
            .iter()
            .enumerate()
            .map(|(k, p)| {
                p.shape.validate(&format!("static[{k}]"))?;
                let mut outer = ConvexPiece::from_placed_exact(p)?;
                // Every shape kind compiles to exactly one piece.
                let outer = outer.remove(0);
                let exact = match &p.shape {
                    Shape::Mesh(_) => None,
                    s => to_parry(s).map(|(shape, fix)| (shape, p.origin * fix)),
                };
                Ok(StaticObject {
                    exact,
                    outer,
                    inner: ConvexPiece::inscribed(p)?,
                    exact_polytope: matches!(p.shape, Shape::Box { .. }),
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(StaticGeometry { objects })
    }

    /// Whether there is no static geometry.
    pub fn is_empty(&self) -> bool {
        self.objects.is_empty()
    }

    /// Number of static objects.
    pub fn len(&self) -> usize {
        self.objects.len()
    }

    pub(crate) fn objects(&self) -> &[StaticObject] {
        &self.objects
    }

    /// Whether `p` lies inside (or on) static geometry's solid primitives. A mesh counts as
    /// solid nowhere: its convex hull may hold hollows and concavities where an obstacle fits,
    /// so claiming the hull solid would excuse points that need watching (coverage would call
    /// them guaranteed).
    pub fn is_solid(&self, p: &Point3<f64>) -> bool {
        self.objects.iter().any(|o| match &o.exact {
            Some((s, pose)) => s.contains_point(pose, p),
            None => false,
        })
    }

    /// Whether the axis-aligned box of centre `c` and half-extents `h` may meet an object's
    /// convex container (meshes by their hull). For pictures that outline the objects, never
    /// for a guarantee.
    pub fn may_meet_box(&self, c: &Point3<f64>, h: &nalgebra::Vector3<f64>) -> bool {
        self.objects.iter().any(|o| {
            let (centre, r) = o.outer.bounding_sphere;
            (c - centre).norm() <= r + h.norm() && o.outer.may_meet_box(c, h)
        })
    }

    /// Whether static geometry hides `p` from an eye at `eye`: the segment from `eye` to `p`,
    /// up to just short of `p`, meets it (a point on a surface facing the eye is seen). Meshes
    /// count by their convex hull (more hidden, never less).
    pub fn hides(&self, eye: &Point3<f64>, p: &Point3<f64>) -> bool {
        let ray = Ray::new(*eye, p - eye);
        self.objects.iter().any(|o| match &o.exact {
            Some((s, pose)) => s.intersects_ray(pose, &ray, 1.0 - 1e-9),
            None => segment_meets_piece(&o.outer, eye, p, 1.0 - 1e-9),
        })
    }

    /// The per-pixel bound of hidden points in `camera`, `None` when no static geometry
    /// hides anything there.
    pub fn hidden_depth(&self, camera: &Camera) -> Option<Arc<HiddenDepth>> {
        build::hidden_depth(self, camera).map(Arc::new)
    }

    /// The bound of hidden points in `camera` per block of pixels (at or below every pixel
    /// bound of the block), `None` when no static geometry hides anything there: far cheaper
    /// than [`StaticGeometry::hidden_depth`] for tests of whole rectangles.
    pub fn hidden_blocks(&self, camera: &Camera) -> Option<Arc<HiddenBlocks>> {
        build::hidden_blocks(self, camera).map(Arc::new)
    }
}

/// Whether the segment `a + t (b − a)`, `0 <= t <= t_max`, meets the convex `piece`.
fn segment_meets_piece(piece: &ConvexPiece, a: &Point3<f64>, b: &Point3<f64>, t_max: f64) -> bool {
    let d = b - a;
    let (mut lo, mut hi) = (0.0f64, t_max);
    for f in &piece.faces {
        let nd = f.normal.dot(&d);
        let gap = f.offset - f.normal.dot(&a.coords);
        if nd.abs() < 1e-300 {
            if gap < 0.0 {
                return false;
            }
        } else if nd > 0.0 {
            hi = hi.min(gap / nd);
        } else {
            lo = lo.max(gap / nd);
        }
        if lo > hi {
            return false;
        }
    }
    true
}

#[cfg(test)]
mod block_tests;
#[cfg(test)]
mod tests;
