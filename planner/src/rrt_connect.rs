//! RRT-Connect (Kuffner & LaValle, 2000): two trees, rooted at start and goal, grown toward
//! random samples and greedily toward each other.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::{Result, require_positive as positive};
use crate::nn::KdTree;
use crate::planner::{Planner, check_query};
use crate::space::JointSpace;
use crate::status::{PlannerStatus, Solution};
use crate::termination::Termination;
use crate::validity::Validity;

/// One search tree: points in a k-d tree plus a parent index per node (root's parent is itself).
struct Tree {
    nn: KdTree,
    parent: Vec<usize>,
}

impl Tree {
    fn new(space: &JointSpace, root: &[f64]) -> Self {
        let mut nn = KdTree::for_space(space);
        nn.insert(root);
        Self {
            nn,
            parent: vec![0],
        }
    }

    fn add(&mut self, q: &[f64], parent: usize) -> usize {
        self.parent.push(parent);
        self.nn.insert(q)
    }

    /// Waypoints from node `i` up to the root.
    fn branch(&self, mut i: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.nn.point(i).to_vec()];
        while self.parent[i] != i {
            i = self.parent[i];
            out.push(self.nn.point(i).to_vec());
        }
        out
    }
}

/// Outcome of one extension step.
enum Extend {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

/// RRT-Connect with a maximum step length (`range`) in joint-space distance.
///
/// Each iteration draws one sample, extends one tree toward it by at most `range`, then
/// repeatedly extends the other tree toward the new node until it reaches it or is blocked;
/// the trees then swap roles. Random numbers come from a ChaCha8 generator seeded at
/// construction, so an iteration-limited query is reproducible (see [`Termination`]). On
/// budget exhaustion the status is [`PlannerStatus::Timeout`].
#[derive(Debug, Clone)]
pub struct RrtConnect<V> {
    space: JointSpace,
    validity: V,
    range: f64,
    rng: ChaCha8Rng,
}

impl<V: Validity> RrtConnect<V> {
    /// A planner in `space` using `validity`, extending by at most `range` per step.
    pub fn new(space: JointSpace, validity: V, range: f64, seed: u64) -> Result<Self> {
        Ok(Self {
            space,
            validity,
            range: positive("range", range)?,
            rng: ChaCha8Rng::seed_from_u64(seed),
        })
    }

    /// A planner whose range is 20% of the space's diagonal (OMPL's default heuristic).
    pub fn with_default_range(space: JointSpace, validity: V, seed: u64) -> Result<Self> {
        let range = 0.2 * space.distance(space.lower(), space.upper());
        Self::new(space, validity, range.max(f64::MIN_POSITIVE), seed)
    }

    /// The maximum extension step.
    pub fn range(&self) -> f64 {
        self.range
    }

    /// Restarts the random stream from `seed`.
    pub fn reseed(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
    }

    /// The validity checker.
    pub fn validity(&self) -> &V {
        &self.validity
    }

    /// Mutable access to the validity checker (e.g. to load new camera frames).
    pub fn validity_mut(&mut self) -> &mut V {
        &mut self.validity
    }

    /// The joint space.
    pub fn space(&self) -> &JointSpace {
        &self.space
    }

    fn extend(&self, tree: &mut Tree, target: &[f64], scratch: &mut [f64]) -> Extend {
        let Some((near, d)) = tree.nn.nearest(target) else {
            return Extend::Trapped;
        };
        let reached = d <= self.range;
        if reached {
            scratch.copy_from_slice(target);
        } else {
            let near_q = tree.nn.point(near);
            self.space
                .interpolate(near_q, target, self.range / d, scratch);
        }
        if d == 0.0 {
            return Extend::Reached(near);
        }
        if !self.validity.is_motion_valid(tree.nn.point(near), scratch) {
            return Extend::Trapped;
        }
        let new = tree.add(scratch, near);
        if reached {
            Extend::Reached(new)
        } else {
            Extend::Advanced(new)
        }
    }
}

impl<V: Validity> Planner for RrtConnect<V> {
    fn solve(&mut self, start: &[f64], goal: &[f64], term: &Termination) -> Result<Solution> {
        crate::planner::checked(self.query(start, goal, term), &self.validity)
    }

    fn name(&self) -> &'static str {
        "rrt-connect"
    }
}

impl<V: Validity> RrtConnect<V> {
    /// The query itself; [`Planner::solve`] adds the validity's failure check.
    fn query(&mut self, start: &[f64], goal: &[f64], term: &Termination) -> Result<Solution> {
        if let Some(status) = check_query(&self.space, &self.validity, start, goal)? {
            return Ok(Solution::failed(status, 0, 0));
        }
        if self.space.distance(start, goal) == 0.0 {
            return Ok(Solution {
                status: PlannerStatus::Found,
                path: vec![start.to_vec(), goal.to_vec()],
                iterations: 0,
                nodes: 1,
            });
        }
        let dof = self.space.dof();
        let mut trees = [Tree::new(&self.space, start), Tree::new(&self.space, goal)];
        let mut sample = vec![0.0; dof];
        let mut scratch = vec![0.0; dof];
        let mut target = vec![0.0; dof];
        let mut iterations = 0u64;
        // `a` is the index of the tree extended toward the sample this iteration.
        let mut a = 0usize;
        while !term.should_stop(iterations) {
            iterations += 1;
            self.space.sample(&mut self.rng, &mut sample);
            let (ta, tb) = if a == 0 {
                let [x, y] = &mut trees;
                (x, y)
            } else {
                let [x, y] = &mut trees;
                (y, x)
            };
            let new_a = match self.extend(ta, &sample, &mut scratch) {
                Extend::Trapped => None,
                Extend::Advanced(i) | Extend::Reached(i) => Some(i),
            };
            if let Some(new_a) = new_a {
                target.copy_from_slice(ta.nn.point(new_a));
                // Connect: extend the other tree toward the new node until reached or trapped.
                loop {
                    match self.extend(tb, &target, &mut scratch) {
                        Extend::Trapped => break,
                        Extend::Advanced(_) => {}
                        Extend::Reached(new_b) => {
                            let (from_start, from_goal) = if a == 0 {
                                (new_a, new_b)
                            } else {
                                (new_b, new_a)
                            };
                            let mut path = trees[0].branch(from_start);
                            path.reverse();
                            let mut rest = trees[1].branch(from_goal);
                            // The meeting point appears at the end of one branch and the start
                            // of the other.
                            rest.remove(0);
                            path.extend(rest);
                            let nodes = trees[0].nn.len() + trees[1].nn.len();
                            return Ok(Solution {
                                status: PlannerStatus::Found,
                                path,
                                iterations,
                                nodes,
                            });
                        }
                    }
                    if term.interrupted() {
                        break;
                    }
                }
            }
            a = 1 - a;
        }
        let nodes = trees[0].nn.len() + trees[1].nn.len();
        let status = if term.cancelled() {
            PlannerStatus::Cancelled
        } else {
            PlannerStatus::Timeout
        };
        Ok(Solution::failed(status, iterations, nodes))
    }
}
