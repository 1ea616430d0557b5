//! Exact 3-D ground truth with parry3d: the robot's geometry (primitives and meshes, any
//! configuration) against obstacle shapes, intersection and distance.

use nalgebra::Isometry3;
use parry3d_f64::shape::SharedShape;

use argus_checker::geometry::{Shape, to_parry};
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

/// The parry shape of `shape` and its frame correction (see [`to_parry`]).
pub fn parry_shape(shape: &Shape) -> Option<(SharedShape, Isometry3<f64>)> {
    to_parry(shape)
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
