//! Exact 3-D ground truth with parry3d: the robot's geometry (primitives and meshes, any
//! configuration) against obstacle shapes, intersection and distance.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, SharedShape};

use argus_checker::geometry::Shape;
use argus_checker::{GeometrySource, RobotModel};

/// A shape placed in the world, ready for parry queries.
#[derive(Clone)]
pub struct Solid {
    /// The parry shape.
    pub shape: SharedShape,
    /// World pose (parry's own axis conventions already corrected).
    pub pose: Isometry3<f64>,
}

impl std::fmt::Debug for Solid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Solid({:?} at {:?})",
            self.shape.shape_type(),
            self.pose.translation.vector
        )
    }
}

/// The parry shape of `shape` and the correction from parry's frame (cylinders and capsules
/// run along parry's y axis, ours along z). Meshes become their convex hull (`None` if
/// degenerate).
pub fn parry_shape(shape: &Shape) -> Option<(SharedShape, Isometry3<f64>)> {
    let y_to_z = Isometry3::from_parts(
        Default::default(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    );
    Some(match shape {
        Shape::Box { size } => (
            SharedShape::new(Cuboid::new(size / 2.0)),
            Isometry3::identity(),
        ),
        Shape::Sphere { radius } => (SharedShape::new(Ball::new(*radius)), Isometry3::identity()),
        Shape::Cylinder { radius, length } => (
            SharedShape::new(Cylinder::new(length / 2.0, *radius)),
            y_to_z,
        ),
        Shape::Capsule { radius, length } => (
            SharedShape::new(Capsule::new_y(length / 2.0, *radius)),
            y_to_z,
        ),
        Shape::Mesh(m) => (
            SharedShape::convex_hull(&m.vertices)?,
            Isometry3::identity(),
        ),
    })
}

/// `shape` at world `pose` as a [`Solid`].
pub fn solid(shape: &Shape, pose: &Isometry3<f64>) -> Option<Solid> {
    let (s, fix) = parry_shape(shape)?;
    Some(Solid {
        shape: s,
        pose: pose * fix,
    })
}

/// The robot's `source` geometry at `q` as solids (attached shapes included).
pub fn robot_solids(robot: &RobotModel, source: GeometrySource, q: &[f64]) -> Vec<Solid> {
    let mut poses = Vec::new();
    robot.link_poses(q, &mut poses);
    robot
        .shapes(source)
        .into_iter()
        .filter_map(|(link, ps)| solid(&ps.shape, &(poses[link] * ps.origin)))
        .collect()
}

/// Whether any solid of `a` intersects any solid of `b` (a failed query counts as intersecting).
pub fn intersects(a: &[Solid], b: &[Solid]) -> bool {
    a.iter().any(|x| {
        b.iter().any(|y| {
            parry3d_f64::query::intersection_test(
                &x.pose,
                x.shape.as_ref(),
                &y.pose,
                y.shape.as_ref(),
            )
            .unwrap_or(true)
        })
    })
}

/// Smallest distance between the solids of `a` and `b` (0 when they intersect; infinite when
/// either is empty).
pub fn distance(a: &[Solid], b: &[Solid]) -> f64 {
    let mut d = f64::INFINITY;
    for x in a {
        for y in b {
            let e =
                parry3d_f64::query::distance(&x.pose, x.shape.as_ref(), &y.pose, y.shape.as_ref())
                    .unwrap_or(0.0);
            d = d.min(e);
        }
    }
    d
}
