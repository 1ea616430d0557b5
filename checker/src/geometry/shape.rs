//! Geometric primitives and triangle meshes as the robot model and scenes describe them.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};

/// A triangle mesh, vertices already scaled into metres in the shape's own frame.
#[derive(Clone, Debug, PartialEq)]
pub struct TriMesh {
    /// Vertex positions.
    pub vertices: Vec<Point3<f64>>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

/// A solid shape in its own frame. Cylinders and capsules have their axis along z, centred.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// Axis-aligned box with full edge lengths `size`.
    Box {
        /// Full edge lengths along x, y, z.
        size: Vector3<f64>,
    },
    /// Sphere about the origin.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// Cylinder along z, `length` long in all, centred at the origin.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Full length along z.
        length: f64,
    },
    /// Capsule along z: the points within `radius` of the segment of `length` between the
    /// centres of its end spheres (so its full extent is `length + 2 radius`).
    Capsule {
        /// Radius.
        radius: f64,
        /// Distance between the end-sphere centres.
        length: f64,
    },
    /// Triangle mesh (represented downstream by its convex hull).
    Mesh(Arc<TriMesh>),
}

/// A shape with its pose in a parent frame (a link frame, or the world).
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedShape {
    /// The shape.
    pub shape: Shape,
    /// Parent-from-shape transform.
    pub origin: Isometry3<f64>,
}

impl Shape {
    /// Radius of a sphere about the shape's origin that contains the whole shape.
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Shape::Box { size } => 0.5 * size.norm(),
            Shape::Sphere { radius } => *radius,
            Shape::Cylinder { radius, length } => (radius * radius + 0.25 * length * length).sqrt(),
            Shape::Capsule { radius, length } => 0.5 * length + radius,
            Shape::Mesh(mesh) => mesh
                .vertices
                .iter()
                .map(|p| p.coords.norm())
                .fold(0.0, f64::max),
        }
    }

    /// Checks that every size is finite and positive; `what` names the shape in the error.
    pub fn validate(&self, what: &str) -> crate::Result<()> {
        let bad = |name: &str, v: f64| -> crate::Result<()> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(crate::CheckerError::InvalidParameter {
                    what: format!("{what} {name}"),
                    value: format!("{v:?}"),
                    reason: "must be finite and positive".into(),
                })
            }
        };
        match self {
            Shape::Box { size } => {
                for v in size.iter() {
                    bad("size", *v)?;
                }
                Ok(())
            }
            Shape::Sphere { radius } => bad("radius", *radius),
            Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
                bad("radius", *radius)?;
                if matches!(self, Shape::Capsule { .. }) && *length == 0.0 {
                    return Ok(());
                }
                bad("length", *length)
            }
            Shape::Mesh(mesh) => {
                if mesh.vertices.len() < 4 || mesh.triangles.is_empty() {
                    return Err(crate::CheckerError::InvalidParameter {
                        what: format!("{what} mesh"),
                        value: format!("{} vertices", mesh.vertices.len()),
                        reason: "a mesh needs at least 4 vertices and one triangle".into(),
                    });
                }
                if mesh
                    .vertices
                    .iter()
                    .any(|p| !p.coords.iter().all(|c| c.is_finite()))
                {
                    return Err(crate::CheckerError::InvalidParameter {
                        what: format!("{what} mesh"),
                        value: "non-finite vertex".into(),
                        reason: "vertices must be finite".into(),
                    });
                }
                Ok(())
            }
        }
    }
}
