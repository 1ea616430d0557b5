//! A voxel grid with an occupancy pyramid: the storage of the θ-hull and its sphere queries.
//!
//! Level 0 holds one bit per leaf voxel; level ℓ one bit per 2^ℓ × 2^ℓ × 2^ℓ block of leaves,
//! set when any leaf of the block is. A sphere query starts at the level whose cells are about
//! the sphere's diameter and descends only into set cells the sphere reaches, so empty space
//! costs a handful of bit tests. Cells of the middle levels also keep the box of their
//! occupied leaves, and "reaches" is measured to that box: it contains every occupied leaf
//! below and is computed with the leaves' own products, so only cells with no occupied leaf
//! within reach are skipped, and every query returns the leaf it would return without it.

use nalgebra::{Point3, Vector3};

/// One level of the pyramid.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Level {
    dims: [u32; 3],
    bits: Vec<u64>,
    /// Levels [`TIGHT_LEVELS`]: per cell, the box of its occupied leaves, in leaves from the
    /// cell's first leaf (`[lo; 3]`, `[hi; 3]`, inclusive; meaningful where the bit is set).
    /// Empty on other levels.
    tight: Vec<[u8; 6]>,
}

/// The levels whose cells keep the box of their occupied leaves: a sphere that reaches a
/// cell but not that box is not descended into. Level 0 is the leaves themselves, level 1
/// would gain little for its memory, and from level 9 a cell spans more leaves than a `u8`
/// counts.
const TIGHT_LEVELS: std::ops::RangeInclusive<usize> = 2..=8;

impl Level {
    fn new(dims: [u32; 3]) -> Self {
        let n = dims.iter().map(|&d| d as usize).product::<usize>();
        Level {
            dims,
            bits: vec![0; n.div_ceil(64)],
            tight: Vec::new(),
        }
    }

    /// The cell indices of bit `n` of the linear order.
    #[inline]
    fn cell_of(&self, n: usize) -> [u32; 3] {
        let [nx, ny, _] = self.dims.map(|d| d as usize);
        [n % nx, (n / nx) % ny, n / (nx * ny)].map(|v| v as u32)
    }

    /// The set cells, in linear order, with their bit numbers.
    fn set_cells(&self) -> impl Iterator<Item = (usize, [u32; 3])> + '_ {
        self.bits.iter().enumerate().flat_map(move |(wi, &w)| {
            let mut w = w;
            std::iter::from_fn(move || {
                if w == 0 {
                    return None;
                }
                let n = wi * 64 + w.trailing_zeros() as usize;
                w &= w - 1;
                Some((n, self.cell_of(n)))
            })
        })
    }

    #[inline]
    fn index(&self, i: u32, j: u32, k: u32) -> usize {
        (k as usize * self.dims[1] as usize + j as usize) * self.dims[0] as usize + i as usize
    }

    #[inline]
    fn get(&self, i: u32, j: u32, k: u32) -> bool {
        let n = self.index(i, j, k);
        self.bits[n / 64] >> (n % 64) & 1 == 1
    }

    #[inline]
    fn set(&mut self, i: u32, j: u32, k: u32) {
        let n = self.index(i, j, k);
        self.bits[n / 64] |= 1 << (n % 64);
    }

    /// Sets bits `n..n + len` of the linear order.
    fn set_run(&mut self, n: usize, len: usize) {
        let mut a = n;
        let end = n + len;
        while a < end {
            let w = a / 64;
            let lo = a % 64;
            let hi = (end - w * 64).min(64);
            let m = if hi - lo == 64 {
                u64::MAX
            } else {
                ((1u64 << (hi - lo)) - 1) << lo
            };
            self.bits[w] |= m;
            a = w * 64 + hi;
        }
    }
}

/// Leaf voxels over an axis-aligned box, with the occupancy pyramid.
#[derive(Clone, Debug, PartialEq)]
pub struct VoxelGrid {
    origin: Point3<f64>,
    size: f64,
    levels: Vec<Level>,
    /// Leaves kept without proof that all their points are occupied (level-0 layout).
    partial: Level,
    /// Per word of `partial`: the partial leaves before it (set by `finish`).
    partial_rank: Vec<u32>,
    /// Set after the last edit: the pyramid above level 0 is up to date.
    finished: bool,
}

/// The integer address of a node: pyramid level and cell indices at that level.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Node {
    /// Pyramid level (0: leaf).
    pub level: u8,
    /// Cell indices at that level.
    pub index: [u32; 3],
}

impl VoxelGrid {
    /// Empty leaves of edge `size` from `min`, enough to cover `max` (at least one per axis).
    /// The caller bounds the count (see `ThetaHull::MAX_LEAVES`).
    pub fn new(min: Point3<f64>, max: Point3<f64>, size: f64) -> Self {
        // One leaf more where rounding leaves the last one a hair short of `max`.
        let dims = [0, 1, 2].map(|a| {
            let mut n = ((max[a] - min[a]) / size).ceil().max(1.0);
            if min[a] + n * size < max[a] {
                n += 1.0;
            }
            n as u32
        });
        let mut levels = vec![Level::new(dims)];
        while levels.last().is_some_and(|l| l.dims.iter().any(|&d| d > 1)) {
            let d = levels[levels.len() - 1].dims.map(|d| d.div_ceil(2));
            levels.push(Level::new(d));
        }
        VoxelGrid {
            origin: min,
            size,
            partial: Level::new(dims),
            partial_rank: Vec::new(),
            levels,
            finished: true,
        }
    }

    /// Leaves per axis.
    pub fn dims(&self) -> [u32; 3] {
        self.levels[0].dims
    }

    /// Leaf edge, metres.
    pub fn leaf_size(&self) -> f64 {
        self.size
    }

    /// Corner of leaf (0, 0, 0).
    pub fn origin(&self) -> Point3<f64> {
        self.origin
    }

    /// The top level (one cell).
    pub fn top(&self) -> Node {
        Node {
            level: (self.levels.len() - 1) as u8,
            index: [0, 0, 0],
        }
    }

    /// The children of `node` inside the grid (none for a leaf).
    pub fn children(&self, node: Node) -> impl Iterator<Item = Node> + '_ {
        let level = node.level.checked_sub(1);
        (0..8u32).filter_map(move |c| {
            let l = level?;
            let d = self.levels[l as usize].dims;
            let index = [0, 1, 2].map(|a| node.index[a] * 2 + (c >> a & 1));
            (index.iter().zip(&d).all(|(i, d)| i < d)).then_some(Node { level: l, index })
        })
    }

    /// The box of `node`, clipped to the grid's leaves.
    pub fn node_box(&self, node: Node) -> (Point3<f64>, Point3<f64>) {
        let span = (1u64 << node.level) as f64 * self.size;
        let d = self.levels[0].dims;
        let lo = Point3::from(Vector3::from_fn(|a, _| {
            self.origin[a] + node.index[a] as f64 * span
        }));
        let hi = Point3::from(Vector3::from_fn(|a, _| {
            (self.origin[a] + (node.index[a] + 1) as f64 * span)
                .min(self.origin[a] + d[a] as f64 * self.size)
        }));
        (lo, hi)
    }

    /// Marks every leaf of `node` occupied; `partial` (a leaf only) marks it kept without proof
    /// that all of it is occupied.
    pub fn fill(&mut self, node: Node, partial: bool) {
        self.finished = false;
        if partial && node.level == 0 {
            let [i, j, k] = node.index;
            self.partial.set(i, j, k);
        }
        let d = self.levels[0].dims;
        let s = 1u32 << node.level;
        let r = [0, 1, 2].map(|a| (node.index[a] * s, ((node.index[a] + 1) * s).min(d[a])));
        let leaves = &mut self.levels[0];
        for k in r[2].0..r[2].1 {
            for j in r[1].0..r[1].1 {
                let n = leaves.index(r[0].0, j, k);
                leaves.set_run(n, (r[0].1 - r[0].0) as usize);
            }
        }
    }

    /// Brings the pyramid (and the partial leaves' ordinals) up to date after
    /// [`VoxelGrid::fill`]s.
    pub fn finish(&mut self) {
        let mut before = 0u32;
        self.partial_rank = self
            .partial
            .bits
            .iter()
            .map(|w| {
                let r = before;
                before += w.count_ones();
                r
            })
            .collect();
        for l in 1..self.levels.len() {
            let (below, above) = self.levels.split_at_mut(l);
            let (src, dst) = (&below[l - 1], &mut above[0]);
            dst.bits.iter_mut().for_each(|w| *w = 0);
            if l == 1 {
                // Runs of leaves, not leaves: an aligned block of four leaves holds two
                // level-1 cells, those of the run's first and last leaves.
                for ([i, j, k], len) in leaf_runs(src, 4) {
                    dst.set(i / 2, j / 2, k / 2);
                    dst.set((i + len - 1) / 2, j / 2, k / 2);
                }
                continue;
            }
            for (_, [i, j, k]) in src.set_cells() {
                dst.set(i / 2, j / 2, k / 2);
            }
        }
        self.tighten();
        self.finished = true;
    }

    /// Fills the boxes of occupied leaves of levels [`TIGHT_LEVELS`]: the first from the
    /// leaves, each next one from the level below (a child's box shifted by its place in the
    /// parent).
    fn tighten(&mut self) {
        for l in TIGHT_LEVELS {
            if l >= self.levels.len() {
                break;
            }
            let (below, above) = self.levels.split_at_mut(l);
            let dst = &mut above[0];
            let cells = dst.dims.iter().map(|&d| d as usize).product::<usize>();
            dst.tight.clear();
            dst.tight
                .resize(cells, [u8::MAX, u8::MAX, u8::MAX, 0, 0, 0]);
            if l == *TIGHT_LEVELS.start() {
                tighten_from_leaves(&below[0], l, dst);
                continue;
            }
            let src = &below[l - 1];
            for (n, c) in src.set_cells() {
                let t = src.tight[n];
                let base = c.map(|v| ((v & 1) << (l - 1)) as u8);
                let at = dst.index(c[0] >> 1, c[1] >> 1, c[2] >> 1);
                let lo = [0, 1, 2].map(|a| base[a] + t[a]);
                let hi = [0, 1, 2].map(|a| base[a] + t[3 + a]);
                widen(&mut dst.tight[at], lo, hi);
            }
        }
    }

    /// Whether leaf `(i, j, k)` is occupied (false outside the grid).
    pub fn leaf(&self, i: u32, j: u32, k: u32) -> bool {
        let l = &self.levels[0];
        i < l.dims[0] && j < l.dims[1] && k < l.dims[2] && l.get(i, j, k)
    }

    /// Whether occupied leaf `(i, j, k)` was kept without proof that all of it is occupied.
    pub fn is_partial(&self, leaf: [u32; 3]) -> bool {
        self.partial_index(leaf).is_some()
    }

    /// Number of partial leaves.
    pub fn partial_count(&self) -> usize {
        self.partial
            .bits
            .iter()
            .map(|w| w.count_ones() as usize)
            .sum()
    }

    /// The ordinal of partial leaf `(i, j, k)` among the partial leaves (linear order), if it
    /// is one.
    #[inline]
    pub fn partial_index(&self, [i, j, k]: [u32; 3]) -> Option<usize> {
        let l = &self.partial;
        if !(i < l.dims[0] && j < l.dims[1] && k < l.dims[2] && l.get(i, j, k)) {
            return None;
        }
        let n = l.index(i, j, k);
        let below = l.bits[n / 64] & ((1u64 << (n % 64)) - 1);
        Some(self.partial_rank[n / 64] as usize + below.count_ones() as usize)
    }

    /// The leaf containing `p`, if inside the grid.
    pub fn leaf_of(&self, p: &Point3<f64>) -> Option<[u32; 3]> {
        let d = self.levels[0].dims;
        let mut out = [0; 3];
        for a in 0..3 {
            let f = ((p[a] - self.origin[a]) / self.size).floor();
            if !(f >= 0.0 && f < d[a] as f64) {
                return None;
            }
            out[a] = f as u32;
        }
        Some(out)
    }

    /// Whether no leaf is occupied (constant time: the top cell).
    #[inline]
    pub fn count_is_zero(&self) -> bool {
        self.levels[self.levels.len() - 1].bits[0] == 0
    }

    /// Occupied leaves.
    pub fn count(&self) -> usize {
        self.levels[0]
            .bits
            .iter()
            .map(|w| w.count_ones() as usize)
            .sum()
    }

    /// Occupied leaves, in linear order.
    pub fn leaves(&self) -> impl Iterator<Item = [u32; 3]> + '_ {
        self.levels[0].set_cells().map(|(_, c)| c)
    }

    /// An occupied leaf whose box lies within `r` of `c` (closed: touching counts), if any.
    /// Leaves are reached only through set pyramid cells, so the answer is exact for leaves.
    #[inline]
    pub fn sphere_hit(&self, c: &Point3<f64>, r: f64) -> Option<[u32; 3]> {
        self.sphere_find(c, r, &mut Some)
    }

    /// The first `f(leaf)` that is `Some`, over the occupied leaves within `r` of `c` (closed),
    /// in an unspecified order.
    #[inline]
    pub fn sphere_find<T>(
        &self,
        c: &Point3<f64>,
        r: f64,
        f: &mut impl FnMut([u32; 3]) -> Option<T>,
    ) -> Option<T> {
        debug_assert!(self.finished, "VoxelGrid::finish not called after fill");
        // Rounding in the box coordinates: count a hair more as touching.
        let r = r + 1e-9 * (1.0 + r);
        let r2 = r * r;
        let top = self.levels.len() - 1;
        let mut level = 0;
        while level < top && ((1u64 << level) as f64) * self.size < 2.0 * r {
            level += 1;
        }
        let span = (1u64 << level) as f64 * self.size;
        let d = self.levels[level].dims;
        let mut lo = [0u32; 3];
        let mut hi = [0u32; 3];
        for a in 0..3 {
            let l = ((c[a] - r - self.origin[a]) / span).floor();
            let h = ((c[a] + r - self.origin[a]) / span).floor();
            if !(h >= 0.0 && l < d[a] as f64) {
                return None;
            }
            lo[a] = l.max(0.0) as u32;
            hi[a] = h.min(d[a] as f64 - 1.0) as u32;
        }
        for k in lo[2]..=hi[2] {
            for j in lo[1]..=hi[1] {
                for i in lo[0]..=hi[0] {
                    if !self.reaches(level, [i, j, k], c, r2) {
                        continue;
                    }
                    let n = Node {
                        level: level as u8,
                        index: [i, j, k],
                    };
                    if let Some(hit) = self.descend(n, c, r2, f) {
                        return Some(hit);
                    }
                }
            }
        }
        None
    }

    /// The box a sphere must reach for set cell `index` of `level` to be searched: the box
    /// of its occupied leaves on [`TIGHT_LEVELS`], else the cell's. Its faces are those of
    /// the first and last leaf's `leaf_box` along each axis (`leaf_box` is `search_faces` at
    /// level 0), so it holds every occupied leaf's box below exactly, rounding included.
    /// (The tests' view of what [`Self::reaches`] measures.)
    #[cfg(test)]
    fn search_box(&self, level: usize, index: [u32; 3]) -> ([f64; 3], [f64; 3]) {
        let l = &self.levels[level];
        let tight = l.tight.get(l.index(index[0], index[1], index[2]));
        let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
        for a in 0..3 {
            (lo[a], hi[a]) = self.search_faces(level, index, tight, a);
        }
        (lo, hi)
    }

    /// Along axis `a`, the faces of the search box of cell `index` of `level`, whose box of
    /// occupied leaves is `tight` (`None`: the whole cell). See `search_box`.
    #[inline(always)]
    fn search_faces(
        &self,
        level: usize,
        index: [u32; 3],
        tight: Option<&[u8; 6]>,
        a: usize,
    ) -> (f64, f64) {
        let first = u64::from(index[a]) << level;
        let (lo_off, hi_off) = match tight {
            Some(t) => (u64::from(t[a]), u64::from(t[3 + a])),
            None => (0, (1u64 << level) - 1),
        };
        let lo = self.origin[a] + (first + lo_off) as f64 * self.size;
        let hi = self.origin[a] + (first + hi_off) as f64 * self.size + self.size;
        (lo, hi)
    }

    /// Whether cell `index` of `level` is set and its search box (the box of its occupied
    /// leaves on [`TIGHT_LEVELS`], else the cell's, faces as `leaf_box` computes them) lies
    /// within `√r2` of `c`.
    #[inline]
    fn reaches(&self, level: usize, index: [u32; 3], c: &Point3<f64>, r2: f64) -> bool {
        let [i, j, k] = index;
        let l = &self.levels[level];
        if !l.get(i, j, k) {
            return false;
        }
        let tight = l.tight.get(l.index(i, j, k));
        let mut d2 = 0.0;
        for a in 0..3 {
            let (lo, hi) = self.search_faces(level, index, tight, a);
            let e = if c[a] < lo {
                lo - c[a]
            } else if c[a] > hi {
                c[a] - hi
            } else {
                0.0
            };
            d2 += e * e;
        }
        d2 <= r2
    }

    /// The first `f(leaf)` that is `Some` below `node` (a cell that [`Self::reaches`] the
    /// sphere), children in order; a child is entered only when it reaches the sphere too.
    fn descend<T>(
        &self,
        node: Node,
        c: &Point3<f64>,
        r2: f64,
        f: &mut impl FnMut([u32; 3]) -> Option<T>,
    ) -> Option<T> {
        if node.level == 0 {
            return f(node.index);
        }
        let l = node.level as usize - 1;
        let dl = self.levels[l].dims;
        for ch in 0..8u32 {
            let ci = [0, 1, 2].map(|a| node.index[a] * 2 + (ch >> a & 1));
            if ci[0] < dl[0] && ci[1] < dl[1] && ci[2] < dl[2] && self.reaches(l, ci, c, r2) {
                let n = Node {
                    level: l as u8,
                    index: ci,
                };
                if let Some(hit) = self.descend(n, c, r2, f) {
                    return Some(hit);
                }
            }
        }
        None
    }

    /// The box of leaf `(i, j, k)`.
    pub fn leaf_box(&self, leaf: [u32; 3]) -> (Point3<f64>, Point3<f64>) {
        // The search boxes' own arithmetic, so theirs hold this box exactly.
        let faces = [0, 1, 2].map(|a| self.search_faces(0, leaf, None, a));
        (
            Point3::new(faces[0].0, faces[1].0, faces[2].0),
            Point3::new(faces[0].1, faces[1].1, faces[2].1),
        )
    }
}

/// Widens box `b` (`[lo; 3]`, `[hi; 3]`) to contain `lo..=hi`.
#[inline]
fn widen(b: &mut [u8; 6], lo: [u8; 3], hi: [u8; 3]) {
    for a in 0..3 {
        b[a] = b[a].min(lo[a]);
        b[3 + a] = b[3 + a].max(hi[a]);
    }
}

/// The runs of occupied leaves that lie in one word, one row and one aligned block of `side`
/// leaves along the row (`side` a power of two ≤ 64): their first leaf and their length.
fn leaf_runs(leaves: &Level, side: usize) -> impl Iterator<Item = ([u32; 3], u32)> + '_ {
    let nx = leaves.dims[0] as usize;
    leaves.bits.iter().enumerate().flat_map(move |(wi, &word)| {
        let mut w = word;
        std::iter::from_fn(move || {
            if w == 0 {
                return None;
            }
            let bit = w.trailing_zeros() as usize;
            let c = leaves.cell_of(wi * 64 + bit);
            let i = c[0] as usize;
            // The rest of this block's leaves along the row, cut at the word's end.
            let span = (side - (i & (side - 1))).min(nx - i).min(64 - bit);
            let mask = if span == 64 {
                u64::MAX
            } else {
                ((1u64 << span) - 1) << bit
            };
            let run = w & mask;
            w &= !mask;
            let last = 63 - run.leading_zeros() as usize;
            Some((c, (last - bit + 1) as u32))
        })
    })
}

/// The boxes of level `l`'s cells (`dst`) from the occupied leaves, one step per
/// [`leaf_runs`] run (a run can have gaps: its first and last leaves are occupied).
fn tighten_from_leaves(leaves: &Level, l: usize, dst: &mut Level) {
    let side = 1usize << l;
    for (c, len) in leaf_runs(leaves, side) {
        let o = c.map(|v| (v as usize & (side - 1)) as u8);
        let hi = [o[0] + (len - 1) as u8, o[1], o[2]];
        let at = dst.index(c[0] >> l, c[1] >> l, c[2] >> l);
        widen(&mut dst.tight[at], o, hi);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> VoxelGrid {
        VoxelGrid::new(
            Point3::new(-1.0, -0.5, 0.0),
            Point3::new(1.0, 0.52, 0.7),
            0.05,
        )
    }

    #[test]
    fn dims_levels_and_fill() {
        let mut g = grid();
        assert_eq!(g.dims(), [40, 21, 14]);
        assert_eq!(g.top().level, 6);
        g.fill(
            Node {
                level: 2,
                index: [9, 5, 3],
            },
            false,
        );
        g.finish();
        // Level-2 cell 5 of 21 rows: leaves 20 (only one row left).
        assert_eq!(g.count(), 8); // 4 x 1 x 2 leaves
        assert!(g.leaf(36, 20, 12) && g.leaf(39, 20, 13) && !g.leaf(35, 20, 12));
        assert!(g.leaves().all(|[i, j, k]| g.leaf(i, j, k)));
    }

    #[test]
    fn sphere_queries_match_a_leaf_loop() {
        let mut g = grid();
        let mut rng = crate::lcg::Lcg(99);
        let mut rnd = || rng.next();
        for _ in 0..60 {
            let i = (rnd() * 40.0) as u32;
            let j = (rnd() * 21.0) as u32;
            let k = (rnd() * 14.0) as u32;
            g.fill(
                Node {
                    level: 0,
                    index: [i, j, k],
                },
                false,
            );
        }
        g.finish();
        for _ in 0..3000 {
            let c = Point3::new(rnd() * 2.6 - 1.3, rnd() * 1.4 - 0.7, rnd() * 1.0 - 0.15);
            let r = rnd() * rnd() * 0.5;
            let brute = g.leaves().any(|l| {
                let (lo, hi) = g.leaf_box(l);
                let d2: f64 = (0..3)
                    .map(|a| (lo[a] - c[a]).max(c[a] - hi[a]).max(0.0).powi(2))
                    .sum();
                d2 <= r * r
            });
            let fast = g.sphere_hit(&c, r);
            assert_eq!(fast.is_some(), brute, "c {c:?} r {r}");
            if let Some(l) = fast {
                assert!(g.leaf(l[0], l[1], l[2]));
            }
        }
    }

    /// Leaves at random, some whole blocks at random levels, over a grid with more levels
    /// than [`TIGHT_LEVELS`] reaches.
    fn clustered_grid(seed: u64) -> VoxelGrid {
        // Rows of 301 leaves: not a multiple of a block or a word.
        clustered_grid_over(seed, Point3::new(3.02, 0.52, 0.45))
    }

    fn clustered_grid_over(seed: u64, max: Point3<f64>) -> VoxelGrid {
        let mut g = VoxelGrid::new(Point3::new(-3.0, -0.5, 0.0), max, 0.02);
        let d = g.dims();
        let mut rng = crate::lcg::Lcg(seed);
        let mut rnd = || rng.next();
        for _ in 0..80 {
            let level = if rnd() < 0.7 { 0 } else { (rnd() * 4.0) as u8 };
            let index = [0, 1, 2].map(|a| ((rnd() * d[a] as f64) as u32) >> level);
            g.fill(Node { level, index }, false);
        }
        g.finish();
        g
    }

    #[test]
    fn pyramid_bits_and_tight_boxes_match_the_occupied_leaves() {
        for seed in [1, 2, 3] {
            let g = clustered_grid(seed);
            assert!(
                g.levels.len() > *TIGHT_LEVELS.end() + 1,
                "{}",
                g.levels.len()
            );
            for (l, level) in g.levels.iter().enumerate() {
                // The pyramid itself: a cell is set exactly when a leaf below it is.
                let want: std::collections::BTreeSet<[u32; 3]> =
                    g.leaves().map(|f| f.map(|v| v >> l)).collect();
                let got: std::collections::BTreeSet<[u32; 3]> =
                    level.set_cells().map(|(_, c)| c).collect();
                assert_eq!(got, want, "level {l}");
                assert_eq!(
                    level.tight.is_empty(),
                    !TIGHT_LEVELS.contains(&l),
                    "level {l}"
                );
                for (n, c) in level.set_cells().filter(|_| !level.tight.is_empty()) {
                    let mut want = [u8::MAX, u8::MAX, u8::MAX, 0, 0, 0];
                    for leaf in g.leaves().filter(|f| (0..3).all(|a| f[a] >> l == c[a])) {
                        for a in 0..3 {
                            let o = (leaf[a] - (c[a] << l)) as u8;
                            want[a] = want[a].min(o);
                            want[3 + a] = want[3 + a].max(o);
                        }
                    }
                    assert_eq!(level.tight[n], want, "level {l} cell {c:?}");
                }
            }
        }
    }

    #[test]
    fn search_boxes_hold_every_occupied_leaf_exactly() {
        let grids = [
            clustered_grid(6),
            // Two levels only: no tight level.
            clustered_grid_over(7, Point3::new(-2.97, -0.47, 0.03)),
        ];
        for g in &grids {
            for (l, level) in g.levels.iter().enumerate() {
                for (_, c) in level.set_cells() {
                    let (lo, hi) = g.search_box(l, c);
                    let below: Vec<_> = g
                        .leaves()
                        .filter(|f| (0..3).all(|a| f[a] >> l == c[a]))
                        .map(|f| g.leaf_box(f))
                        .collect();
                    assert!(!below.is_empty(), "level {l} cell {c:?}");
                    for (flo, fhi) in &below {
                        for a in 0..3 {
                            assert!(lo[a] <= flo[a] && hi[a] >= fhi[a], "level {l} {c:?}");
                        }
                    }
                    if !level.tight.is_empty() {
                        // And no larger: its faces are faces of occupied leaves.
                        for a in 0..3 {
                            assert!(below.iter().any(|(f, _)| f[a] == lo[a]), "level {l}");
                            assert!(below.iter().any(|(_, f)| f[a] == hi[a]), "level {l}");
                        }
                    }
                }
            }
        }
        assert_eq!(grids[1].levels.len(), 2);
    }

    #[test]
    fn tight_boxes_change_no_sphere_answer() {
        for seed in [4, 5] {
            let g = clustered_grid(seed);
            let mut loose = g.clone();
            loose.levels.iter_mut().for_each(|l| l.tight.clear());
            let mut rng = crate::lcg::Lcg(seed + 10);
            let mut rnd = || rng.next();
            let mut hits = 0;
            for _ in 0..4000 {
                let c = Point3::new(rnd() * 6.4 - 3.2, rnd() * 1.4 - 0.7, rnd() * 0.8 - 0.15);
                let r = rnd() * rnd() * 1.5;
                let fast = g.sphere_hit(&c, r);
                assert_eq!(fast, loose.sphere_hit(&c, r), "c {c:?} r {r}");
                hits += usize::from(fast.is_some());
            }
            assert!((400..3600).contains(&hits), "{hits}");
        }
    }

    #[test]
    fn partial_leaves_are_numbered_in_linear_order() {
        let mut g = grid();
        let mut rng = crate::lcg::Lcg(7);
        let mut rnd = || rng.next();
        for _ in 0..400 {
            let index = [
                (rnd() * 40.0) as u32,
                (rnd() * 21.0) as u32,
                (rnd() * 14.0) as u32,
            ];
            g.fill(Node { level: 0, index }, rnd() < 0.5);
        }
        // A whole block over some of them: still partial where marked.
        g.fill(
            Node {
                level: 1,
                index: [3, 2, 1],
            },
            false,
        );
        g.finish();
        let mut next = 0;
        for k in 0..14 {
            for j in 0..21 {
                for i in 0..40 {
                    match g.partial_index([i, j, k]) {
                        Some(n) => {
                            assert_eq!(n, next, "leaf {i} {j} {k}");
                            assert!(g.leaf(i, j, k) && g.is_partial([i, j, k]));
                            next += 1;
                        }
                        None => assert!(!g.is_partial([i, j, k])),
                    }
                }
            }
        }
        assert_eq!(next, g.partial_count());
        assert!(next > 100, "{next}");
        assert_eq!(g.partial_index([40, 0, 0]), None);
    }
}
