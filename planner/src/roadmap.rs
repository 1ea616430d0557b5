//! The roadmap graph shared by PRM and Lazy PRM: nodes in a k-d tree, edges with a
//! generation-keyed validity state, connection strategies, and A* search.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::error::{PlannerError, Result};
use crate::nn::KdTree;
use crate::space::JointSpace;

/// How a new roadmap node picks the existing nodes it tries to connect to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Connection {
    /// The `k` nearest existing nodes.
    KNearest(usize),
    /// Every existing node within this joint-space distance.
    Radius(f64),
}

impl Connection {
    pub(crate) fn validate(&self) -> Result<()> {
        match *self {
            Self::KNearest(0) => Err(PlannerError::InvalidParameter {
                name: "k",
                value: 0.0,
                reason: "must be at least 1",
            }),
            Self::Radius(r) if !(r.is_finite() && r > 0.0) => Err(PlannerError::InvalidParameter {
                name: "radius",
                value: r,
                reason: "must be finite and positive",
            }),
            _ => Ok(()),
        }
    }
}

/// What is known about a node's or edge's validity, keyed by the world generation in which it
/// was checked. A verdict from an older generation is stale and treated as unknown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CheckState {
    /// Never checked.
    #[default]
    Unknown,
    /// Found valid in the given generation.
    Valid(u64),
    /// Found invalid in the given generation.
    Invalid(u64),
}

impl CheckState {
    /// `true` if known valid in generation `g`.
    pub fn is_valid_in(&self, g: u64) -> bool {
        *self == Self::Valid(g)
    }

    /// `true` if known invalid in generation `g`.
    pub fn is_invalid_in(&self, g: u64) -> bool {
        *self == Self::Invalid(g)
    }

    /// `true` if found invalid in a generation other than `g` (a stale "invalid").
    pub fn is_stale_invalid(&self, g: u64) -> bool {
        matches!(*self, Self::Invalid(h) if h != g)
    }
}

/// An undirected roadmap edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Edge {
    pub a: u32,
    pub b: u32,
    pub length: f64,
    pub state: CheckState,
}

impl Edge {
    pub(crate) fn other(&self, n: usize) -> usize {
        if self.a as usize == n {
            self.b as usize
        } else {
            self.a as usize
        }
    }
}

/// Nodes (in a k-d tree), per-node states, edges and adjacency (edge ids per node).
#[derive(Debug, Clone)]
pub(crate) struct Roadmap {
    pub nn: KdTree,
    pub node_state: Vec<CheckState>,
    pub adjacency: Vec<Vec<u32>>,
    pub edges: Vec<Edge>,
}

/// A node found by A*: its index and the edge used to reach it.
pub(crate) struct GraphPath {
    pub nodes: Vec<usize>,
    pub edges: Vec<usize>,
}

#[derive(PartialEq)]
struct Open {
    f: f64,
    node: usize,
}

impl Eq for Open {}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Open {
    // Reversed so BinaryHeap (a max-heap) pops the smallest f; ties by smaller node index.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.node.cmp(&self.node))
    }
}

impl Roadmap {
    pub(crate) fn new(space: &JointSpace) -> Self {
        Self {
            nn: KdTree::for_space(space),
            node_state: Vec::new(),
            adjacency: Vec::new(),
            edges: Vec::new(),
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.nn.len()
    }

    pub(crate) fn clear(&mut self) {
        self.nn.clear();
        self.node_state.clear();
        self.adjacency.clear();
        self.edges.clear();
    }

    /// Existing nodes a new node at `q` should try to connect to, closest first.
    pub(crate) fn candidates(&self, q: &[f64], connection: Connection) -> Vec<(usize, f64)> {
        match connection {
            Connection::KNearest(k) => self.nn.k_nearest(q, k),
            Connection::Radius(r) => self.nn.within_radius(q, r),
        }
    }

    pub(crate) fn add_node(&mut self, q: &[f64], state: CheckState) -> usize {
        self.node_state.push(state);
        self.adjacency.push(Vec::new());
        self.nn.insert(q)
    }

    pub(crate) fn add_edge(&mut self, a: usize, b: usize, length: f64, state: CheckState) -> usize {
        let id = self.edges.len();
        self.edges.push(Edge {
            a: a as u32,
            b: b as u32,
            length,
            state,
        });
        self.adjacency[a].push(id as u32);
        self.adjacency[b].push(id as u32);
        id
    }

    /// A* from `start` to `goal`. `edge_cost` returns `None` for unusable edges; nodes for which
    /// `node_ok` is false are never entered; `heuristic` must not overestimate the remaining cost.
    pub(crate) fn astar(
        &self,
        start: usize,
        goal: usize,
        edge_cost: impl Fn(&Edge) -> Option<f64>,
        node_ok: impl Fn(usize) -> bool,
        heuristic: impl Fn(usize) -> f64,
    ) -> Option<GraphPath> {
        let n = self.len();
        let mut g = vec![f64::INFINITY; n];
        let mut via: Vec<Option<usize>> = vec![None; n];
        let mut closed = vec![false; n];
        let mut open = BinaryHeap::new();
        g[start] = 0.0;
        open.push(Open {
            f: heuristic(start),
            node: start,
        });
        while let Some(Open { node, .. }) = open.pop() {
            if closed[node] {
                continue;
            }
            if node == goal {
                let mut nodes = vec![goal];
                let mut edges = Vec::new();
                let mut cur = goal;
                while let Some(e) = via[cur] {
                    edges.push(e);
                    cur = self.edges[e].other(cur);
                    nodes.push(cur);
                }
                nodes.reverse();
                edges.reverse();
                return Some(GraphPath { nodes, edges });
            }
            closed[node] = true;
            for &e in &self.adjacency[node] {
                let edge = &self.edges[e as usize];
                let next = edge.other(node);
                if closed[next] || !node_ok(next) {
                    continue;
                }
                let Some(c) = edge_cost(edge) else { continue };
                let cand = g[node] + c;
                if cand < g[next] {
                    g[next] = cand;
                    via[next] = Some(e as usize);
                    open.push(Open {
                        f: cand + heuristic(next),
                        node: next,
                    });
                }
            }
        }
        None
    }

    /// The coordinates of the nodes of a graph path.
    pub(crate) fn waypoints(&self, path: &GraphPath) -> Vec<Vec<f64>> {
        path.nodes
            .iter()
            .map(|&i| self.nn.point(i).to_vec())
            .collect()
    }
}
