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

/// The robot's `source` geometry at `q` as solids (attached shapes included). Converts every
/// shape (a mesh's convex hull is computed): for many configurations use [`RobotBody`].
pub fn robot_solids(robot: &RobotModel, source: GeometrySource, q: &[f64]) -> Vec<Solid> {
    RobotBody::new(robot, source).at(robot, q)
}

/// A robot's geometry converted for parry once, placed at any configuration.
#[derive(Clone)]
pub struct RobotBody {
    /// Per shape: its link, the parry shape and the link-from-shape pose (frame fix included).
    parts: Vec<(usize, SharedShape, Isometry3<f64>)>,
}

impl std::fmt::Debug for RobotBody {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "RobotBody({} parts)", self.parts.len())
    }
}

impl RobotBody {
    /// The `source` geometry of `robot` (attached shapes included).
    pub fn new(robot: &RobotModel, source: GeometrySource) -> Self {
        let parts = robot
            .shapes(source)
            .into_iter()
            .filter_map(|(link, ps)| {
                let (shape, fix) = parry_shape(&ps.shape)?;
                Some((link, shape, ps.origin * fix))
            })
            .collect();
        RobotBody { parts }
    }

    /// The solids at configuration `q` of `robot` (the model this body was made from).
    pub fn at(&self, robot: &RobotModel, q: &[f64]) -> Vec<Solid> {
        let mut poses = Vec::new();
        robot.link_poses(q, &mut poses);
        self.parts
            .iter()
            .map(|(link, shape, origin)| Solid {
                shape: shape.clone(),
                pose: poses[*link] * origin,
            })
            .collect()
    }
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
            d = d.min(pair_distance(x, y));
        }
    }
    d
}

/// Distance between two solids (0 when they intersect or the query fails).
///
/// parry3d 0.25's `query::distance` overestimates the gap between two cuboids (its
/// cuboid–cuboid special case; dimforge/parry#431, fixed only in releases built on glam), while
/// `query::closest_points` gets it right. The smaller of the two is taken: an
/// underestimate only makes the suite stricter (less clearance for a path, fewer
/// configurations counted as clear), an overestimate would hide contacts.
pub fn pair_distance(x: &Solid, y: &Solid) -> f64 {
    use parry3d_f64::query::{self, ClosestPoints};
    let (sx, sy) = (x.shape.as_ref(), y.shape.as_ref());
    let direct = query::distance(&x.pose, sx, &y.pose, sy).unwrap_or(0.0);
    let closest = match query::closest_points(&x.pose, sx, &y.pose, sy, f64::MAX) {
        Ok(ClosestPoints::WithinMargin(p, q)) => (p - q).norm(),
        Ok(ClosestPoints::Disjoint) => direct,
        Ok(ClosestPoints::Intersecting) | Err(_) => 0.0,
    };
    direct.min(closest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};
    use parry3d_f64::shape::Cuboid;
    use rand::{RngExt, SeedableRng};

    fn cuboid(h: [f64; 3], pose: Isometry3<f64>) -> Solid {
        Solid {
            shape: SharedShape::new(Cuboid::new(Vector3::from(h))),
            pose,
        }
    }

    #[test]
    fn cuboid_gaps_are_not_overestimated() {
        // The case parry 0.25's cuboid distance gets wrong: a tall box 1 cm beside a small one
        // (it answers 0.93 m).
        let a = cuboid([0.15, 0.15, 0.5], Isometry3::translation(0.4, 0.2, 0.501));
        let b = cuboid([0.04, 0.04, 0.04], Isometry3::translation(0.4, 0.0, 0.041));
        assert!((pair_distance(&a, &b) - 0.01).abs() < 1e-9);
        assert!((pair_distance(&b, &a) - 0.01).abs() < 1e-9);
        // Random rotated pairs against GJK on the same shapes as plain support maps.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
        for _ in 0..500 {
            let ha = [r(0.01, 0.5), r(0.01, 0.5), r(0.01, 0.5)];
            let hb = [r(0.01, 0.5), r(0.01, 0.5), r(0.01, 0.5)];
            let pa = Isometry3::from_parts(
                Vector3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)).into(),
                UnitQuaternion::from_euler_angles(r(-3.0, 3.0), r(-3.0, 3.0), r(-3.0, 3.0)),
            );
            let pb = Isometry3::from_parts(
                Vector3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)).into(),
                UnitQuaternion::from_euler_angles(r(-3.0, 3.0), r(-3.0, 3.0), r(-3.0, 3.0)),
            );
            let (a, b) = (cuboid(ha, pa), cuboid(hb, pb));
            let (ca, cb) = (
                Cuboid::new(Vector3::from(ha)),
                Cuboid::new(Vector3::from(hb)),
            );
            let gjk = parry3d_f64::query::details::distance_support_map_support_map(
                &(pa.inverse() * pb),
                &ca,
                &cb,
            );
            let d = pair_distance(&a, &b);
            assert!(d <= gjk + 1e-6, "{d} > GJK {gjk}");
            assert!(d >= gjk - 1e-6, "{d} < GJK {gjk}");
        }
    }
}
