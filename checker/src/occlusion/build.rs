//! Building the [`HiddenDepth`] and [`HiddenBlocks`] bounds of one camera from the static
//! objects' convex pieces.
//!
//! **Why it is a bound.** Let `x` be a point of an obstacle the guarantee covers (masked in at
//! most θ cameras), hidden by a static object `S` from the optical centre `c`, and let `r` be
//! the ray from `c` through `x`. Then `x ∉ int S`: a point inside static geometry is hidden from
//! every camera (outside `S`, the segment to it enters `S` first; inside `S`, the camera sees
//! only `S`), so an obstacle reaching into `S` is masked in all C > θ cameras and not covered.
//! (Scenario files are refused when an obstacle reaches into a static object, so that the
//! truth never depends on a sliver too thin to cover a pixel.) For convex `S`, `r ∩ S` is one
//! interval `[t_in, t_out]`;
//! the segment `[c, x)` meets `S`, so `|x − c| > t_in`, and `x ∉ int S` then gives
//! `|x − c| ≥ t_out`: a hidden point lies at or beyond the ray's exit from `S`. With
//! `S_in ⊆ S ⊆ S_out` convex polytopes (inscribed and circumscribed pieces):
//!
//! - if `r` meets `S_in`, `t_out(S) ≥ t_out(S_in)`, the distance to a point of a *back* face of
//!   `S_in` (one whose plane has `c` on its inner side) on `r`;
//! - otherwise `t_out(S) ≥ t_in(S) ≥ t_in(S_out)`, the distance to a point of a *front* face of
//!   `S_out` on `r` (0 when `c` is inside `S_out`).
//!
//! For a mesh (whose volume need not be convex) only `S_out`, its convex hull, is used, with the
//! weaker `|x − c| > t_in(S_out)`. So every hidden point imaged in a pixel's square `Q` is at
//! least as far from `c` as the nearest point of those faces inside the pyramid of rays
//! through `Q`; the second case arises only if some ray of the pyramid misses `S_in`, which is
//! so exactly when one of the square's four corner rays does (the rays meeting a convex set
//! form a convex cone). Per pixel, each face is clipped to the pyramid (its four side planes
//! pass through `c`) and the distance from `c` to the clipped polygon is taken; the minimum
//! over faces and objects, less 1 µm for rounding and rounded down to `f32`, is the bound.
//! Pixels whose square lies inside a face's image take the distance to the corner rays'
//! quadrilateral instead of four clips (module `interior`, 2 µm less): the same set, and a
//! bound never above the clipped one (tested).
//!
//! **Blocks.** [`HiddenBlocks`] applies the same rule with a block of pixels' square for a
//! pixel's. The block's pyramid is the union of its pixels' pyramids, so the distance to a
//! face's part in it is the least of theirs. The rim (the pixels with a corner ray missing
//! `S_in`) is still rasterized per pixel, each pixel's bound folded into its block, so that a
//! block does not take `S_out`'s nearer front faces for all its pixels because one of them
//! is on the rim. So a block's bound is the least pixel bound in it but for rounding: its
//! `S_in` part is taken three times the slack lower, since the pixels' fast path takes two
//! (tested against the per-pixel bounds and against [`super::StaticGeometry::hides`]).

use nalgebra::{Point3, Vector3};

use super::blocks::HiddenBlocks;
use super::hidden::{HiddenDepth, f32_down};
use super::interior::{Interior, segment_distance2};
use super::{StaticGeometry, StaticObject};
use crate::camera::{Camera, Intrinsics};
use crate::geometry::ConvexPiece;
use crate::silhouette::ROI_BLOCK;

/// Subtracted from every distance: rounding of the clipping arithmetic.
const SLACK: f64 = 1e-6;

/// Points nearer than this to the camera plane are dropped before projection (the pyramid's
/// points there are within this distance of `c`, and [`SLACK`] is far larger).
const Z_EPS: f64 = 1e-9;

/// A face polygon in the optical frame with its plane.
struct Face {
    poly: Vec<Point3<f64>>,
    normal: Vector3<f64>,
    offset: f64,
}

pub(super) fn hidden_depth(statics: &StaticGeometry, camera: &Camera) -> Option<HiddenDepth> {
    hidden_depth_with(statics, camera, Path::Fast)
}

/// Which way pixels inside a face's image are bounded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Path {
    /// By clipping the face to every pixel's pyramid (the reference the tests compare with).
    #[cfg(test)]
    Clip,
    /// By the corner rays' quadrilateral (module `interior`) where a pixel lies inside.
    Fast,
}

/// [`hidden_depth`] by `path`.
pub(super) fn hidden_depth_with(
    statics: &StaticGeometry,
    camera: &Camera,
    path: Path,
) -> Option<HiddenDepth> {
    if statics.is_empty() {
        return None;
    }
    let (w, h) = (camera.width(), camera.height());
    let depth = bounds(statics, camera, Cells::new(w, h, 1), path);
    HiddenDepth::from_depth(w, h, depth)
}

/// The bound per [`ROI_BLOCK`]² block of `camera` (module docs, with the block's square for
/// the pixel's), or `None` when static geometry hides nothing there.
pub(super) fn hidden_blocks(statics: &StaticGeometry, camera: &Camera) -> Option<HiddenBlocks> {
    if statics.is_empty() {
        return None;
    }
    let (w, h) = (camera.width(), camera.height());
    let bound = bounds(statics, camera, Cells::new(w, h, ROI_BLOCK), Path::Fast);
    HiddenBlocks::new(w, h, bound)
}

/// Every cell's bound, row-major (`+∞` where nothing is hidden).
fn bounds(statics: &StaticGeometry, camera: &Camera, cells: Cells, path: Path) -> Vec<f32> {
    let mut depth = vec![f32::INFINITY; cells.nx as usize * cells.ny as usize];
    let to_optical = camera.optical_from_world();
    for o in statics.objects() {
        object_bound(o, to_optical, camera.intrinsics(), cells, path, &mut depth);
    }
    depth
}

/// Where bounds computed on one grid of cells go: the cell of an output grid `div` times
/// coarser (1: the same grid), `stride` cells per row.
struct Sink<'a> {
    depth: &'a mut [f32],
    div: u32,
    stride: u32,
}

impl Sink<'_> {
    /// Lowers the output cell holding cell `(x, y)` to `d`.
    fn lower(&mut self, x: u32, y: u32, d: f32) {
        let slot = &mut self.depth[((y / self.div) * self.stride + x / self.div) as usize];
        if d < *slot {
            *slot = d;
        }
    }
}

/// The cells bounds are kept for: pixels (`size` 1) or square blocks of `size`² pixels, the
/// last ones of a row or column cut by the image's edge. Cell `i` spans `[edge(i), edge(i + 1)]`.
#[derive(Clone, Copy, Debug)]
struct Cells {
    /// Image size, pixels.
    w: u32,
    h: u32,
    size: u32,
    /// Cells per row and per column.
    nx: u32,
    ny: u32,
}

impl Cells {
    fn new(w: u32, h: u32, size: u32) -> Self {
        Cells {
            w,
            h,
            size,
            nx: w.div_ceil(size),
            ny: h.div_ceil(size),
        }
    }

    /// The left edge of cell column `i` (`i <= nx`: the image's right edge at `nx`).
    fn u_edge(&self, i: u32) -> f64 {
        f64::from((i * self.size).min(self.w)) - 0.5
    }

    /// The top edge of cell row `j`.
    fn v_edge(&self, j: u32) -> f64 {
        f64::from((j * self.size).min(self.h)) - 0.5
    }

    /// The cell columns whose span meets the range of `coords` (pixel columns, then theirs).
    fn columns(&self, coords: impl Iterator<Item = f64>) -> Option<(u32, u32)> {
        pixel_range(coords, self.w).map(|(a, b)| (a / self.size, b / self.size))
    }

    /// The cell rows whose span meets the range of `coords`.
    fn rows(&self, coords: impl Iterator<Item = f64>) -> Option<(u32, u32)> {
        pixel_range(coords, self.h).map(|(a, b)| (a / self.size, b / self.size))
    }

    /// Subtracted from a clipped distance: [`SLACK`] for pixels; three times that for blocks,
    /// so that a block's bound stays at or below every pixel bound in it (the pixels' fast
    /// path takes twice [`SLACK`], and the two roundings differ).
    fn slack(&self) -> f64 {
        if self.size == 1 { SLACK } else { 3.0 * SLACK }
    }
}

/// Lowers `depth` (per cell of `cells`) by object `o`'s bound. The inscribed piece's back
/// faces are rasterized on `cells`; the rim, where rays miss the inscribed piece, always per
/// pixel (then folded into the cells): a block holding one rim pixel does not take the
/// circumscribed piece's nearer front faces for all its pixels.
fn object_bound(
    o: &StaticObject,
    to_optical: &nalgebra::Isometry3<f64>,
    k: &Intrinsics,
    cells: Cells,
    path: Path,
    depth: &mut [f32],
) {
    let outer = o.outer.transformed(to_optical);
    let inner = o.inner.as_ref().map(|p| p.transformed(to_optical));
    let stride = cells.nx;
    // Back faces of the inscribed piece: the exit of every ray that meets it.
    if let Some(inner) = &inner {
        let mut sink = Sink {
            depth: &mut *depth,
            div: 1,
            stride,
        };
        for f in faces(inner, |offset| offset >= -1e-12) {
            raster_face(&f, k, cells, path, &mut sink, &|_, _| true);
        }
    }
    if o.exact_polytope {
        return;
    }
    // Rays that miss the inscribed piece: the entry into the circumscribed one. Each pixel
    // corner's ray is asked once (a corner is shared by four pixels): 0 not yet asked, 1
    // meets the inscribed piece, 2 misses it.
    let pixels = Cells::new(cells.w, cells.h, 1);
    let (w, h) = (cells.w, cells.h);
    let mut sink = Sink {
        depth,
        div: cells.size,
        stride,
    };
    let corners: Vec<std::cell::Cell<u8>> = match &inner {
        None => Vec::new(),
        Some(_) => vec![std::cell::Cell::new(0); (w as usize + 1) * (h as usize + 1)],
    };
    let misses = |p: &ConvexPiece, cx: u32, cy: u32| {
        let slot = &corners[cy as usize * (w as usize + 1) + cx as usize];
        if slot.get() == 0 {
            let ray = k.ray(f64::from(cx) - 0.5, f64::from(cy) - 0.5);
            slot.set(if ray_meets(p, &ray) { 1 } else { 2 });
        }
        slot.get() == 2
    };
    let rim = |x: u32, y: u32| match &inner {
        None => true,
        Some(p) => [(0, 0), (1, 0), (1, 1), (0, 1)]
            .iter()
            .any(|&(dx, dy)| misses(p, x + dx, y + dy)),
    };
    let inside_outer = outer.faces.iter().all(|f| f.offset >= 0.0);
    if inside_outer {
        for y in 0..h {
            for x in 0..w {
                if rim(x, y) {
                    sink.lower(x, y, 0.0);
                }
            }
        }
        return;
    }
    for f in faces(&outer, |offset| offset <= 1e-12) {
        raster_face(&f, k, pixels, path, &mut sink, &rim);
    }
}

trait PixelRay {
    fn ray(&self, u: f64, v: f64) -> Vector3<f64>;
}

impl PixelRay for Intrinsics {
    fn ray(&self, u: f64, v: f64) -> Vector3<f64> {
        Vector3::new((u - self.cx) / self.fx, (v - self.cy) / self.fy, 1.0)
    }
}

/// Whether the ray from the origin along `d` meets `piece` (with a margin that never says
/// "meets" for a ray that only grazes it).
fn ray_meets(piece: &ConvexPiece, d: &Vector3<f64>) -> bool {
    let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
    for f in &piece.faces {
        let nd = f.normal.dot(d);
        if nd.abs() < 1e-300 {
            if f.offset <= 0.0 {
                return false;
            }
        } else if nd > 0.0 {
            hi = hi.min(f.offset / nd);
        } else {
            lo = lo.max(f.offset / nd);
        }
    }
    hi - lo > 1e-9
}

/// The distinct faces of `piece` whose plane offset (optical frame: the origin is the camera)
/// passes `keep`, as polygons.
fn faces(piece: &ConvexPiece, keep: impl Fn(f64) -> bool) -> Vec<Face> {
    let mut out: Vec<Face> = Vec::new();
    for (fi, f) in piece.faces.iter().enumerate() {
        if !keep(f.offset) {
            continue;
        }
        let dup = out
            .iter()
            .any(|g| (g.normal - f.normal).norm() < 1e-12 && (g.offset - f.offset).abs() < 1e-12);
        if dup {
            continue;
        }
        let poly = piece.face_polygon(fi);
        if !poly.is_empty() {
            out.push(Face {
                poly,
                normal: f.normal,
                offset: f.offset,
            });
        }
    }
    out
}

/// Keeps the part of `poly` where `a · p >= 0` (Sutherland–Hodgman, one plane).
fn clip(poly: &[Point3<f64>], a: &Vector3<f64>, out: &mut Vec<Point3<f64>>) {
    out.clear();
    let n = poly.len();
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        let (sp, sq) = (a.dot(&p.coords), a.dot(&q.coords));
        if sp >= 0.0 {
            out.push(p);
        }
        if (sp >= 0.0) != (sq >= 0.0) {
            let t = sp / (sp - sq);
            out.push(p + (q - p) * t);
        }
    }
}

/// Distance from the origin to the convex polygon `poly` lying in the plane `n · p = offset`
/// (never more than the true distance).
fn distance(poly: &[Point3<f64>], n: &Vector3<f64>, offset: f64) -> f64 {
    match poly.len() {
        0 => f64::INFINITY,
        1 => poly[0].coords.norm(),
        _ => {
            let foot = n * offset;
            let m = poly.len();
            let inside = m >= 3
                && (0..m).all(|i| {
                    let (a, b) = (poly[i], poly[(i + 1) % m]);
                    let e = b - a;
                    let s = e.cross(&(foot - a.coords)).dot(n);
                    s >= -1e-9 * e.norm() * (foot - a.coords).norm().max(1e-9)
                });
            if inside {
                return offset.abs();
            }
            (0..m)
                .map(|i| segment_distance2(&poly[i], &poly[(i + 1) % m]).sqrt())
                .fold(f64::INFINITY, f64::min)
        }
    }
}

/// The pixels `0..n` whose square `[i − ½, i + ½]` meets the range of `coords`, if any.
fn pixel_range(coords: impl Iterator<Item = f64>, n: u32) -> Option<(u32, u32)> {
    let (lo, hi) = coords.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
        (a.min(c), b.max(c))
    });
    let first = ((lo - 0.5).ceil().max(0.0)).min(f64::from(n)) as u32;
    let last = (hi + 0.5).floor().min(f64::from(n) - 1.0);
    (last >= 0.0 && first < n).then_some((first, last as u32))
}

/// Lowers `sink` over every cell of `cells` (passing `want`) whose pyramid meets face `f`,
/// to the distance from the origin to the part of `f` in the pyramid.
fn raster_face(
    f: &Face,
    k: &Intrinsics,
    cells: Cells,
    path: Path,
    sink: &mut Sink,
    want: &dyn Fn(u32, u32) -> bool,
) {
    let interior = match path {
        Path::Fast if cells.size == 1 => Interior::new(&f.poly, k, &f.normal, f.offset),
        _ => None,
    };
    let mut front = Vec::with_capacity(f.poly.len() + 1);
    clip(&f.poly, &Vector3::new(0.0, 0.0, 1.0), &mut front);
    // Points on the camera plane (crossings computed there may round to a tiny negative Z)
    // are lifted to Z_EPS, never dropped: dropping one would lose part of the face.
    for p in &mut front {
        if p.z < Z_EPS {
            p.z = Z_EPS;
        }
    }
    if front.is_empty() {
        return;
    }
    let u_of = |p: &Point3<f64>| k.fx * p.x / p.z + k.cx;
    let v_of = |p: &Point3<f64>| k.fy * p.y / p.z + k.cy;
    let Some((x0, x1)) = cells.columns(front.iter().map(u_of)) else {
        return;
    };
    let slack = cells.slack();
    let (mut strip, mut tmp, mut cell) = (Vec::new(), Vec::new(), Vec::new());
    let mut fast = Vec::new();
    for x in x0..=x1 {
        let (u0, u1) = (cells.u_edge(x), cells.u_edge(x + 1));
        // u >= u0: fx X − (u0 − cx) Z >= 0;  u <= u1: (u1 − cx) Z − fx X >= 0.
        clip(&front, &Vector3::new(k.fx, 0.0, -(u0 - k.cx)), &mut tmp);
        clip(&tmp, &Vector3::new(-k.fx, 0.0, u1 - k.cx), &mut strip);
        if strip.is_empty() {
            continue;
        }
        let Some((y0, y1)) = cells.rows(strip.iter().map(v_of)) else {
            continue;
        };
        let inside = interior.as_ref().and_then(|i| i.rows(x, (y0, y1)));
        if let (Some(i), Some(rows)) = (&interior, inside) {
            i.column_distances(k, &f.normal, f.offset, x, rows, &mut fast);
        }
        for y in y0..=y1 {
            if let Some((a, b)) = inside
                && (a..=b).contains(&y)
                && let Some(d) = fast[(y - a) as usize]
            {
                if want(x, y) {
                    sink.lower(x, y, f32_down(d - 2.0 * SLACK));
                }
                continue;
            }
            let (v0, v1) = (cells.v_edge(y), cells.v_edge(y + 1));
            clip(&strip, &Vector3::new(0.0, k.fy, -(v0 - k.cy)), &mut tmp);
            clip(&tmp, &Vector3::new(0.0, -k.fy, v1 - k.cy), &mut cell);
            if cell.is_empty() || !want(x, y) {
                continue;
            }
            sink.lower(x, y, f32_down(distance(&cell, &f.normal, f.offset) - slack));
        }
    }
}
