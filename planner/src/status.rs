//! The outcome of a planning query: a status and, when found, the path.

use std::fmt;

/// How a planning query ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlannerStatus {
    /// A valid path from start to goal was found.
    Found,
    /// The roadmap planners spent their iteration budget (or roadmap size) without connecting
    /// start and goal: their roadmap shows no connection.
    NoPath,
    /// The time limit passed before a path was found (any planner; RRT-Connect also reports
    /// it when its iteration budget is spent, as it cannot tell "no path" from "not found
    /// yet").
    Timeout,
    /// The attempt was cancelled from outside (a
    /// [`CancelFlag`](crate::termination::CancelFlag)) before a path was found.
    Cancelled,
    /// The start configuration is itself invalid.
    StartInCollision,
    /// The goal configuration is itself invalid.
    GoalInCollision,
}

impl PlannerStatus {
    /// A stable snake-case name: `found`, `no_path`, `timeout`, `cancelled`,
    /// `start_in_collision`, `goal_in_collision`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Found => "found",
            Self::NoPath => "no_path",
            Self::Timeout => "timeout",
            Self::Cancelled => "cancelled",
            Self::StartInCollision => "start_in_collision",
            Self::GoalInCollision => "goal_in_collision",
        }
    }
}

impl fmt::Display for PlannerStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The result of [`crate::Planner::solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// How the query ended.
    pub status: PlannerStatus,
    /// Waypoints from start to goal (inclusive) when `status` is `Found`; empty otherwise.
    /// Every straight segment between consecutive waypoints passed the motion validity check.
    pub path: Vec<Vec<f64>>,
    /// Iterations used by this query (samples drawn).
    pub iterations: u64,
    /// Nodes in the planner's tree(s) or roadmap at the end of the query.
    pub nodes: usize,
}

impl Solution {
    /// `true` if a path was found.
    pub fn is_found(&self) -> bool {
        self.status == PlannerStatus::Found
    }

    /// A solution without a path.
    pub(crate) fn failed(status: PlannerStatus, iterations: u64, nodes: usize) -> Self {
        Self {
            status,
            path: Vec::new(),
            iterations,
            nodes,
        }
    }
}
