//! The one conversion from this crate's shapes to parry3d shapes (for exact 3-D queries).

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, SharedShape};

use super::shape::Shape;

/// The parry shape of `shape` and the correction from parry's frame to the shape's own
/// (parry's cylinders and capsules run along y, ours along z): place the parry shape at
/// `pose * correction`. Meshes become their convex hull; `None` when that is degenerate.
pub fn to_parry(shape: &Shape) -> Option<(SharedShape, Isometry3<f64>)> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    #[test]
    fn cylinders_and_capsules_run_along_z() {
        for shape in [
            Shape::Cylinder {
                radius: 0.1,
                length: 1.0,
            },
            Shape::Capsule {
                radius: 0.1,
                length: 1.0,
            },
        ] {
            let (s, fix) = to_parry(&shape).unwrap();
            assert!(s.contains_point(&fix, &Point3::new(0.0, 0.0, 0.45)));
            assert!(!s.contains_point(&fix, &Point3::new(0.0, 0.45, 0.0)));
        }
    }
}
