//! The cell crate's one error type: the planner's and the checker's errors, and the known
//! geometry's own (links, objects, shapes it cannot use).

use std::sync::Arc;

use argus_checker::CheckerError;
use argus_planner::PlannerError;

/// Everything that can go wrong when joining the planner to a robot and its cameras.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CellError {
    /// A planner input was refused (bounds, limits, parameters).
    #[error(transparent)]
    Planner(#[from] PlannerError),
    /// The image checker refused its input (frames, joint state, scene).
    #[error("checker: {0}")]
    Checker(#[source] SharedCheckerError),
    /// A link name (e.g. in a list of disabled collision pairs) is not a link of the robot.
    #[error("unknown link '{name}'")]
    UnknownLink {
        /// The name that was given.
        name: String,
    },
    /// An object name (e.g. in a list of ignored contacts) is not a known static object.
    #[error("unknown static object '{name}'")]
    UnknownObject {
        /// The name that was given.
        name: String,
    },
    /// Collision geometry that cannot be used: invalid sizes, a non-finite pose, a mesh whose
    /// convex hull is degenerate, or a duplicated object name.
    #[error("geometry of {owner}: {reason}")]
    InvalidGeometry {
        /// The owner, e.g. `link 'forearm'` or `object 'table'`.
        owner: String,
        /// What is wrong.
        reason: String,
    },
}

/// A [`CheckerError`] shared so that [`CellError`] stays `Clone`; two are equal when they are
/// the same error.
#[derive(Debug, Clone)]
pub struct SharedCheckerError(pub Arc<CheckerError>);

impl PartialEq for SharedCheckerError {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

impl std::fmt::Display for SharedCheckerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for SharedCheckerError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}

impl From<CheckerError> for CellError {
    fn from(e: CheckerError) -> Self {
        CellError::Checker(SharedCheckerError(Arc::new(e)))
    }
}

/// Shorthand for results carrying a [`CellError`].
pub type Result<T> = std::result::Result<T, CellError>;
