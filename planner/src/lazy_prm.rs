//! Lazy PRM (Bohlin & Kavraki, 2000) with a persistent roadmap and generation-keyed validity.
//!
//! Samples and edges are added unchecked. A query searches the roadmap with A*, then checks
//! only the nodes and edges of the candidate path; invalid ones are marked and the search
//! repeats. Verdicts are stored per node and edge as [`CheckState`] keyed by a *generation*
//! number. When the world changes (new camera frames), the caller bumps the generation
//! ([`LazyPrm::bump_generation`], [`LazyPrm::invalidate_all`] or [`LazyPrm::set_validity`]):
//! all verdicts become stale and are re-checked lazily — again only on candidate paths — so
//! a small change costs a handful of checks instead of a new roadmap.
//!
//! Search cost: an edge's length, except that edges found invalid in an *older* generation
//! cost `length * stale_invalid_penalty`, so routes that were free before are tried first.

use crate::error::{PlannerError, Result};
use crate::planner::Planner;
use crate::prm::{RoadmapConfig, RoadmapCore, grow_until};
use crate::roadmap::CheckState;
use crate::space::JointSpace;
use crate::status::{PlannerStatus, Solution};
use crate::termination::Termination;
use crate::validity::Validity;

/// Counts of checks a [`LazyPrm`] has made since construction (or [`LazyPrm::reset_stats`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LazyPrmStats {
    /// Node (state) checks.
    pub node_checks: u64,
    /// Edge (motion) checks.
    pub edge_checks: u64,
    /// Candidate paths rejected because a node or edge on them was invalid.
    pub rejected_paths: u64,
}

/// The Lazy PRM planner; see the [module documentation](self).
///
/// A query reports [`PlannerStatus::Timeout`] when the deadline passes without a path (while
/// candidate paths are checked, or when no more samples may be drawn), and
/// [`PlannerStatus::NoPath`] when no candidate path survives and the iteration budget or
/// `max_nodes` allows no more samples.
/// One iteration is one sample.
#[derive(Debug, Clone)]
pub struct LazyPrm<V> {
    core: RoadmapCore<V>,
    stale_invalid_penalty: f64,
    generation: u64,
    stats: LazyPrmStats,
}

/// Outcome of validating one candidate path.
enum Candidate {
    Valid,
    Rejected,
}

impl<V: Validity> LazyPrm<V> {
    /// A planner with an empty roadmap, generation 0, stale-invalid penalty 10.
    pub fn new(space: JointSpace, validity: V, config: RoadmapConfig, seed: u64) -> Result<Self> {
        Ok(Self {
            core: RoadmapCore::new(space, validity, config, seed)?,
            stale_invalid_penalty: 10.0,
            generation: 0,
            stats: LazyPrmStats::default(),
        })
    }

    /// Sets the cost multiplier (at least 1) for edges found invalid in an older generation.
    pub fn with_stale_invalid_penalty(mut self, penalty: f64) -> Result<Self> {
        if !(penalty.is_finite() && penalty >= 1.0) {
            return Err(PlannerError::InvalidParameter {
                name: "stale_invalid_penalty",
                value: penalty,
                reason: "must be finite and at least 1",
            });
        }
        self.stale_invalid_penalty = penalty;
        Ok(self)
    }

    /// The current world generation.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Declares that the world changed: every stored verdict becomes stale and will be re-checked
    /// lazily when it lies on a candidate path. Returns the new generation.
    pub fn bump_generation(&mut self) -> u64 {
        self.generation += 1;
        self.generation
    }

    /// Same as [`bump_generation`](Self::bump_generation): forget all validity verdicts while
    /// keeping the roadmap's nodes and edges.
    pub fn invalidate_all(&mut self) {
        self.bump_generation();
    }

    /// Replaces the validity checker (e.g. one built from new camera frames) and bumps the
    /// generation.
    pub fn set_validity(&mut self, validity: V) {
        self.core.validity = validity;
        self.bump_generation();
    }

    /// The validity checker.
    pub fn validity(&self) -> &V {
        &self.core.validity
    }

    /// Mutable access to the checker. If you change what it answers, call
    /// [`bump_generation`](Self::bump_generation) as well.
    pub fn validity_mut(&mut self) -> &mut V {
        &mut self.core.validity
    }

    /// Drops the roadmap entirely (keeps the generation and the random stream).
    pub fn clear(&mut self) {
        self.core.roadmap.clear();
    }

    /// Number of roadmap nodes.
    pub fn roadmap_nodes(&self) -> usize {
        self.core.roadmap.len()
    }

    /// Number of roadmap edges.
    pub fn roadmap_edges(&self) -> usize {
        self.core.roadmap.edges.len()
    }

    /// The stored verdict of edge `i` (`None` if there is no such edge).
    pub fn edge_state(&self, i: usize) -> Option<CheckState> {
        self.core.roadmap.edges.get(i).map(|e| e.state)
    }

    /// The stored verdict of node `i` (`None` if there is no such node).
    pub fn node_state(&self, i: usize) -> Option<CheckState> {
        self.core.roadmap.node_state.get(i).copied()
    }

    /// Checks made so far.
    pub fn stats(&self) -> LazyPrmStats {
        self.stats
    }

    /// Sets the check counters back to zero.
    pub fn reset_stats(&mut self) {
        self.stats = LazyPrmStats::default();
    }

    /// Adds `n` unchecked samples (each connected by unchecked edges). Deterministic.
    pub fn grow(&mut self, n: usize) {
        let mut q = vec![0.0; self.core.space.dof()];
        for _ in 0..n {
            self.core.space.sample(&mut self.core.rng, &mut q);
            self.add_unchecked(&q, CheckState::Unknown);
        }
    }

    fn add_unchecked(&mut self, q: &[f64], state: CheckState) -> usize {
        let near = self.core.roadmap.candidates(q, self.core.config.connection);
        let id = self.core.roadmap.add_node(q, state);
        for (j, d) in near {
            self.core.roadmap.add_edge(j, id, d, CheckState::Unknown);
        }
        id
    }

    /// A query endpoint: reuses an existing node at exactly `q`, else adds one.
    fn endpoint(&mut self, q: &[f64]) -> usize {
        let state = CheckState::Valid(self.generation);
        match self.core.roadmap.nn.nearest(q) {
            Some((i, 0.0)) => {
                self.core.roadmap.node_state[i] = state;
                i
            }
            _ => self.add_unchecked(q, state),
        }
    }

    fn search(&self, s: usize, g: usize) -> Option<crate::roadmap::GraphPath> {
        let gen_ = self.generation;
        let penalty = self.stale_invalid_penalty;
        let nn = &self.core.roadmap.nn;
        let states = &self.core.roadmap.node_state;
        let goal_q = nn.point(g);
        self.core.roadmap.astar(
            s,
            g,
            |e| {
                if e.state.is_invalid_in(gen_) {
                    None
                } else if e.state.is_stale_invalid(gen_) {
                    Some(e.length * penalty)
                } else {
                    Some(e.length)
                }
            },
            |i| !states[i].is_invalid_in(gen_),
            |i| self.core.space.distance(nn.point(i), goal_q),
        )
    }

    /// Checks the unknown nodes, then the unknown edges, of a candidate path (start side first),
    /// stopping at the first invalid one.
    fn validate_candidate(&mut self, path: &crate::roadmap::GraphPath) -> Candidate {
        let gen_ = self.generation;
        for &i in &path.nodes {
            if self.core.roadmap.node_state[i].is_valid_in(gen_) {
                continue;
            }
            self.stats.node_checks += 1;
            let ok = self.core.validity.is_valid(self.core.roadmap.nn.point(i));
            self.core.roadmap.node_state[i] = if ok {
                CheckState::Valid(gen_)
            } else {
                CheckState::Invalid(gen_)
            };
            if !ok {
                return Candidate::Rejected;
            }
        }
        for (k, &e) in path.edges.iter().enumerate() {
            if self.core.roadmap.edges[e].state.is_valid_in(gen_) {
                continue;
            }
            self.stats.edge_checks += 1;
            let (from, to) = (path.nodes[k], path.nodes[k + 1]);
            let nn = &self.core.roadmap.nn;
            let ok = self
                .core
                .validity
                .is_motion_valid(nn.point(from), nn.point(to));
            self.core.roadmap.edges[e].state = if ok {
                CheckState::Valid(gen_)
            } else {
                CheckState::Invalid(gen_)
            };
            if !ok {
                return Candidate::Rejected;
            }
        }
        Candidate::Valid
    }
}

impl<V: Validity> Planner for LazyPrm<V> {
    fn solve(&mut self, start: &[f64], goal: &[f64], term: &Termination) -> Result<Solution> {
        crate::planner::checked(self.query(start, goal, term), &self.core.validity)
    }

    fn name(&self) -> &'static str {
        "lazy-prm"
    }
}

impl<V: Validity> LazyPrm<V> {
    /// The query itself; [`Planner::solve`] adds the validity's failure check.
    fn query(&mut self, start: &[f64], goal: &[f64], term: &Termination) -> Result<Solution> {
        self.core.space.validate(start)?;
        self.core.space.validate(goal)?;
        self.stats.node_checks += 1;
        if !self.core.validity.is_valid(start) {
            return Ok(Solution::failed(
                PlannerStatus::StartInCollision,
                0,
                self.core.roadmap.len(),
            ));
        }
        self.stats.node_checks += 1;
        if !self.core.validity.is_valid(goal) {
            return Ok(Solution::failed(
                PlannerStatus::GoalInCollision,
                0,
                self.core.roadmap.len(),
            ));
        }
        let s = self.endpoint(start);
        let g = self.endpoint(goal);
        let attempt = |p: &mut Self, iterations| p.first_valid_path(s, g, goal, iterations, term);
        Ok(grow_until(self, |p| &p.core, term, attempt, Self::grow))
    }

    /// Tries candidate paths from node `s` to node `g` (at `goal`) until one is valid, the
    /// query is interrupted, or none is left in the current roadmap (`None`).
    fn first_valid_path(
        &mut self,
        s: usize,
        g: usize,
        goal: &[f64],
        iterations: u64,
        term: &Termination,
    ) -> Option<Solution> {
        while let Some(path) = self.search(s, g) {
            match self.validate_candidate(&path) {
                Candidate::Valid => {
                    let mut waypoints = self.core.roadmap.waypoints(&path);
                    if waypoints.len() == 1 {
                        waypoints.push(goal.to_vec());
                    }
                    return Some(Solution {
                        status: PlannerStatus::Found,
                        path: waypoints,
                        iterations,
                        nodes: self.core.roadmap.len(),
                    });
                }
                Candidate::Rejected => {
                    self.stats.rejected_paths += 1;
                    if term.interrupted() {
                        return Some(Solution::failed(
                            term.interrupted_status(),
                            iterations,
                            self.core.roadmap.len(),
                        ));
                    }
                }
            }
        }
        None
    }
}
