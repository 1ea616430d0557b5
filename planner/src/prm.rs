//! PRM (Kavraki et al., 1996): a roadmap of valid samples joined by valid straight motions,
//! searched with A*. Multi-query: the roadmap persists across [`Planner::solve`] calls.
//!
//! Construction is deterministic for a seed even though checks run in parallel (rayon): each
//! batch of samples is drawn sequentially, the samples are checked in parallel, valid ones are
//! inserted in index order, their candidate edges are checked in parallel, and valid edges are
//! added in index order.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::error::{PlannerError, Result};
use crate::planner::{Planner, check_query};
use crate::roadmap::{CheckState, Connection, Roadmap};
use crate::space::JointSpace;
use crate::status::{PlannerStatus, Solution};
use crate::termination::Termination;
use crate::validity::Validity;

/// Parameters shared by [`Prm`] and [`crate::LazyPrm`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadmapConfig {
    /// How new nodes choose connection candidates.
    pub connection: Connection,
    /// Samples drawn per growth step (the unit of parallel checking). At least 1.
    pub batch: usize,
    /// The roadmap stops growing at this many nodes; a query then reports `NoPath`.
    pub max_nodes: usize,
}

impl Default for RoadmapConfig {
    /// 10 nearest neighbours, batches of 64 samples, at most 100 000 nodes.
    fn default() -> Self {
        Self {
            connection: Connection::KNearest(10),
            batch: 64,
            max_nodes: 100_000,
        }
    }
}

impl RoadmapConfig {
    /// Samples the next growth step draws, or `None` when the budget `term` or the node cap
    /// is reached (then the query ends with no path).
    pub(crate) fn next_batch(
        &self,
        term: &Termination,
        iterations: u64,
        nodes: usize,
    ) -> Option<usize> {
        if term.should_stop(iterations) || nodes >= self.max_nodes {
            return None;
        }
        let room = self.max_nodes.saturating_sub(nodes);
        Some(
            (self.batch as u64)
                .min(term.remaining_iterations(iterations))
                .min(room as u64)
                .max(1) as usize,
        )
    }

    /// How a query ends that found no path when [`next_batch`](Self::next_batch) allows no
    /// more samples: [`PlannerStatus::Timeout`] when the deadline has passed (more time might
    /// have found one), [`PlannerStatus::Cancelled`] when cancelled, else [`PlannerStatus::NoPath`] (the iteration budget or the node cap
    /// is spent).
    pub(crate) fn exhausted(&self, term: &Termination) -> PlannerStatus {
        if term.interrupted() {
            term.interrupted_status()
        } else {
            PlannerStatus::NoPath
        }
    }

    pub(crate) fn validate(&self) -> Result<()> {
        self.connection.validate()?;
        if self.batch == 0 {
            return Err(PlannerError::InvalidParameter {
                name: "batch",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        Ok(())
    }
}

/// What [`Prm`] and [`crate::LazyPrm`] both hold: the space, the validity, the configuration,
/// the roadmap and the sampling stream.
#[derive(Debug, Clone)]
pub(crate) struct RoadmapCore<V> {
    pub space: JointSpace,
    pub validity: V,
    pub config: RoadmapConfig,
    pub roadmap: Roadmap,
    pub rng: ChaCha8Rng,
}

impl<V> RoadmapCore<V> {
    /// An empty roadmap over `space` and a sampling stream seeded with `seed`, after checking
    /// `config`.
    pub(crate) fn new(
        space: JointSpace,
        validity: V,
        config: RoadmapConfig,
        seed: u64,
    ) -> Result<Self> {
        config.validate()?;
        Ok(Self {
            roadmap: Roadmap::new(&space),
            space,
            validity,
            config,
            rng: ChaCha8Rng::seed_from_u64(seed),
        })
    }
}

/// The growth loop of a roadmap query: `attempt` answers from the roadmap as it stands
/// (`Some`: a path, or an early end), else `grow` adds the next batch of samples that
/// [`RoadmapConfig::next_batch`] allows and `attempt` runs again; when no batch may be drawn
/// the query ends as [`RoadmapConfig::exhausted`] says. `attempt` is told the samples drawn
/// so far (the query's iterations).
pub(crate) fn grow_until<P, V>(
    planner: &mut P,
    core: fn(&P) -> &RoadmapCore<V>,
    term: &Termination,
    mut attempt: impl FnMut(&mut P, u64) -> Option<Solution>,
    grow: fn(&mut P, usize),
) -> Solution {
    let mut iterations = 0u64;
    loop {
        if let Some(done) = attempt(planner, iterations) {
            return done;
        }
        let c = core(planner);
        let Some(n) = c.config.next_batch(term, iterations, c.roadmap.len()) else {
            return Solution::failed(c.config.exhausted(term), iterations, c.roadmap.len());
        };
        grow(planner, n);
        iterations += n as u64;
    }
}

/// Union-find over roadmap nodes, to know when start and goal are connected.
#[derive(Debug, Clone, Default)]
struct Components {
    parent: Vec<u32>,
}

impl Components {
    fn push(&mut self) {
        self.parent.push(self.parent.len() as u32);
    }

    fn find(&mut self, mut i: usize) -> usize {
        while self.parent[i] as usize != i {
            let gp = self.parent[self.parent[i] as usize];
            self.parent[i] = gp;
            i = gp as usize;
        }
        i
    }

    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
            self.parent[hi] = lo as u32;
        }
    }
}

/// The probabilistic roadmap planner. Every node and edge in the roadmap has been checked.
///
/// A query adds start and goal as roadmap nodes, then grows the roadmap in batches until they
/// are in one connected component (then A* gives the shortest roadmap path), the termination
/// condition holds, or the roadmap reaches `max_nodes` ([`PlannerStatus::Timeout`] when the
/// deadline passed, else [`PlannerStatus::NoPath`]). One iteration is one sample.
#[derive(Debug, Clone)]
pub struct Prm<V> {
    core: RoadmapCore<V>,
    components: Components,
}

impl<V: Validity + Sync> Prm<V> {
    /// A planner with an empty roadmap.
    pub fn new(space: JointSpace, validity: V, config: RoadmapConfig, seed: u64) -> Result<Self> {
        Ok(Self {
            core: RoadmapCore::new(space, validity, config, seed)?,
            components: Components::default(),
        })
    }

    /// Number of roadmap nodes.
    pub fn roadmap_nodes(&self) -> usize {
        self.core.roadmap.len()
    }

    /// Number of roadmap edges.
    pub fn roadmap_edges(&self) -> usize {
        self.core.roadmap.edges.len()
    }

    /// Drops the roadmap (required after the world changes; see [`crate::LazyPrm`] for a
    /// planner that re-checks lazily instead).
    pub fn clear(&mut self) {
        self.core.roadmap.clear();
        self.components = Components::default();
    }

    /// Replaces the validity checker and drops the now-stale roadmap.
    pub fn set_validity(&mut self, validity: V) {
        self.core.validity = validity;
        self.clear();
    }

    /// The validity checker.
    pub fn validity(&self) -> &V {
        &self.core.validity
    }

    /// Grows the roadmap by `n` samples (each one iteration). Returns nothing; deterministic.
    pub fn grow(&mut self, n: usize) {
        let dof = self.core.space.dof();
        let mut samples = vec![vec![0.0; dof]; n];
        for s in samples.iter_mut() {
            self.core.space.sample(&mut self.core.rng, s);
        }
        let validity = &self.core.validity;
        let ok: Vec<bool> = samples.par_iter().map(|q| validity.is_valid(q)).collect();
        let valid: Vec<Vec<f64>> = samples
            .into_iter()
            .zip(ok)
            .filter_map(|(q, ok)| ok.then_some(q))
            .collect();
        self.insert_checked(&valid);
    }

    /// Inserts already-valid configurations as nodes and connects them; returns their indices.
    fn insert_checked(&mut self, qs: &[Vec<f64>]) -> Vec<usize> {
        let mut ids = Vec::with_capacity(qs.len());
        let mut candidates: Vec<(usize, usize, f64)> = Vec::new();
        for q in qs {
            let near = self.core.roadmap.candidates(q, self.core.config.connection);
            let id = self.core.roadmap.add_node(q, CheckState::Valid(0));
            self.components.push();
            candidates.extend(near.into_iter().map(|(j, d)| (id, j, d)));
            ids.push(id);
        }
        let validity = &self.core.validity;
        let nn = &self.core.roadmap.nn;
        let ok: Vec<bool> = candidates
            .par_iter()
            .map(|&(a, b, _)| validity.is_motion_valid(nn.point(b), nn.point(a)))
            .collect();
        for (&(a, b, d), ok) in candidates.iter().zip(ok) {
            if ok {
                self.core.roadmap.add_edge(a, b, d, CheckState::Valid(0));
                self.components.union(a, b);
            }
        }
        ids
    }
}

impl<V: Validity + Sync> Planner for Prm<V> {
    fn solve(&mut self, start: &[f64], goal: &[f64], term: &Termination) -> Result<Solution> {
        crate::planner::checked(self.query(start, goal, term), &self.core.validity)
    }

    fn name(&self) -> &'static str {
        "prm"
    }
}

impl<V: Validity + Sync> Prm<V> {
    /// The query itself; [`Planner::solve`] adds the validity's failure check.
    fn query(&mut self, start: &[f64], goal: &[f64], term: &Termination) -> Result<Solution> {
        if let Some(status) = check_query(&self.core.space, &self.core.validity, start, goal)? {
            return Ok(Solution::failed(status, 0, self.core.roadmap.len()));
        }
        let ids = self.insert_checked(&[start.to_vec(), goal.to_vec()]);
        let (s, g) = (ids[0], ids[1]);
        let attempt = |p: &mut Self, iterations| p.connected_path(s, g, iterations);
        Ok(grow_until(self, |p| &p.core, term, attempt, Self::grow))
    }

    /// The shortest roadmap path from node `s` to node `g` once they are connected.
    fn connected_path(&mut self, s: usize, g: usize, iterations: u64) -> Option<Solution> {
        if self.components.find(s) != self.components.find(g) {
            return None;
        }
        let space = &self.core.space;
        let nn = &self.core.roadmap.nn;
        let goal_q = nn.point(g);
        let found = self.core.roadmap.astar(
            s,
            g,
            |e| Some(e.length),
            |_| true,
            |i| space.distance(nn.point(i), goal_q),
        )?;
        Some(Solution {
            status: PlannerStatus::Found,
            path: self.core.roadmap.waypoints(&found),
            iterations,
            nodes: self.core.roadmap.len(),
        })
    }
}
