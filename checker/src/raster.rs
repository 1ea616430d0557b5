//! Conservative scan conversion of convex polygons.
//!
//! A pixel `(x, y)` is reported when its square grown to half-size `half`
//! (`[x − half, x + half] × [y − half, y + half]`) touches the convex hull of the given points.
//! With `half = ½` that is "the pixel square touches the polygon", the rule every silhouette
//! uses; `half = ½ + m` is the same set dilated by an m-pixel square, exactly, so dilation costs
//! nothing extra. The caller passes segments that include every edge of the hull (extra
//! segments inside the hull are harmless): per row, the hull's extent inside the row's band is
//! attained on a hull edge, so the min/max over the segments clipped to the band is exact.

/// `x.floor()` without a libm call on baseline x86-64 (saturating for huge values).
#[inline]
pub(crate) fn floor(x: f64) -> f64 {
    let i = x as i64 as f64;
    if i > x { i - 1.0 } else { i }
}

/// `x.ceil()` without a libm call on baseline x86-64 (saturating for huge values).
#[inline]
pub(crate) fn ceil(x: f64) -> f64 {
    let i = x as i64 as f64;
    if i < x { i + 1.0 } else { i }
}

/// Slack added on both sides of every span and row range to absorb rounding.
pub(crate) const EPS: f64 = 1e-7;

/// Whether the convex hull of `points`, with pixel half-size `half`, touches pixels outside a
/// `width` x `height` image (the rule [`Rasterizer::raster`] reports as `outside`).
pub fn reaches_outside(points: &[[f64; 2]], half: f64, size: (u32, u32)) -> bool {
    row_window(extents(points), half, size, (0, 0)).0
}

/// For a polygon with `extents` `(umin, umax, vmin, vmax)` and pixel half-size `half` in an
/// image of `size`: whether it touches pixels outside the image, and the rows it covers
/// within `rows` and the image (`None` when none, or when no column of the image is met).
pub(crate) fn row_window(
    (umin, umax, vmin, vmax): (f64, f64, f64, f64),
    half: f64,
    (width, height): (u32, u32),
    rows: (u32, u32),
) -> (bool, Option<(u32, u32)>) {
    let (r0, r1) = (ceil(vmin - half - EPS), floor(vmax + half + EPS));
    let (u0, u1) = (ceil(umin - half - EPS), floor(umax + half + EPS));
    let (hmax, wmax) = (height as f64 - 1.0, width as f64 - 1.0);
    let outside = r0 < 0.0 || r1 > hmax || u0 < 0.0 || u1 > wmax;
    let lo_row = r0.max(rows.0 as f64).max(0.0);
    let hi_row = r1.min(rows.1 as f64).min(hmax);
    if lo_row > hi_row || u1 < 0.0 || u0 > wmax {
        return (outside, None);
    }
    (outside, Some((lo_row as u32, hi_row as u32)))
}

/// The pixel span of a row whose polygon extent in its band is `[lo, hi]`, at half-size
/// `half`: whether it reaches outside an image whose last column is `wmax`, and the span
/// clipped to the image (`None` when nothing is left).
#[inline]
pub(crate) fn row_span(lo: f64, hi: f64, half: f64, wmax: f64) -> (bool, Option<(u32, u32)>) {
    let x0 = ceil(lo - half - EPS);
    let x1 = floor(hi + half + EPS);
    let outside = x0 < 0.0 || x1 > wmax;
    let (x0, x1) = (x0.max(0.0), x1.min(wmax));
    (outside, (x0 <= x1).then_some((x0 as u32, x1 as u32)))
}

/// `(umin, umax, vmin, vmax)` of `points`.
pub(crate) fn extents(points: &[[f64; 2]]) -> (f64, f64, f64, f64) {
    points.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), p| (a.min(p[0]), b.max(p[0]), c.min(p[1]), d.max(p[1])),
    )
}

/// Where a rasterized polygon went relative to the image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RasterReport {
    /// Some touched pixel lies outside the image (the spans delivered are clipped).
    pub outside: bool,
    /// At least one pixel inside the image was touched.
    pub inside: bool,
}

/// Reusable per-row scratch for [`Rasterizer::raster`]; no allocation per polygon.
#[derive(Clone, Debug)]
pub struct Rasterizer {
    width: u32,
    height: u32,
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Rasterizer {
    /// Scratch for images of `width` x `height`.
    pub fn new(width: u32, height: u32) -> Self {
        Rasterizer {
            width,
            height,
            lo: vec![f64::INFINITY; height as usize],
            hi: vec![f64::NEG_INFINITY; height as usize],
        }
    }

    /// Whether the scratch serves images up to `width` x `height`.
    pub fn fits(&self, width: u32, height: u32) -> bool {
        self.width >= width && self.height >= height
    }

    /// Rasterizes the convex hull of `points` (whose edges are among `segments`, index pairs
    /// into `points`) with pixel half-size `half`, restricted to rows `rows.0..=rows.1`.
    /// Calls `emit(y, x0, x1)` per row with an inclusive span clipped to the image, in row
    /// order; `emit` returns `true` to stop early. Returns where the polygon went and whether
    /// `emit` stopped it (`Err(report)` when stopped).
    pub fn raster<F>(
        &mut self,
        size: (u32, u32),
        points: &[[f64; 2]],
        segments: impl Iterator<Item = [usize; 2]> + Clone,
        half: f64,
        rows: (u32, u32),
        mut emit: F,
    ) -> Result<RasterReport, RasterReport>
    where
        F: FnMut(u32, u32, u32) -> bool,
    {
        let mut report = RasterReport::default();
        let (width, height) = size;
        assert!(
            self.fits(width, height),
            "rasterizer scratch is smaller than the image"
        );
        if points.is_empty() || height == 0 || width == 0 {
            return Ok(report);
        }
        let (outside, window) = row_window(extents(points), half, size, rows);
        report.outside = outside;
        let Some((lo_row, hi_row)) = window else {
            return Ok(report);
        };
        let (lo_row, hi_row) = (lo_row as usize, hi_row as usize);
        // A single point or a set of points on one row band is handled by the segment pass as
        // long as every point is the end of some segment; points with no segment are added as
        // degenerate segments by the caller when needed.
        for [a, b] in segments.clone() {
            let (pa, pb) = (points[a], points[b]);
            let (pa, pb) = if pa[1] <= pb[1] { (pa, pb) } else { (pb, pa) };
            let s0 = ceil(pa[1] - half - EPS).max(lo_row as f64) as usize;
            let s1f = floor(pb[1] + half + EPS).min(hi_row as f64);
            if s1f < s0 as f64 {
                continue;
            }
            let s1 = s1f as usize;
            let dv = pb[1] - pa[1];
            if dv <= 1e-12 {
                let (ua, ub) = (pa[0].min(pb[0]), pa[0].max(pb[0]));
                for r in s0..=s1 {
                    self.lo[r] = self.lo[r].min(ua);
                    self.hi[r] = self.hi[r].max(ub);
                }
                continue;
            }
            let slope = (pb[0] - pa[0]) / dv;
            // The hot loop. For finite points (projections in front of the near plane) this
            // is the plain per-row formula `x(clamp(r ± half))` with its min/max: va <= vb,
            // so with slope >= 0 the rounded xa <= xb (rounding is monotone), else xb <= xa;
            // plain comparisons replace the NaN-aware f64::min/max (same values for finite
            // inputs). tests::hot_loop_equals_the_plain_formula compares bit for bit.
            let (pa0, pa1, pb1) = (pa[0], pa[1], pb[1]);
            let clamp = |v: f64| {
                if v < pa1 {
                    pa1
                } else if v > pb1 {
                    pb1
                } else {
                    v
                }
            };
            let rising = slope >= 0.0;
            let rows = self.lo[s0..=s1].iter_mut().zip(&mut self.hi[s0..=s1]);
            for (k, (lo, hi)) in rows.enumerate() {
                let r = (s0 + k) as f64;
                let xa = pa0 + (clamp(r - half) - pa1) * slope;
                let xb = pa0 + (clamp(r + half) - pa1) * slope;
                let (mn, mx) = if rising { (xa, xb) } else { (xb, xa) };
                if mn < *lo {
                    *lo = mn;
                }
                if mx > *hi {
                    *hi = mx;
                }
            }
        }
        let wmax = (width - 1) as f64;
        let mut stopped = false;
        for r in lo_row..=hi_row {
            let (l, h) = (self.lo[r], self.hi[r]);
            self.lo[r] = f64::INFINITY;
            self.hi[r] = f64::NEG_INFINITY;
            if stopped || l > h {
                continue;
            }
            let (outside, span) = row_span(l, h, half, wmax);
            report.outside |= outside;
            let Some((x0, x1)) = span else {
                continue;
            };
            report.inside = true;
            if emit(r as u32, x0, x1) {
                stopped = true;
            }
        }
        if stopped { Err(report) } else { Ok(report) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// 2-D convex hull (test oracle only), counter-clockwise.
    fn hull(mut p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
        p.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
            (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
        };
        let mut h: Vec<[f64; 2]> = Vec::new();
        for pass in 0..2 {
            let start = h.len();
            let it: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
                Box::new(p.iter())
            } else {
                Box::new(p.iter().rev())
            };
            for &q in it {
                while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                    h.pop();
                }
                h.push(q);
            }
            h.pop();
        }
        h
    }

    /// Separating-axis test: does the square of half-size `s` at `c` touch the convex polygon?
    fn touches(poly: &[[f64; 2]], c: [f64; 2], s: f64) -> bool {
        let sq = [
            [c[0] - s, c[1] - s],
            [c[0] + s, c[1] - s],
            [c[0] + s, c[1] + s],
            [c[0] - s, c[1] + s],
        ];
        let mut axes = vec![[1.0, 0.0], [0.0, 1.0]];
        for k in 0..poly.len() {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            axes.push([-(b[1] - a[1]), b[0] - a[0]]);
        }
        axes.iter().all(|ax| {
            let proj = |p: &[f64; 2]| p[0] * ax[0] + p[1] * ax[1];
            let (pa, pb) = poly
                .iter()
                .map(proj)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                    (l.min(v), h.max(v))
                });
            let (sa, sb) = sq
                .iter()
                .map(proj)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                    (l.min(v), h.max(v))
                });
            pa <= sb && sa <= pb
        })
    }

    #[test]
    fn matches_exact_square_polygon_touching() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (w, h) = (40u32, 30u32);
        let mut r = Rasterizer::new(w, h);
        for trial in 0..400 {
            let n = rng.random_range(1..9);
            let c = [rng.random_range(-5.0..45.0), rng.random_range(-5.0..35.0)];
            let pts: Vec<[f64; 2]> = (0..n)
                .map(|_| {
                    [
                        c[0] + rng.random_range(-8.0..8.0),
                        c[1] + rng.random_range(-8.0..8.0)
                            * if trial % 5 == 0 { 0.05 } else { 1.0 },
                    ]
                })
                .collect();
            let half = [0.5, 1.5, 2.5, 0.75][trial % 4];
            let poly = if pts.len() >= 3 {
                hull(pts.clone())
            } else {
                pts.clone()
            };
            // All pairs include every hull edge.
            let (rep, spans) = all_pairs_spans(&mut r, (w, h), &pts, half);
            let mut got = vec![false; (w * h) as usize];
            for (y, x0, x1) in spans {
                for x in x0..=x1 {
                    got[(y * w + x) as usize] = true;
                }
            }
            let mut any_outside = false;
            for y in -3..h as i32 + 3 {
                for x in -3..w as i32 + 3 {
                    let exact = if poly.len() >= 3 {
                        touches(&poly, [x as f64, y as f64], half)
                    } else {
                        // Segment or point: sample it densely.
                        (0..=200).any(|k| {
                            let t = k as f64 / 200.0;
                            let (a, b) = (pts[0], *pts.last().unwrap());
                            let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                            (p[0] - x as f64).abs() <= half && (p[1] - y as f64).abs() <= half
                        })
                    };
                    let inside = x >= 0 && y >= 0 && x < w as i32 && y < h as i32;
                    if !inside {
                        any_outside |= exact;
                        continue;
                    }
                    let g = got[(y as u32 * w + x as u32) as usize];
                    if exact {
                        assert!(g, "trial {trial}: missed pixel ({x},{y})");
                    } else if g {
                        // Only pixels within rounding distance of touching may be extra.
                        assert!(
                            poly.len() < 3 || touches(&poly, [x as f64, y as f64], half + 1e-6),
                            "trial {trial}: extra pixel ({x},{y})"
                        );
                    }
                }
            }
            if any_outside {
                assert!(rep.outside, "trial {trial}: outside not reported");
            }
        }
    }

    /// Every index pair `[a, b]`, `a <= b < n` (so every hull edge and every point).
    fn all_pairs(n: usize) -> Vec<[usize; 2]> {
        (0..n).flat_map(|a| (a..n).map(move |b| [a, b])).collect()
    }

    /// The report of the raster of `pts` over all their pairs and every row of the image, and
    /// its spans.
    fn all_pairs_spans(
        r: &mut Rasterizer,
        size: (u32, u32),
        pts: &[[f64; 2]],
        half: f64,
    ) -> (RasterReport, Vec<(u32, u32, u32)>) {
        let mut spans = Vec::new();
        let rep = r.raster(
            size,
            pts,
            all_pairs(pts.len()).into_iter(),
            half,
            (0, size.1 - 1),
            |y, x0, x1| {
                spans.push((y, x0, x1));
                false
            },
        );
        (rep.expect("the spans never stop the raster"), spans)
    }

    /// The per-row formula of the segment pass as it was written first (clamp, f64::min/max).
    fn plain_rows(pts: &[[f64; 2]], segs: &[[usize; 2]], half: f64, h: usize) -> Vec<(f64, f64)> {
        let mut rows = vec![(f64::INFINITY, f64::NEG_INFINITY); h];
        for &[a, b] in segs {
            let (pa, pb) = (pts[a], pts[b]);
            let (pa, pb) = if pa[1] <= pb[1] { (pa, pb) } else { (pb, pa) };
            let s0 = ceil(pa[1] - half - EPS).max(0.0) as usize;
            let s1f = floor(pb[1] + half + EPS).min(h as f64 - 1.0);
            if s1f < s0 as f64 {
                continue;
            }
            let dv = pb[1] - pa[1];
            for (r, row) in rows.iter_mut().enumerate().take(s1f as usize + 1).skip(s0) {
                if dv <= 1e-12 {
                    row.0 = row.0.min(pa[0].min(pb[0]));
                    row.1 = row.1.max(pa[0].max(pb[0]));
                    continue;
                }
                let slope = (pb[0] - pa[0]) / dv;
                let va = (r as f64 - half).clamp(pa[1], pb[1]);
                let vb = (r as f64 + half).clamp(pa[1], pb[1]);
                let xa = pa[0] + (va - pa[1]) * slope;
                let xb = pa[0] + (vb - pa[1]) * slope;
                row.0 = row.0.min(xa.min(xb));
                row.1 = row.1.max(xa.max(xb));
            }
        }
        rows
    }

    /// Differential test of the hot loop: on random polygons (steep, flat, tiny, huge, rising
    /// and falling edges, pixel half-sizes 0.5 to 12.5) the spans equal, bit for bit, those
    /// the plain per-row formula gives.
    #[test]
    fn hot_loop_equals_the_plain_formula() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(71);
        let (w, h) = (320u32, 240u32);
        let mut r = Rasterizer::new(w, h);
        let mut spans = 0;
        for trial in 0..3000 {
            let n = rng.random_range(1..12);
            let scale = [0.3, 4.0, 40.0, 400.0][trial % 4];
            let c = [
                rng.random_range(-20.0..340.0),
                rng.random_range(-20.0..260.0),
            ];
            let pts: Vec<[f64; 2]> = (0..n)
                .map(|_| {
                    [
                        c[0] + rng.random_range(-scale..scale),
                        c[1] + rng.random_range(-scale..scale)
                            * if trial % 7 == 0 { 1e-13 } else { 1.0 },
                    ]
                })
                .collect();
            let half = rng.random_range(0.5..12.5);
            let want = plain_rows(&pts, &all_pairs(n), half, h as usize);
            let (_, got) = all_pairs_spans(&mut r, (w, h), &pts, half);
            let wmax = (w - 1) as f64;
            let expect: Vec<(u32, u32, u32)> = want
                .iter()
                .enumerate()
                .filter(|(_, (l, hi))| l <= hi)
                .filter_map(|(y, &(l, hi))| {
                    let (x0, x1) = (
                        ceil(l - half - EPS).max(0.0),
                        floor(hi + half + EPS).min(wmax),
                    );
                    (x0 <= x1).then_some((y as u32, x0 as u32, x1 as u32))
                })
                .collect();
            assert_eq!(got, expect, "trial {trial}");
            spans += got.len();
        }
        assert!(spans > 10_000, "{spans} spans");
    }

    #[test]
    fn early_stop_and_row_restriction() {
        let mut r = Rasterizer::new(20, 20);
        let pts = [[2.0, 2.0], [15.0, 2.0], [15.0, 15.0], [2.0, 15.0]];
        let segs = [[0, 1], [1, 2], [2, 3], [3, 0]];
        let mut rows = Vec::new();
        let res = r.raster(
            (20, 20),
            &pts,
            segs.iter().copied(),
            0.5,
            (5, 7),
            |y, _, _| {
                rows.push(y);
                y == 6
            },
        );
        assert!(res.is_err());
        assert_eq!(rows, vec![5, 6]);
        // The scratch is clean again: a second call sees only its own polygon.
        let mut spans = Vec::new();
        r.raster(
            (20, 20),
            &[[3.0, 3.0]],
            [[0usize, 0usize]].iter().copied(),
            0.5,
            (0, 19),
            |y, a, b| {
                spans.push((y, a, b));
                false
            },
        )
        .unwrap();
        assert_eq!(spans, vec![(3, 3, 3)]);
    }
}
