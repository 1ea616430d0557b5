//! Shapes, their conservative convex polytopes, and the workspace box.

mod convex;
mod parry_shape;
mod shape;
mod workspace;

pub use convex::{ConvexPiece, Edge};
pub use parry_shape::to_parry;
pub use shape::{PlacedShape, Shape, TriMesh};
pub use workspace::WorkspaceBox;
