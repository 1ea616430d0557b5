//! The common planner interface, planner selection by name, and shared query checks.

use std::fmt;
use std::str::FromStr;

use crate::error::{PlannerError, Result};
use crate::lazy_prm::LazyPrm;
use crate::prm::{Prm, RoadmapConfig};
use crate::rrt_connect::RrtConnect;
use crate::space::JointSpace;
use crate::status::{PlannerStatus, Solution};
use crate::termination::Termination;
use crate::validity::{StateValidity, Validity, check_failure};

/// A single-query or multi-query motion planner in a joint space.
pub trait Planner {
    /// Plans from `start` to `goal` within budget `term`.
    ///
    /// Returns `Err` only for malformed input (wrong length, NaN, out of bounds). Collision and
    /// budget outcomes are reported in [`Solution::status`]; when it is
    /// [`PlannerStatus::Found`], `path` runs from `start` to `goal` and every segment passed
    /// the planner's motion validity check.
    fn solve(&mut self, start: &[f64], goal: &[f64], term: &Termination) -> Result<Solution>;

    /// The planner's name as accepted by [`PlannerKind::parse`].
    fn name(&self) -> &'static str;
}

/// `solution`, or the first error `validity` met while it was found ([`check_failure`]):
/// what every planner's [`Planner::solve`] returns around its own query, so a broken check is
/// never taken for a collision.
pub(crate) fn checked<V: StateValidity + ?Sized>(
    solution: Result<Solution>,
    validity: &V,
) -> Result<Solution> {
    let solution = solution?;
    check_failure(validity)?;
    Ok(solution)
}

/// The planners this crate provides.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlannerKind {
    /// Bidirectional RRT-Connect ([`crate::RrtConnect`]).
    RrtConnect,
    /// Probabilistic roadmap ([`crate::Prm`]).
    Prm,
    /// Lazy probabilistic roadmap with a persistent roadmap ([`crate::LazyPrm`]).
    LazyPrm,
}

impl PlannerKind {
    /// Every kind, in a stable order.
    pub const ALL: [PlannerKind; 3] = [Self::RrtConnect, Self::Prm, Self::LazyPrm];

    /// Parses `rrt-connect`, `prm` or `lazy-prm` (case-insensitive; `_` is accepted for `-`).
    pub fn parse(name: &str) -> Result<Self> {
        match name.trim().to_ascii_lowercase().replace('_', "-").as_str() {
            "rrt-connect" | "rrtconnect" => Ok(Self::RrtConnect),
            "prm" => Ok(Self::Prm),
            "lazy-prm" | "lazyprm" => Ok(Self::LazyPrm),
            _ => Err(PlannerError::UnknownPlanner {
                name: name.to_string(),
            }),
        }
    }

    /// The canonical name: `rrt-connect`, `prm` or `lazy-prm`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::RrtConnect => "rrt-connect",
            Self::Prm => "prm",
            Self::LazyPrm => "lazy-prm",
        }
    }
}

impl fmt::Display for PlannerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for PlannerKind {
    type Err = PlannerError;

    fn from_str(s: &str) -> Result<Self> {
        Self::parse(s)
    }
}

/// Any of the crate's planners, chosen at run time by [`PlannerKind`] (static dispatch).
#[derive(Debug, Clone)]
pub enum AnyPlanner<V> {
    /// An [`RrtConnect`] planner.
    RrtConnect(RrtConnect<V>),
    /// A [`Prm`] planner.
    Prm(Prm<V>),
    /// A [`LazyPrm`] planner.
    LazyPrm(LazyPrm<V>),
}

impl<V: Validity + Sync> AnyPlanner<V> {
    /// Builds a planner of `kind` with default parameters: RRT-Connect range 20% of the space
    /// diagonal, roadmaps with [`RoadmapConfig::default`].
    pub fn new(kind: PlannerKind, space: JointSpace, validity: V, seed: u64) -> Result<Self> {
        Ok(match kind {
            PlannerKind::RrtConnect => {
                Self::RrtConnect(RrtConnect::with_default_range(space, validity, seed)?)
            }
            PlannerKind::Prm => {
                Self::Prm(Prm::new(space, validity, RoadmapConfig::default(), seed)?)
            }
            PlannerKind::LazyPrm => Self::LazyPrm(LazyPrm::new(
                space,
                validity,
                RoadmapConfig::default(),
                seed,
            )?),
        })
    }

    /// Which planner this is.
    pub fn kind(&self) -> PlannerKind {
        match self {
            Self::RrtConnect(_) => PlannerKind::RrtConnect,
            Self::Prm(_) => PlannerKind::Prm,
            Self::LazyPrm(_) => PlannerKind::LazyPrm,
        }
    }
}

impl<V: Validity + Sync> Planner for AnyPlanner<V> {
    fn solve(&mut self, start: &[f64], goal: &[f64], term: &Termination) -> Result<Solution> {
        match self {
            Self::RrtConnect(p) => p.solve(start, goal, term),
            Self::Prm(p) => p.solve(start, goal, term),
            Self::LazyPrm(p) => p.solve(start, goal, term),
        }
    }

    fn name(&self) -> &'static str {
        self.kind().as_str()
    }
}

/// Validates a query's start and goal against the space, then checks their validity.
///
/// Returns `Ok(Some(status))` if the start or goal is in collision.
pub(crate) fn check_query<V: StateValidity>(
    space: &JointSpace,
    validity: &V,
    start: &[f64],
    goal: &[f64],
) -> Result<Option<PlannerStatus>> {
    space.validate(start)?;
    space.validate(goal)?;
    if !validity.is_valid(start) {
        return Ok(Some(PlannerStatus::StartInCollision));
    }
    if !validity.is_valid(goal) {
        return Ok(Some(PlannerStatus::GoalInCollision));
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_names() {
        for k in PlannerKind::ALL {
            assert_eq!(PlannerKind::parse(k.as_str()), Ok(k));
            assert_eq!(k.to_string().parse::<PlannerKind>(), Ok(k));
        }
        assert_eq!(PlannerKind::parse("Lazy_PRM"), Ok(PlannerKind::LazyPrm));
        assert!(matches!(
            PlannerKind::parse("rrt*"),
            Err(PlannerError::UnknownPlanner { .. })
        ));
    }
}
