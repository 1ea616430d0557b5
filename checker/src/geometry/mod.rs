//! Shapes, their conservative convex polytopes, the box's corners and triangles, and the
//! workspace box.

mod convex;
mod cuboid;
mod parry_shape;
mod shape;
mod workspace;

pub use convex::{ConvexPiece, Edge};
pub use cuboid::{BOX_FACES, box_corners, box_triangles};
pub use parry_shape::to_parry;
pub use shape::{PlacedShape, Shape, TriMesh};
pub use workspace::WorkspaceBox;
#[cfg(test)]
pub(crate) use workspace::unit_box;
