//! Conservative scan conversion of the convex hull of a point set, in time independent of the
//! dilation.
//!
//! The rule is [`crate::raster`]'s: pixel `(x, y)` is reported when its square grown to
//! half-size `half` touches the hull. Row `y`'s span is the hull's x-extent inside the band
//! `[y − half, y + half]`, widened by `half`. The hull's left boundary `x_L(v)` is a convex
//! function of the height `v` and its right boundary `x_R(v)` a concave one, so the band's
//! minimum is `x_L` at the leftmost vertex's height clamped to the band, and the maximum is
//! `x_R` at the rightmost vertex's height clamped to the band. Those heights never decrease
//! from one row to the next, so one pointer walks each chain: O(rows + points) per polygon
//! after an O(n log n) hull (Andrew's monotone chain, sorted by height), where scan-converting
//! every edge over its rows grown by `half` costs O(edges · half) more.

use crate::raster::{RasterReport, row_span, row_window};

/// The convex hull of a point set as its left and right chains, bottom (smallest v) to top.
#[derive(Clone, Debug, Default)]
pub struct Hull {
    left: Vec<[f64; 3]>,
    right: Vec<[f64; 3]>,
    /// `(umin, umax, vmin, vmax)` of the points.
    extents: (f64, f64, f64, f64),
    /// Heights of the leftmost vertex of the left chain and the rightmost of the right chain.
    star: (f64, f64),
}

/// `(a − o) × (b − o)`.
#[inline]
fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

impl Hull {
    /// Buffers for up to `n` points (no allocation below that).
    pub fn with_capacity(n: usize) -> Self {
        Hull {
            left: Vec::with_capacity(n),
            right: Vec::with_capacity(n),
            ..Hull::default()
        }
    }

    /// Whether the buffers hold `n` points without allocating.
    pub fn fits(&self, n: usize) -> bool {
        self.left.capacity() >= n && self.right.capacity() >= n
    }

    /// Whether the hull has no points.
    pub fn is_empty(&self) -> bool {
        self.left.is_empty()
    }

    /// `(umin, umax, vmin, vmax)` of the points.
    pub fn extents(&self) -> (f64, f64, f64, f64) {
        self.extents
    }

    /// Rebuilds the hull of `points` (finite coordinates).
    pub fn build(&mut self, points: &[[f64; 2]]) {
        let mut order = Vec::new();
        self.build_from_order(points, &mut order);
    }

    /// Rebuilds the hull of `points` (finite coordinates), sorting them by height starting
    /// from `order` (indices into `points`, replaced by the sorted order; any other length is
    /// reset): a hull of slightly moved points (the same piece in the next motion sample, in
    /// the same camera) sorts in about linear time. Any `order` gives the same hull.
    pub fn build_from_order(&mut self, points: &[[f64; 2]], order: &mut Vec<u32>) {
        let key = |i: u32| {
            let p = points[i as usize];
            (p[1], p[0])
        };
        let less = |a: (f64, f64), b: (f64, f64)| {
            a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)) == std::cmp::Ordering::Less
        };
        if order.len() != points.len() || order.iter().any(|&i| i as usize >= points.len()) {
            order.clear();
            order.extend(0..points.len() as u32);
        }
        // Insertion sort from the previous order, giving up on a badly shuffled one.
        let n = order.len();
        let mut moves = 0usize;
        let mut sorted = true;
        'insertion: for i in 1..n {
            let x = order[i];
            let kx = key(x);
            let mut j = i;
            while j > 0 && less(kx, key(order[j - 1])) {
                order[j] = order[j - 1];
                j -= 1;
                moves += 1;
                if moves > 4 * n + 16 {
                    order[j] = x;
                    sorted = false;
                    break 'insertion;
                }
            }
            order[j] = x;
        }
        if !sorted {
            order.sort_unstable_by(|&a, &b| {
                let (ka, kb) = (key(a), key(b));
                ka.0.total_cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
            });
        }
        self.left.clear();
        self.right.clear();
        let mut ext = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        let xy = |q: &[f64; 3]| [q[0], q[1]];
        for &i in order.iter() {
            let p = points[i as usize];
            ext = (
                ext.0.min(p[0]),
                ext.1.max(p[0]),
                ext.2.min(p[1]),
                ext.3.max(p[1]),
            );
            // Right chain: counter-clockwise turns only; left chain: clockwise only.
            while self.right.len() >= 2
                && cross(
                    xy(&self.right[self.right.len() - 2]),
                    xy(&self.right[self.right.len() - 1]),
                    p,
                ) <= 0.0
            {
                self.right.pop();
            }
            self.right.push([p[0], p[1], 0.0]);
            while self.left.len() >= 2
                && cross(
                    xy(&self.left[self.left.len() - 2]),
                    xy(&self.left[self.left.len() - 1]),
                    p,
                ) >= 0.0
            {
                self.left.pop();
            }
            self.left.push([p[0], p[1], 0.0]);
        }
        self.extents = ext;
        for chain in [&mut self.left, &mut self.right] {
            set_slopes(chain);
        }
        let pick = |chain: &[[f64; 3]], better: fn(f64, f64) -> bool| {
            chain
                .iter()
                .fold(None::<[f64; 3]>, |best, &p| match best {
                    Some(b) if !better(p[0], b[0]) => Some(b),
                    _ => Some(p),
                })
                .map_or(0.0, |p| p[1])
        };
        self.star = (
            pick(&self.left, |a, b| a < b),
            pick(&self.right, |a, b| a > b),
        );
    }

    /// This hull mapped by `p ↦ s·p + t` in both coordinates (`s > 0`), into `out`.
    pub fn scaled_into(&self, s: f64, t: f64, out: &mut Hull) {
        // Slopes are ratios of differences: unchanged by the map.
        let map = |p: &[f64; 3]| [s * p[0] + t, s * p[1] + t, p[2]];
        out.left.clear();
        out.left.extend(self.left.iter().map(map));
        out.right.clear();
        out.right.extend(self.right.iter().map(map));
        let e = self.extents;
        out.extents = (s * e.0 + t, s * e.1 + t, s * e.2 + t, s * e.3 + t);
        out.star = (s * self.star.0 + t, s * self.star.1 + t);
    }

    /// Whether the hull, with pixel half-size `half`, touches pixels outside a `width` x
    /// `height` image.
    pub fn reaches_outside(&self, half: f64, size: (u32, u32)) -> bool {
        row_window(self.extents, half, size, (0, 0)).0
    }

    /// Scan-converts the hull in an image of `size` with pixel half-size `half`, rows
    /// `rows.0..=rows.1`: `emit(y, x0, x1)` per row with an inclusive span clipped to the
    /// image, in row order, returning `true` to stop. `Err(report)` when stopped.
    pub fn raster<F>(
        &self,
        size: (u32, u32),
        half: f64,
        rows: (u32, u32),
        mut emit: F,
    ) -> Result<RasterReport, RasterReport>
    where
        F: FnMut(u32, u32, u32) -> bool,
    {
        let mut report = RasterReport::default();
        let (width, height) = size;
        if self.left.is_empty() || height == 0 || width == 0 {
            return Ok(report);
        }
        let (outside, window) = row_window(self.extents, half, size, rows);
        report.outside = outside;
        let Some((lo_row, hi_row)) = window else {
            return Ok(report);
        };
        let (_, _, vmin, vmax) = self.extents;
        let mut left = Walker::new(&self.left, true);
        let mut right = Walker::new(&self.right, false);
        let wmax = (width - 1) as f64;
        for r in lo_row..=hi_row {
            let y = r as f64;
            let (a, b) = ((y - half).max(vmin), (y + half).min(vmax));
            let l = left.at(self.star.0.max(a).min(b));
            let h = right.at(self.star.1.max(a).min(b));
            let (outside, span) = row_span(l, h, half, wmax);
            report.outside |= outside;
            let Some((x0, x1)) = span else {
                continue;
            };
            report.inside = true;
            if emit(r, x0, x1) {
                return Err(report);
            }
        }
        Ok(report)
    }
}

/// Stores in each chain point the slope du/dv of the piece to the next point (0 for a
/// horizontal piece, which [`Walker::at`] treats apart).
fn set_slopes(chain: &mut [[f64; 3]]) {
    for k in 0..chain.len().saturating_sub(1) {
        let (a, b) = (chain[k], chain[k + 1]);
        let dv = b[1] - a[1];
        chain[k][2] = if dv > 0.0 { (b[0] - a[0]) / dv } else { 0.0 };
    }
}

/// Evaluates a chain's x at non-decreasing heights.
struct Walker<'a> {
    chain: &'a [[f64; 3]],
    i: usize,
    left: bool,
}

impl<'a> Walker<'a> {
    fn new(chain: &'a [[f64; 3]], left: bool) -> Self {
        Walker { chain, i: 0, left }
    }

    /// The chain's x at height `v` (clamped to the chain); on a horizontal piece the
    /// outermost x (smallest for the left chain, largest for the right).
    #[inline]
    fn at(&mut self, v: f64) -> f64 {
        let c = self.chain;
        if c.len() == 1 {
            return c[0][0];
        }
        while self.i + 2 < c.len() && c[self.i + 1][1] < v {
            self.i += 1;
        }
        let (a, b) = (c[self.i], c[self.i + 1]);
        if b[1] <= a[1] {
            return if self.left {
                a[0].min(b[0])
            } else {
                a[0].max(b[0])
            };
        }
        let v = if v < a[1] {
            a[1]
        } else if v > b[1] {
            b[1]
        } else {
            v
        };
        a[0] + (v - a[1]) * a[2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::Rasterizer;
    use rand::{RngExt, SeedableRng};

    fn spans(h: &Hull, size: (u32, u32), half: f64) -> (Vec<(u32, u32, u32)>, RasterReport) {
        let mut out = Vec::new();
        let rep = h
            .raster(size, half, (0, size.1 - 1), |y, a, b| {
                out.push((y, a, b));
                false
            })
            .unwrap();
        (out, rep)
    }

    /// Same spans and report as the edge rasterizer fed with every pair of points (every hull
    /// edge is among them), on random point sets, half-sizes and offsets, some outside, ties
    /// included: bit for bit.
    #[test]
    fn equals_the_edge_rasterizer() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let size = (90, 70);
        let mut raster = Rasterizer::new(size.0, size.1);
        let mut hull = Hull::with_capacity(16);
        let mut fresh = Hull::with_capacity(16);
        let mut order = Vec::new();
        for case in 0..3000 {
            let n = rng.random_range(1..12);
            let (cx, cy) = (
                rng.random_range(-20.0..110.0),
                rng.random_range(-20.0..90.0),
            );
            let spread = rng.random_range(0.0..40.0);
            let mut pts: Vec<[f64; 2]> = (0..n)
                .map(|_| {
                    [
                        cx + rng.random_range(-spread..=spread),
                        cy + rng.random_range(-spread..=spread),
                    ]
                })
                .collect();
            if case % 7 == 0 {
                // Ties: points on shared rows and columns, integers and half-integers.
                for p in pts.iter_mut() {
                    *p = [(p[0] * 2.0).round() / 2.0, (p[1] * 2.0).round() / 2.0];
                }
            }
            let half = [0.5, 1.0, 2.5, 7.3, 16.0][case % 5];
            // Sorting from a stale order (another point set's, or a perturbed copy's) gives
            // the same hull as sorting afresh.
            hull.build_from_order(&pts, &mut order);
            fresh.build(&pts);
            assert_eq!(spans(&hull, size, half), spans(&fresh, size, half));
            let moved: Vec<[f64; 2]> = pts
                .iter()
                .map(|p| {
                    [
                        p[0] + rng.random_range(-0.3..0.3),
                        p[1] + rng.random_range(-0.3..0.3),
                    ]
                })
                .collect();
            hull.build_from_order(&moved, &mut order);
            fresh.build(&moved);
            assert_eq!(spans(&hull, size, half), spans(&fresh, size, half));
            hull.build_from_order(&pts, &mut order);
            let pairs: Vec<[usize; 2]> = (0..n).flat_map(|a| (a..n).map(move |b| [a, b])).collect();
            let mut want = Vec::new();
            let want_rep = raster
                .raster(
                    size,
                    &pts,
                    pairs.iter().copied(),
                    half,
                    (0, size.1 - 1),
                    |y, a, b| {
                        want.push((y, a, b));
                        false
                    },
                )
                .unwrap();
            let (got, rep) = spans(&hull, size, half);
            assert_eq!(got, want, "case {case}: {pts:?} half {half}");
            assert_eq!(rep, want_rep, "case {case}: {pts:?} half {half}");
        }
    }

    #[test]
    fn scaling_maps_the_hull() {
        let pts = [[3.0, 4.0], [40.0, 10.0], [20.0, 33.0], [10.0, 20.0]];
        let (s, t) = (1.0 / 16.0, 0.5 / 16.0 - 0.5);
        let mut a = Hull::with_capacity(4);
        a.build(&pts);
        let mut b = Hull::default();
        a.scaled_into(s, t, &mut b);
        let mapped: Vec<[f64; 2]> = pts.iter().map(|p| [s * p[0] + t, s * p[1] + t]).collect();
        let mut c = Hull::default();
        c.build(&mapped);
        let size = (4, 4);
        assert_eq!(spans(&b, size, 0.6), spans(&c, size, 0.6));
        assert!(!b.is_empty() && b.extents() == c.extents());
    }

    #[test]
    fn early_stop_and_row_restriction() {
        let mut h = Hull::with_capacity(4);
        h.build(&[[5.0, 5.0], [15.0, 5.0], [15.0, 15.0], [5.0, 15.0]]);
        let mut rows = Vec::new();
        let res = h.raster((40, 40), 0.5, (8, 12), |y, _, _| {
            rows.push(y);
            y == 10
        });
        assert!(res.is_err());
        assert_eq!(rows, vec![8, 9, 10]);
        assert!(h.reaches_outside(6.0, (40, 40)) && !h.reaches_outside(5.9, (40, 40)));
    }
}
