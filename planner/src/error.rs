//! The planner's one error type: structured values naming the joint, parameter or name at fault.

/// Everything that can go wrong when building a joint space or planner, or asking a query.
///
/// Collision outcomes (start or goal in collision, no path, timeout) are *not* errors: they are
/// reported through [`crate::PlannerStatus`]. Errors are reserved for malformed input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlannerError {
    /// A configuration (or a per-joint vector) has the wrong number of entries.
    #[error("configuration has {input} joints, the space has {required}")]
    DofMismatch {
        /// Length of the vector that was passed in.
        input: usize,
        /// Number of joints the space has.
        required: usize,
    },
    /// A joint value lies outside the space's bounds.
    #[error("joint {joint} = {value:?} is outside [{min:?}, {max:?}]")]
    OutOfBounds {
        /// Index of the joint.
        joint: usize,
        /// The offending value.
        value: f64,
        /// Lower bound of the joint.
        min: f64,
        /// Upper bound of the joint.
        max: f64,
    },
    /// A joint value (or bound, or weight) is NaN or infinite.
    #[error("joint {joint} = {value:?} is not finite")]
    NotFinite {
        /// Index of the joint.
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// A joint's bounds are not ordered (`lower > upper`).
    #[error("joint {joint} has lower bound {lower:?} above upper bound {upper:?}")]
    InvertedBounds {
        /// Index of the joint.
        joint: usize,
        /// The lower bound given.
        lower: f64,
        /// The upper bound given.
        upper: f64,
    },
    /// A joint space with zero joints was requested.
    #[error("a joint space needs at least one joint")]
    EmptySpace,
    /// A per-joint distance weight is negative, zero, or not finite.
    #[error("weight of joint {joint} = {value:?} must be finite and positive")]
    InvalidWeight {
        /// Index of the joint.
        joint: usize,
        /// The offending weight.
        value: f64,
    },
    /// A numeric planner parameter is out of its allowed range.
    #[error("parameter {name} = {value:?} is invalid: {reason}")]
    InvalidParameter {
        /// Name of the parameter, e.g. `range`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the parameter must satisfy.
        reason: &'static str,
    },
    /// A planner name did not match any known planner.
    #[error("unknown planner '{name}' (expected rrt-connect, prm or lazy-prm)")]
    UnknownPlanner {
        /// The name that was given.
        name: String,
    },
    /// A joint's velocity or acceleration limit is zero, negative, or not finite.
    #[error("{kind} limit of joint {joint} = {value:?} must be finite and positive")]
    InvalidLimit {
        /// Index of the joint.
        joint: usize,
        /// Which limit: `velocity` or `acceleration`.
        kind: &'static str,
        /// The offending limit.
        value: f64,
    },
    /// A path to be timed has no waypoints.
    #[error("the path has no waypoints")]
    EmptyPath,
    /// A path waypoint has the wrong number of joints.
    #[error("waypoint {waypoint} has {input} joints, expected {required}")]
    WaypointDofMismatch {
        /// Index of the waypoint in the path as given.
        waypoint: usize,
        /// Number of joints the waypoint has.
        input: usize,
        /// Number of joints expected (that of the limits).
        required: usize,
    },
    /// A path waypoint has a NaN or infinite joint value.
    #[error("waypoint {waypoint}, joint {joint} = {value:?} is not finite")]
    NonFiniteWaypoint {
        /// Index of the waypoint in the path as given.
        waypoint: usize,
        /// Index of the joint.
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// A validity check met an error (e.g. the image checker refused its input): the query's
    /// verdicts cannot be trusted, neither "free" nor "in collision".
    #[error(transparent)]
    Validity(ValidityError),
    /// The time-optimal trajectory solver did not produce a usable solution.
    #[error("time-optimal solver failed: {status} after {iterations} iterations")]
    TimingSolverFailed {
        /// The solver's final status (or the reason the problem could not be set up).
        status: String,
        /// Number of interior-point iterations that were run.
        iterations: u32,
    },
}

/// An error a validity met while checking, shared so that [`PlannerError`] stays `Clone`; two
/// are equal when they are the same error.
#[derive(Debug, Clone)]
pub struct ValidityError(std::sync::Arc<dyn std::error::Error + Send + Sync>);

impl ValidityError {
    /// Wraps `error`.
    pub fn new(error: impl std::error::Error + Send + Sync + 'static) -> Self {
        ValidityError(std::sync::Arc::new(error))
    }

    /// The error itself (downcast it to the validity's own error type).
    pub fn get(&self) -> &(dyn std::error::Error + Send + Sync + 'static) {
        &*self.0
    }
}

impl PartialEq for ValidityError {
    fn eq(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

impl std::fmt::Display for ValidityError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for ValidityError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}

/// Shorthand for results carrying a [`PlannerError`].
pub type Result<T> = std::result::Result<T, PlannerError>;

/// Checks that `value` is finite and strictly positive.
///
/// # Errors
///
/// [`PlannerError::InvalidParameter`] naming `name` otherwise.
pub fn require_positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(PlannerError::InvalidParameter {
            name,
            value,
            reason: "must be finite and positive",
        })
    }
}
