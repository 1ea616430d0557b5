//! Shapes as parry3d solids with bounding spheres: the robot's collision geometry per link
//! and the narrow-phase tests shared by the self-collision and static checks.
//!
//! Parry's cylinders and capsules run along its y axis, ours along z, so those shapes carry
//! a +90° rotation about x (as in the scenarios' ground truth). Meshes become their convex
//! hull.

use argus_checker::geometry::{Shape, to_parry};
use argus_checker::{GeometrySource, RobotModel};
use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;

use crate::error::{PlannerError, Result};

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
    pub fn new(shape: &Shape, origin: &Isometry3<f64>, owner: &str) -> Result<Self> {
        let invalid = |reason: String| PlannerError::InvalidGeometry {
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
        Ok(Self {
            shape: parry,
            local: origin * fix,
            center: Point3::from(origin.translation.vector),
            radius: shape.bounding_radius() * (1.0 + 1e-9) + 1e-12,
        })
    }
}

/// Whether parts `a` (at owner pose `pa`) and `b` (at `pb`) come closer than `margin`
/// (intersect, for `margin = 0`). A query parry does not support counts as a hit.
#[inline]
pub(crate) fn parts_hit(
    a: &Part,
    pa: &Isometry3<f64>,
    b: &Part,
    pb: &Isometry3<f64>,
    margin: f64,
) -> bool {
    let (ca, cb) = (pa * a.center, pb * b.center);
    let reach = a.radius + b.radius + margin;
    if (ca - cb).norm_squared() > reach * reach {
        return false;
    }
    let (wa, wb) = (pa * a.local, pb * b.local);
    if margin > 0.0 {
        // parry 0.25's cuboid–cuboid `distance` can overestimate a gap (dimforge/parry#431: a
        // box 1 cm from another reported 0.93 m away); `closest_points` gets it right. Either
        // query reporting a hit is a hit.
        use query::ClosestPoints;
        let (sa, sb) = (a.shape.as_ref(), b.shape.as_ref());
        match query::closest_points(&wa, sa, &wb, sb, margin) {
            Ok(ClosestPoints::Disjoint) => {
                query::distance(&wa, sa, &wb, sb).map_or(true, |d| d <= margin)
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
    pub fn new(parts: Vec<Part>) -> Self {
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
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// Whether this body at `pa` and `other` at `pb` come closer than `margin`: bounding
    /// spheres first, then part by part.
    #[inline]
    pub fn hits(
        &self,
        pa: &Isometry3<f64>,
        other: &Body,
        pb: &Isometry3<f64>,
        margin: f64,
    ) -> bool {
        if self.is_empty() || other.is_empty() {
            return false;
        }
        let reach = self.radius + other.radius + margin;
        if (pa * self.center - pb * other.center).norm_squared() > reach * reach {
            return false;
        }
        self.parts
            .iter()
            .any(|a| other.parts.iter().any(|b| parts_hit(a, pa, b, pb, margin)))
    }
}

/// The robot's `<collision>` geometry (attached shapes included) as parry solids, one body
/// per link (index = [`RobotModel::links`] index), each with a bounding sphere in the link
/// frame. Cheap to clone (shapes are shared).
#[derive(Debug, Clone)]
pub struct RobotBodies {
    pub(crate) links: Vec<Body>,
    pub(crate) names: Vec<String>,
}

impl RobotBodies {
    /// Converts `robot`'s collision geometry; a shape that cannot be converted (a degenerate
    /// mesh hull, invalid sizes) is an error naming its link.
    pub fn new(robot: &RobotModel) -> Result<Self> {
        let mut parts: Vec<Vec<Part>> = vec![Vec::new(); robot.links().len()];
        for (link, placed) in robot.shapes(GeometrySource::Collision) {
            let owner = format!("link '{}'", robot.links()[link].name);
            parts[link].push(Part::new(&placed.shape, &placed.origin, &owner)?);
        }
        Ok(Self {
            links: parts.into_iter().map(Body::new).collect(),
            names: robot.links().iter().map(|l| l.name.clone()).collect(),
        })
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
        Part {
            shape: SharedShape::new(Cuboid::new(Vector3::from(h))),
            local: Isometry3::identity(),
            center: Point3::origin(),
            radius: Vector3::from(h).norm(),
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
