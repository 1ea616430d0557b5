//! Shapes as parry3d solids with bounding spheres: the robot's collision geometry per link
//! and the narrow-phase tests shared by the self-collision and static checks.
//!
//! Parry's cylinders and capsules run along its y axis, ours along z, so those shapes carry
//! a +90° rotation about x (as in the scenarios' ground truth). Meshes become their convex
//! hull.

use argus_checker::RobotModel;
use argus_checker::geometry::{Shape, to_parry};
use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;

use super::bounds::{Bound, far_apart};
use crate::error::{CellError, Result};

/// One convex solid in its owner's frame (a link frame, or the world).
#[derive(Clone)]
pub(crate) struct Part {
    /// The parry shape.
    pub shape: SharedShape,
    /// Owner-from-parry-shape transform (axis correction included).
    pub local: Isometry3<f64>,
    /// Centre of a bounding sphere, in the owner's frame.
    pub center: Point3<f64>,
    /// Radius of that sphere.
    pub radius: f64,
    /// Tighter bounds (a capsule; a box's own faces), in the owner's frame.
    pub bound: Bound,
}

impl std::fmt::Debug for Part {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Part")
            .field("shape", &self.shape.shape_type())
            .field("center", &self.center)
            .field("radius", &self.radius)
            .finish()
    }
}

impl Part {
    /// `shape` placed at owner-from-shape `origin`; `owner` names it in errors.
    pub(crate) fn new(shape: &Shape, origin: &Isometry3<f64>, owner: &str) -> Result<Self> {
        let invalid = |reason: String| CellError::InvalidGeometry {
            owner: owner.to_string(),
            reason,
        };
        shape.validate(owner).map_err(|e| invalid(e.to_string()))?;
        let finite = origin.translation.vector.iter().all(|c| c.is_finite())
            && origin.rotation.coords.iter().all(|c| c.is_finite());
        if !finite {
            return Err(invalid(format!("pose {origin:?} is not finite")));
        }
        let (parry, fix) = to_parry(shape).ok_or_else(|| {
            invalid("the mesh's convex hull is degenerate (flat or too few points)".into())
        })?;
        let center = Point3::from(origin.translation.vector);
        let radius = shape.bounding_radius() * (1.0 + 1e-9) + 1e-12;
        Ok(Self {
            shape: parry,
            local: origin * fix,
            center,
            radius,
            bound: Bound::new(shape, origin, center, radius),
        })
    }
}

/// Whether parts `a` (at owner pose `pa`) and `b` (at `pb`) come closer than `margin`
/// (intersect, for `margin = 0`). A query parry does not support counts as a hit. Bounding
/// spheres, then the tighter [`Bound`]s, rule out pairs proven farther apart before parry
/// runs (without the latter it is the tests' reference).
#[inline]
pub(crate) fn parts_hit(
    a: &Part,
    pa: &Isometry3<f64>,
    b: &Part,
    pb: &Isometry3<f64>,
    margin: f64,
) -> bool {
    !spheres_apart(a, pa, b, pb, margin)
        && !far_apart(&a.bound, pa, &b.bound, pb, margin)
        && parry_hit(a, pa, b, pb, margin)
}

/// Whether the bounding spheres of parts `a` (at `pa`) and `b` (at `pb`) are more than `m`
/// apart.
#[inline]
fn spheres_apart(a: &Part, pa: &Isometry3<f64>, b: &Part, pb: &Isometry3<f64>, m: f64) -> bool {
    let (ca, cb) = (pa * a.center, pb * b.center);
    let reach = a.radius + b.radius + m;
    (ca - cb).norm_squared() > reach * reach
}

/// Parry's answer for parts `a` (at `pa`) and `b` (at `pb`): closer than the margin `m`
/// (intersecting, for `m = 0`); a query parry does not support counts as a hit.
fn parry_hit(a: &Part, pa: &Isometry3<f64>, b: &Part, pb: &Isometry3<f64>, m: f64) -> bool {
    let (wa, wb) = (pa * a.local, pb * b.local);
    if m > 0.0 {
        // parry 0.25's cuboid–cuboid `distance` can overestimate a gap (dimforge/parry#431: a
        // box 1 cm from another reported 0.93 m away); `closest_points` gets it right. Either
        // query reporting a hit is a hit.
        use query::ClosestPoints;
        let (sa, sb) = (a.shape.as_ref(), b.shape.as_ref());
        match query::closest_points(&wa, sa, &wb, sb, m) {
            Ok(ClosestPoints::Disjoint) => {
                query::distance(&wa, sa, &wb, sb).map_or(true, |d| d <= m)
            }
            Ok(_) | Err(_) => true,
        }
    } else {
        query::intersection_test(&wa, a.shape.as_ref(), &wb, b.shape.as_ref()).unwrap_or(true)
    }
}

/// The convex parts of one owner and a sphere containing all of them.
#[derive(Debug, Clone, Default)]
pub(crate) struct Body {
    /// The parts, in the owner's frame.
    pub parts: Vec<Part>,
    /// Centre of a sphere containing every part, in the owner's frame.
    pub center: Point3<f64>,
    /// Its radius (0 without parts).
    pub radius: f64,
}

impl Body {
    /// A body of `parts`, its sphere centred at the mean of the parts' centres.
    pub(crate) fn new(parts: Vec<Part>) -> Self {
        if parts.is_empty() {
            return Self::default();
        }
        let sum = parts
            .iter()
            .fold(Vector3::zeros(), |s, p| s + p.center.coords);
        let center = Point3::from(sum / parts.len() as f64);
        let radius = parts
            .iter()
            .map(|p| (p.center - center).norm() + p.radius)
            .fold(0.0, f64::max);
        Self {
            parts,
            center,
            radius,
        }
    }

    /// Whether the body has any geometry.
    pub(crate) fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// Whether this body at `pa` and `other` at `pb` come closer than `margin`: bounding
    /// spheres first, then part by part.
    #[inline]
    pub(crate) fn hits(
        &self,
        pa: &Isometry3<f64>,
        other: &Body,
        pb: &Isometry3<f64>,
        margin: f64,
    ) -> bool {
        self.hits_each(pa, other, pb, margin, |_| margin)
    }

    /// [`Body::hits`] with part `i` of this body held to `margin(i)` from `other`; `widest`
    /// is at least every `margin(i)` (the bounding spheres' test).
    #[inline]
    pub(crate) fn hits_each(
        &self,
        pa: &Isometry3<f64>,
        other: &Body,
        pb: &Isometry3<f64>,
        widest: f64,
        margin: impl Fn(usize) -> f64,
    ) -> bool {
        if self.is_empty() || other.is_empty() {
            return false;
        }
        let reach = self.radius + other.radius + widest;
        if (pa * self.center - pb * other.center).norm_squared() > reach * reach {
            return false;
        }
        self.parts.iter().enumerate().any(|(i, a)| {
            let m = margin(i);
            other.parts.iter().any(|b| parts_hit(a, pa, b, pb, m))
        })
    }
}

/// The clearance a check demands: one margin for everything, or, in a motion check, one per
/// robot part against static objects (index = the part's place in
/// [`RobotBodies::part_index`]) and one per checked link pair (index in
/// [`SelfCollision::checked_pairs`](super::SelfCollision::checked_pairs)).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Margins<'a> {
    Uniform(f64),
    Motion { parts: &'a [f64], pairs: &'a [f64] },
}

impl Margins<'_> {
    /// The clearance between part `part` (a [`RobotBodies::part_index`]) and a static object.
    #[inline]
    pub(crate) fn part(&self, part: usize) -> f64 {
        match self {
            Margins::Uniform(m) => *m,
            Margins::Motion { parts, .. } => parts[part],
        }
    }

    /// The clearance of checked pair number `pair`.
    #[inline]
    pub(crate) fn pair(&self, pair: usize) -> f64 {
        match self {
            Margins::Uniform(m) => *m,
            Margins::Motion { pairs, .. } => pairs[pair],
        }
    }
}

/// The robot's collision geometry ([`RobotModel::body_source`]: the visual one when only that
/// was loaded; attached shapes included) as parry solids, one body
/// per link (index = [`RobotModel::links`] index), each with a bounding sphere in the link
/// frame. Cheap to clone (shapes are shared).
#[derive(Debug, Clone)]
pub struct RobotBodies {
    pub(crate) links: Vec<Body>,
    pub(crate) names: Vec<String>,
    /// Per link, the index of its first part among all links' parts in order (one more entry
    /// at the end: the number of parts).
    first_part: Vec<usize>,
    /// Per part, in that order, its travel bound per configuration index.
    travel: Vec<Vec<f64>>,
}

impl RobotBodies {
    /// Converts `robot`'s collision geometry; a shape that cannot be converted (a degenerate
    /// mesh hull, invalid sizes) is an error naming its link.
    pub fn new(robot: &RobotModel) -> Result<Self> {
        let n = robot.links().len();
        let mut parts: Vec<Vec<Part>> = vec![Vec::new(); n];
        let mut travel: Vec<Vec<Vec<f64>>> = vec![Vec::new(); n];
        for (link, placed) in robot.shapes(robot.body_source()) {
            let owner = format!("link '{}'", robot.links()[link].name);
            parts[link].push(Part::new(&placed.shape, &placed.origin, &owner)?);
            travel[link].push(robot.shape_motion_bound(link, placed));
        }
        let mut first_part = vec![0];
        for p in &parts {
            first_part.push(first_part.last().copied().unwrap_or(0) + p.len());
        }
        Ok(Self {
            links: parts.into_iter().map(Body::new).collect(),
            names: robot.links().iter().map(|l| l.name.clone()).collect(),
            first_part,
            travel: travel.into_iter().flatten().collect(),
        })
    }

    /// The index of part `part` of link `link` among all links' parts, in link order and, per
    /// link, in [`RobotModel::shapes`] order.
    pub(crate) fn part_index(&self, link: usize, part: usize) -> usize {
        self.first_part[link] + part
    }

    /// Per part ([`RobotBodies::part_index`] order), per configuration index, its travel bound
    /// ([`RobotModel::shape_motion_bound`]), computed with the part itself.
    pub(crate) fn part_travel_bounds(&self) -> &[Vec<f64>] {
        &self.travel
    }

    /// Number of parts of all links.
    pub(crate) fn part_count(&self) -> usize {
        self.first_part.last().copied().unwrap_or(0)
    }

    /// Number of links (with or without geometry).
    pub fn len(&self) -> usize {
        self.links.len()
    }

    /// Whether the robot has no links at all.
    pub fn is_empty(&self) -> bool {
        self.links.is_empty()
    }

    /// Whether link `link` has collision geometry.
    pub fn has_geometry(&self, link: usize) -> bool {
        self.links.get(link).is_some_and(|b| !b.is_empty())
    }

    /// Name of link `link` (empty for an index out of range).
    pub fn link_name(&self, link: usize) -> &str {
        self.names.get(link).map_or("", String::as_str)
    }
}

#[cfg(test)]
mod parry_workaround_tests {
    use super::*;
    use parry3d_f64::shape::Cuboid;

    fn part(h: [f64; 3]) -> Part {
        let shape = Shape::Box {
            size: 2.0 * Vector3::from(h),
        };
        Part {
            shape: SharedShape::new(Cuboid::new(Vector3::from(h))),
            local: Isometry3::identity(),
            center: Point3::origin(),
            radius: Vector3::from(h).norm(),
            bound: Bound::new(
                &shape,
                &Isometry3::identity(),
                Point3::origin(),
                Vector3::from(h).norm(),
            ),
        }
    }

    #[test]
    fn a_box_one_centimetre_from_another_is_within_a_two_centimetre_margin() {
        // parry 0.25's cuboid distance reports this gap as 0.93 m.
        let (a, b) = (part([0.15, 0.15, 0.5]), part([0.04, 0.04, 0.04]));
        let (pa, pb) = (
            Isometry3::translation(0.4, 0.2, 0.501),
            Isometry3::translation(0.4, 0.0, 0.041),
        );
        assert!(parts_hit(&a, &pa, &b, &pb, 0.02));
        assert!(parts_hit(&b, &pb, &a, &pa, 0.02));
        assert!(!parts_hit(&a, &pa, &b, &pb, 0.005));
    }
}

/// Differential test of the bounded pair test against the exact one (parry after the
/// bounding spheres only): random boxes, cylinders, capsules, spheres and meshes at random
/// poses, many of them touching or within a few centimetres, at margins from 0 to 10 cm. The
/// bounds may only skip pairs parry also finds apart.
#[cfg(test)]
mod bound_tests {
    use std::sync::Arc;

    use argus_checker::geometry::TriMesh;
    use nalgebra::UnitQuaternion;
    use rand::{Rng, RngExt, SeedableRng};

    use super::*;

    fn shape(rng: &mut impl Rng) -> Shape {
        let kind = rng.random_range(0..5);
        let mut len = || rng.random_range(0.02..0.6);
        match kind {
            0 => Shape::Box {
                size: Vector3::new(len(), len(), len()),
            },
            1 => Shape::Cylinder {
                radius: 0.5 * len(),
                length: len(),
            },
            2 => Shape::Capsule {
                radius: 0.5 * len(),
                length: len(),
            },
            3 => Shape::Sphere {
                radius: 0.5 * len(),
            },
            _ => Shape::Mesh(Arc::new(TriMesh {
                vertices: (0..8)
                    .map(|k| {
                        Point3::new(
                            if k & 1 == 0 { -0.1 } else { 0.2 },
                            if k & 2 == 0 { -0.05 } else { 0.1 },
                            if k & 4 == 0 { 0.0 } else { 0.3 },
                        )
                    })
                    .collect(),
                triangles: vec![[0, 1, 2]],
            })),
        }
    }

    fn pose(rng: &mut impl Rng, spread: f64) -> Isometry3<f64> {
        let mut c = || rng.random_range(-spread..spread);
        let t = Vector3::new(c(), c(), c());
        let axis = Vector3::new(c(), c(), c() + 1e-3);
        let angle = rng.random_range(-3.2..3.2);
        Isometry3::from_parts(
            t.into(),
            UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle),
        )
    }

    #[test]
    fn bounded_pair_test_equals_the_exact_one() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let (mut hits, mut pruned, mut near_pruned) = (0, 0, 0);
        for n in 0..6000 {
            let (sa, sb) = (shape(&mut rng), shape(&mut rng));
            let a = Part::new(&sa, &pose(&mut rng, 0.2), "a").unwrap();
            let b = Part::new(&sb, &pose(&mut rng, 0.2), "b").unwrap();
            let (pa, pb) = (pose(&mut rng, 0.4), pose(&mut rng, 0.4));
            let margin = [0.0, 0.005, 0.02, 0.1][n % 4];
            // The reference: bounding spheres, then parry.
            let exact =
                !spheres_apart(&a, &pa, &b, &pb, margin) && parry_hit(&a, &pa, &b, &pb, margin);
            let bounded = parts_hit(&a, &pa, &b, &pb, margin);
            assert_eq!(
                bounded, exact,
                "pair {n}: {sa:?} at {pa:?}, {sb:?} at {pb:?}, margin {margin}"
            );
            hits += usize::from(exact);
            let spheres = (pa * a.center - pb * b.center).norm() <= a.radius + b.radius + margin;
            let skip = far_apart(&a.bound, &pa, &b.bound, &pb, margin);
            pruned += usize::from(spheres && skip);
            // Skipped although parry's distance is within 2 cm beyond the margin.
            let close = query::distance(
                &(pa * a.local),
                a.shape.as_ref(),
                &(pb * b.local),
                b.shape.as_ref(),
            )
            .is_ok_and(|d| d < margin + 0.02);
            near_pruned += usize::from(skip && close);
        }
        assert!(
            hits > 1000 && pruned > 500 && near_pruned > 20,
            "{hits} hits, {pruned} pruned, {near_pruned} near"
        );
    }
}
