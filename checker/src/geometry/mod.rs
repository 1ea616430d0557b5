//! Shapes, their conservative convex polytopes, and the workspace box.

mod convex;
mod shape;
mod workspace;

pub use convex::ConvexPiece;
pub use shape::{PlacedShape, Shape, TriMesh};
pub use workspace::WorkspaceBox;
