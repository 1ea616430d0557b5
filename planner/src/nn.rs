//! Nearest-neighbour search in joint space: an incremental k-d tree with flat storage.
//!
//! Points are stored in one flat `Vec<f64>` (`dim` values per point); the tree is two child
//! index arrays, one entry per point (every point is a node; the split axis cycles with depth).
//! Insertion is `O(depth)`; queries prune subtrees by their distance to the splitting planes.
//! Below [`LINEAR_SCAN_MAX`] points, queries simply scan all points.
//!
//! Results are ordered by `(distance, index)`, so ties resolve deterministically.

const NONE: u32 = u32::MAX;

/// Up to this many points, queries use a linear scan instead of the tree.
pub const LINEAR_SCAN_MAX: usize = 16;

/// An incremental k-d tree over points of fixed dimension, with optional per-axis weights
/// (distance `sqrt(sum_i w_i (a_i - b_i)^2)`, matching [`crate::JointSpace::distance`]).
///
/// Points are identified by their insertion index `0, 1, 2, ...`. Inserted points and query
/// points must have at least `dim` coordinates (shorter slices panic); planners validate
/// configurations against the [`crate::JointSpace`] before they reach the tree.
#[derive(Debug, Clone)]
pub struct KdTree {
    dim: usize,
    weights: Vec<f64>,
    points: Vec<f64>,
    left: Vec<u32>,
    right: Vec<u32>,
}

/// A bounded list of the best candidates, sorted by (squared distance, index).
struct Best {
    k: usize,
    items: Vec<(f64, usize)>,
}

impl Best {
    fn worst(&self) -> f64 {
        if self.items.len() < self.k {
            f64::INFINITY
        } else {
            self.items.last().map_or(f64::INFINITY, |x| x.0)
        }
    }

    fn offer(&mut self, d: f64, i: usize) {
        if self.items.len() == self.k {
            match self.items.last() {
                Some(&(wd, wi)) if (d, i) < (wd, wi) => {
                    self.items.pop();
                }
                _ => return,
            }
        }
        let pos = self.items.partition_point(|&(od, oi)| (od, oi) < (d, i));
        self.items.insert(pos, (d, i));
    }
}

impl KdTree {
    /// An empty tree for points of `dim` coordinates, unweighted.
    pub fn new(dim: usize) -> Self {
        Self {
            dim,
            weights: vec![1.0; dim],
            points: Vec::new(),
            left: Vec::new(),
            right: Vec::new(),
        }
    }

    /// An empty tree using per-axis weights (must have `dim` positive entries; the caller, e.g.
    /// [`crate::JointSpace::with_weights`], validates them).
    pub fn with_weights(weights: &[f64]) -> Self {
        let mut t = Self::new(weights.len());
        t.weights = weights.to_vec();
        t
    }

    /// An empty tree matching a joint space's dimension and weights.
    pub fn for_space(space: &crate::JointSpace) -> Self {
        match space.weights() {
            Some(w) => Self::with_weights(w),
            None => Self::new(space.dof()),
        }
    }

    /// Dimension of the points.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.left.len()
    }

    /// `true` if the tree has no points.
    pub fn is_empty(&self) -> bool {
        self.left.is_empty()
    }

    /// The coordinates of point `i` (panics if `i >= len()`; indices come from this tree).
    pub fn point(&self, i: usize) -> &[f64] {
        &self.points[i * self.dim..(i + 1) * self.dim]
    }

    /// Removes all points.
    pub fn clear(&mut self) {
        self.points.clear();
        self.left.clear();
        self.right.clear();
    }

    /// Inserts a point (its first `dim` coordinates) and returns its index.
    pub fn insert(&mut self, p: &[f64]) -> usize {
        debug_assert_eq!(p.len(), self.dim);
        let idx = self.len();
        self.points.extend_from_slice(&p[..self.dim]);
        self.left.push(NONE);
        self.right.push(NONE);
        if idx == 0 {
            return 0;
        }
        let mut node = 0usize;
        let mut depth = 0usize;
        loop {
            let axis = depth % self.dim;
            let go_left = p[axis] < self.points[node * self.dim + axis];
            let child = if go_left {
                &mut self.left[node]
            } else {
                &mut self.right[node]
            };
            if *child == NONE {
                *child = idx as u32;
                return idx;
            }
            node = *child as usize;
            depth += 1;
        }
    }

    fn dist_sq(&self, q: &[f64], i: usize) -> f64 {
        self.point(i)
            .iter()
            .zip(q)
            .zip(&self.weights)
            .map(|((a, b), w)| w * (a - b) * (a - b))
            .sum()
    }

    /// Generic branch-and-bound search; `best.worst()` bounds the pruning radius.
    fn search(&self, q: &[f64], best: &mut Best, radius_sq: f64) {
        let bound = |b: &Best| b.worst().min(radius_sq);
        if self.len() <= LINEAR_SCAN_MAX {
            for i in 0..self.len() {
                let d = self.dist_sq(q, i);
                if d <= radius_sq {
                    best.offer(d, i);
                }
            }
            return;
        }
        let mut stack: Vec<(u32, usize, f64)> = vec![(0, 0, 0.0)];
        while let Some((node, depth, lb)) = stack.pop() {
            if lb > bound(best) {
                continue;
            }
            let n = node as usize;
            let d = self.dist_sq(q, n);
            if d <= radius_sq {
                best.offer(d, n);
            }
            let axis = depth % self.dim;
            let diff = q[axis] - self.points[n * self.dim + axis];
            let (near, far) = if diff < 0.0 {
                (self.left[n], self.right[n])
            } else {
                (self.right[n], self.left[n])
            };
            let plane = self.weights[axis] * diff * diff;
            if far != NONE {
                let flb = lb.max(plane);
                if flb <= bound(best) {
                    stack.push((far, depth + 1, flb));
                }
            }
            if near != NONE {
                stack.push((near, depth + 1, lb));
            }
        }
    }

    /// The nearest point to `q` and its distance, or `None` if the tree is empty.
    pub fn nearest(&self, q: &[f64]) -> Option<(usize, f64)> {
        self.k_nearest(q, 1).into_iter().next()
    }

    /// Up to `k` nearest points to `q` as `(index, distance)`, closest first.
    pub fn k_nearest(&self, q: &[f64], k: usize) -> Vec<(usize, f64)> {
        if k == 0 || self.is_empty() {
            return Vec::new();
        }
        let mut best = Best {
            k: k.min(self.len()),
            items: Vec::with_capacity(k.min(self.len()) + 1),
        };
        self.search(q, &mut best, f64::INFINITY);
        best.items.into_iter().map(|(d, i)| (i, d.sqrt())).collect()
    }

    /// All points within distance `r` of `q` (inclusive) as `(index, distance)`, closest first.
    pub fn within_radius(&self, q: &[f64], r: f64) -> Vec<(usize, f64)> {
        if self.is_empty() || r.is_nan() || r < 0.0 {
            return Vec::new();
        }
        let mut best = Best {
            k: usize::MAX,
            items: Vec::new(),
        };
        self.search(q, &mut best, r * r);
        best.items.into_iter().map(|(d, i)| (i, d.sqrt())).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn brute(t: &KdTree, q: &[f64]) -> Vec<(usize, f64)> {
        let mut v: Vec<(f64, usize)> = (0..t.len()).map(|i| (t.dist_sq(q, i), i)).collect();
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v.into_iter().map(|(d, i)| (i, d.sqrt())).collect()
    }

    fn check(dim: usize, n: usize, weights: Option<Vec<f64>>, seed: u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut t = match &weights {
            Some(w) => KdTree::with_weights(w),
            None => KdTree::new(dim),
        };
        let mut p = vec![0.0; dim];
        for _ in 0..n {
            for x in p.iter_mut() {
                // Coarse grid values produce many ties and equal coordinates.
                *x = (rng.random_range(-10..10) as f64) * 0.1 + rng.random::<f64>() * 0.01;
            }
            t.insert(&p);
        }
        for _ in 0..50 {
            for x in p.iter_mut() {
                *x = rng.random_range(-1.2..1.2);
            }
            let all = brute(&t, &p);
            assert_eq!(t.nearest(&p), all.first().copied());
            for k in [1, 3, 10, 40] {
                let got = t.k_nearest(&p, k);
                assert_eq!(got, all[..k.min(all.len())].to_vec());
            }
            for r in [0.0, 0.3, 0.8] {
                let want: Vec<_> = all.iter().copied().filter(|x| x.1 <= r).collect();
                let got = t.within_radius(&p, r);
                assert_eq!(got.len(), want.len());
                for (g, w) in got.iter().zip(&want) {
                    assert_eq!(g.0, w.0);
                }
            }
        }
    }

    #[test]
    fn equals_brute_force() {
        check(2, 10, None, 1);
        check(2, 500, None, 2);
        check(6, 2000, None, 3);
        check(3, 800, Some(vec![4.0, 1.0, 0.25]), 4);
    }

    #[test]
    fn duplicates_and_empty() {
        let mut t = KdTree::new(2);
        assert_eq!(t.nearest(&[0.0, 0.0]), None);
        for _ in 0..40 {
            t.insert(&[0.5, 0.5]);
        }
        assert_eq!(t.k_nearest(&[0.0, 0.0], 3).len(), 3);
        assert_eq!(t.within_radius(&[0.5, 0.5], 0.0).len(), 40);
        assert_eq!(t.nearest(&[0.0, 0.0]).map(|x| x.0), Some(0));
    }
}
