//! Flat-shaded z-buffer rendering of triangles into one camera, distortion included.
//!
//! The pinhole image is rendered (pixel centres sampled, nearest surface wins) on a canvas
//! enlarged by a margin, then, for a camera with distortion, every raw pixel takes the colour
//! at its undistorted position: the frames look like a real distorted camera's, so the
//! checker's rectification is exercised.

use std::ops::Range;

use image::{Rgb, RgbImage};
use nalgebra::{Isometry3, Point2, Point3};

use argus_checker::camera::{Camera, NEAR_PLANE};
use argus_checker::geometry::Shape;

use super::tessellate;

/// Triangles of one object with its flat colour, built by [`RenderObject::push_shape`] and
/// [`RenderObject::push_triangles`] (which record which triangles bound a convex solid).
#[derive(Clone, Debug, PartialEq)]
pub struct RenderObject {
    /// World-space triangles.
    triangles: Vec<[Point3<f64>; 3]>,
    /// RGB colour.
    color: [u8; 3],
    /// Runs of `triangles`, in order and disjoint, that bound a convex solid (the tessellated
    /// primitives): a camera outside such a solid, and clear of it by the near plane, sees
    /// none of its back faces, which are skipped.
    convex_runs: Vec<ConvexRun>,
}

/// Triangles of a [`RenderObject`] that bound one convex solid.
#[derive(Clone, Debug, PartialEq)]
struct ConvexRun {
    /// The triangles, as indices into the object's.
    triangles: Range<usize>,
    /// A point inside the solid.
    centre: Point3<f64>,
    /// The radius about `centre` of a ball holding every vertex.
    radius: f64,
}

impl RenderObject {
    /// An object of `color` with no triangles yet.
    pub fn new(color: [u8; 3]) -> Self {
        RenderObject {
            triangles: Vec::new(),
            color,
            convex_runs: Vec::new(),
        }
    }

    /// Appends the triangles of `shape` at `pose` (world); a primitive's are a convex run.
    pub fn push_shape(&mut self, shape: &Shape, pose: &Isometry3<f64>) {
        let start = self.triangles.len();
        tessellate(shape, pose, &mut self.triangles);
        if matches!(shape, Shape::Mesh(_)) {
            return;
        }
        // Primitives are tessellated about their origin, which lies inside them.
        let centre = Point3::from(pose.translation.vector);
        let radius = self.triangles[start..]
            .iter()
            .flatten()
            .map(|p| (p - centre).norm())
            .fold(0.0, f64::max);
        self.convex_runs.push(ConvexRun {
            triangles: start..self.triangles.len(),
            centre,
            radius,
        });
    }

    /// Appends world-space triangles, all drawn (no solid known).
    pub fn push_triangles(&mut self, triangles: impl IntoIterator<Item = [Point3<f64>; 3]>) {
        self.triangles.extend(triangles);
    }

    /// The world-space triangles.
    pub fn triangles(&self) -> &[[Point3<f64>; 3]] {
        &self.triangles
    }

    /// The RGB colour.
    pub fn color(&self) -> [u8; 3] {
        self.color
    }
}

/// A depth and colour buffer for one camera, drawn on object by object: the reference and
/// the current frame of a cell share the static objects, which are drawn once.
///
/// Depth is kept as inverse depth (`1/z`, 0 where nothing is drawn), so the buffer starts as
/// zeroed memory and the pages nothing is drawn on are never touched.
#[derive(Clone, Debug)]
pub struct Canvas {
    width: usize,
    height: usize,
    margin: f64,
    background: [u8; 3],
    inv_depth: Vec<f32>,
    /// RGB bytes, row-major (the layout of an `RgbImage`).
    color: Vec<u8>,
}

impl Canvas {
    /// An empty canvas for `cam` over a uniform `background`.
    pub fn new(cam: &Camera, background: [u8; 3]) -> Self {
        let margin = distortion_margin(cam);
        let cw = cam.width() as usize + 2 * margin;
        let ch = cam.height() as usize + 2 * margin;
        let mut color = vec![0u8; 3 * cw * ch];
        if background != [0, 0, 0] && cw > 0 {
            // One row pixel by pixel, the others copied from it.
            let (first, rest) = color.split_at_mut(3 * cw);
            for px in first.chunks_exact_mut(3) {
                px.copy_from_slice(&background);
            }
            for row in rest.chunks_exact_mut(3 * cw) {
                row.copy_from_slice(first);
            }
        }
        Canvas {
            width: cw,
            height: ch,
            margin: margin as f64,
            background,
            inv_depth: vec![0.0; cw * ch],
            color,
        }
    }

    /// Draws `objects` (nearest surface wins; on a tie the one drawn first).
    pub fn draw(&mut self, cam: &Camera, objects: &[RenderObject]) {
        let eye = cam.center();
        let ofw = cam.optical_from_world();
        for o in objects {
            let mut next = 0;
            for run in &o.convex_runs {
                for t in &o.triangles[next..run.triangles.start] {
                    draw_triangle(self, cam, t, o.color);
                }
                let tris = &o.triangles[run.triangles.clone()];
                // Only a solid wholly beyond the near plane: clipping opens one reaching
                // through it, and a camera inside one (inside its ball) sees it from inside.
                let cull = (ofw * run.centre).z - run.radius > NEAR_PLANE;
                for t in tris {
                    if !cull || side(t, &eye, &run.centre) != Side::Back {
                        draw_triangle(self, cam, t, o.color);
                    }
                }
                next = run.triangles.end;
            }
            for t in &o.triangles[next..] {
                draw_triangle(self, cam, t, o.color);
            }
        }
    }

    /// The image `cam` records (distorted, when it has distortion).
    pub fn image(&self, cam: &Camera) -> RgbImage {
        self.image_with(&Lens::new(cam, self))
    }

    /// The image through `lens` (made for this canvas's camera): faster for several images.
    pub fn image_with(&self, lens: &Lens) -> RgbImage {
        match &lens.index {
            None => self.as_image(self.color.clone()),
            Some(index) => self.through(index, lens),
        }
    }

    /// The image through `lens`, consuming the canvas (no copy without distortion).
    pub fn into_image_with(self, lens: &Lens) -> RgbImage {
        match &lens.index {
            None => {
                let (w, h) = (self.width as u32, self.height as u32);
                // The buffer holds exactly 3·w·h bytes by construction.
                RgbImage::from_raw(w, h, self.color).unwrap_or_else(|| RgbImage::new(w, h))
            }
            Some(index) => self.through(index, lens),
        }
    }

    fn as_image(&self, color: Vec<u8>) -> RgbImage {
        let (w, h) = (self.width as u32, self.height as u32);
        // The buffer holds exactly 3·w·h bytes by construction.
        RgbImage::from_raw(w, h, color).unwrap_or_else(|| RgbImage::new(w, h))
    }

    fn through(&self, index: &[usize], lens: &Lens) -> RgbImage {
        let mut img = RgbImage::new(lens.width, lens.height);
        for (px, &i) in img.pixels_mut().zip(index) {
            *px = Rgb(if i < self.inv_depth.len() {
                [
                    self.color[3 * i],
                    self.color[3 * i + 1],
                    self.color[3 * i + 2],
                ]
            } else {
                self.background
            });
        }
        img
    }
}

/// Per raw pixel of a camera, the canvas pixel it shows (its undistorted position, rounded),
/// or none (the background): computed once per camera.
#[derive(Clone, Debug)]
pub struct Lens {
    width: u32,
    height: u32,
    /// Canvas index per raw pixel, row-major, `usize::MAX` for the background; `None` without
    /// distortion (the canvas is the image).
    index: Option<Vec<usize>>,
}

impl Lens {
    /// The lens of `cam` onto `canvas` (a canvas made for `cam`).
    pub fn new(cam: &Camera, canvas: &Canvas) -> Self {
        let (w, h) = (cam.width(), cam.height());
        let (cw, ch) = (canvas.width, canvas.height);
        let distorted = cam.distortion().is_some_and(|d| !d.is_zero());
        if !distorted && (cw, ch) == (w as usize, h as usize) {
            return Lens {
                width: w,
                height: h,
                index: None,
            };
        }
        let mut index = Vec::with_capacity(w as usize * h as usize);
        for y in 0..h {
            for x in 0..w {
                let p = if distorted {
                    cam.undistorted_pixel(x as f64, y as f64)
                } else {
                    Point2::new(x as f64, y as f64)
                };
                let (cx, cy) = ((p.x + canvas.margin).round(), (p.y + canvas.margin).round());
                let inside = cx >= 0.0 && cy >= 0.0 && (cx as usize) < cw && (cy as usize) < ch;
                index.push(if inside {
                    cy as usize * cw + cx as usize
                } else {
                    usize::MAX
                });
            }
        }
        Lens {
            width: w,
            height: h,
            index: Some(index),
        }
    }
}

/// Renders `objects` as seen by `cam` over a uniform `background`.
pub fn render_view(cam: &Camera, objects: &[RenderObject], background: [u8; 3]) -> RgbImage {
    let mut canvas = Canvas::new(cam, background);
    canvas.draw(cam, objects);
    let lens = Lens::new(cam, &canvas);
    canvas.into_image_with(&lens)
}

/// Canvas margin (pixels) that covers every raw pixel's undistorted position.
fn distortion_margin(cam: &Camera) -> usize {
    if cam.distortion().is_none_or(|d| d.is_zero()) {
        return 0;
    }
    let (w, h) = (cam.width() as f64, cam.height() as f64);
    let mut m: f64 = 0.0;
    let n = 32;
    for k in 0..=n {
        let t = k as f64 / n as f64;
        for (u, v) in [
            (t * (w - 1.0), 0.0),
            (t * (w - 1.0), h - 1.0),
            (0.0, t * (h - 1.0)),
            (w - 1.0, t * (h - 1.0)),
        ] {
            let p = cam.undistorted_pixel(u, v);
            m = m
                .max(-p.x)
                .max(-p.y)
                .max(p.x - (w - 1.0))
                .max(p.y - (h - 1.0));
        }
    }
    (m.max(0.0).ceil() as usize + 2).min(4 * cam.width().max(cam.height()) as usize)
}

/// Which way a triangle of a convex solid turns to an eye.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    /// The eye is strictly on the outer side of its plane (`centre`, inside, on the other).
    Front,
    /// The eye is strictly on the inner side, with `centre`: seen from outside the solid,
    /// every pixel it covers is covered by a nearer front face.
    Back,
    /// Neither (edge-on, or degenerate).
    Edge,
}

fn side(t: &[Point3<f64>; 3], eye: &Point3<f64>, centre: &Point3<f64>) -> Side {
    let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
    let (e, c) = (n.dot(&(eye - t[0])), n.dot(&(centre - t[0])));
    if e * c < 0.0 {
        Side::Front
    } else if e * c > 0.0 {
        Side::Back
    } else {
        Side::Edge
    }
}

fn draw_triangle(canvas: &mut Canvas, cam: &Camera, tri: &[Point3<f64>; 3], color: [u8; 3]) {
    let ofw = cam.optical_from_world();
    let p: [Point3<f64>; 3] = tri.map(|v| ofw * v);
    // Clip against the near plane (Sutherland–Hodgman on one plane).
    let mut poly: [Point3<f64>; 4] = [Point3::origin(); 4];
    let mut n = 0;
    for i in 0..3 {
        let (a, b) = (p[i], p[(i + 1) % 3]);
        let (ia, ib) = (a.z >= NEAR_PLANE, b.z >= NEAR_PLANE);
        if ia {
            poly[n] = a;
            n += 1;
        }
        if ia != ib {
            let t = (NEAR_PLANE - a.z) / (b.z - a.z);
            poly[n] = a + (b - a) * t;
            n += 1;
        }
    }
    if n < 3 {
        return;
    }
    let k = cam.intrinsics();
    let m = canvas.margin;
    let proj: [(f64, f64, f64); 4] = poly.map(|q| {
        (
            k.fx * q.x / q.z.max(1e-12) + k.cx + m,
            k.fy * q.y / q.z.max(1e-12) + k.cy + m,
            1.0 / q.z.max(1e-12),
        )
    });
    for i in 1..n - 1 {
        fill(canvas, proj[0], proj[i], proj[i + 1], color);
    }
}

/// A projected vertex: pixel coordinates and inverse depth `(x, y, 1/z)`.
type ScreenPoint = (f64, f64, f64);

/// Fills a screen-space triangle (x, y, 1/z), sampling pixel centres.
///
/// A pixel is inside when every edge value has the sign of the area (or is zero). Along a row
/// each computed edge value is monotone in `x` (every rounding step is), so the inside pixels
/// of a row are one run: its ends are found by testing inwards from a span that bounds it (each
/// edge's crossing of the row, widened), and the pixels between are filled untested. It fills
/// exactly the pixels a test of every pixel of the bounding box would (a test compares the
/// two). Inverse depth is interpolated as the affine function it is over the triangle, kept
/// within the corners' range.
fn fill(
    canvas: &mut Canvas,
    a: (f64, f64, f64),
    b: (f64, f64, f64),
    c: (f64, f64, f64),
    color: [u8; 3],
) {
    let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
    if area.abs() < 1e-12 {
        return;
    }
    // The pixel centres (integer coordinates) within the corners' range: only they can be
    // inside. A sliver of a far-away mesh often holds none.
    let x0 = a.0.min(b.0).min(c.0).ceil().max(0.0);
    let x1 = a.0.max(b.0).max(c.0).floor().min(canvas.width as f64 - 1.0);
    let y0 = a.1.min(b.1).min(c.1).ceil().max(0.0);
    let y1 =
        a.1.max(b.1)
            .max(c.1)
            .floor()
            .min(canvas.height as f64 - 1.0);
    if !(x0 <= x1 && y0 <= y1) {
        return;
    }
    let positive = area > 0.0;
    let inside = |e: f64| if positive { e >= 0.0 } else { e <= 0.0 };
    let covers = |x: usize, y: f64| {
        let x = x as f64;
        inside(edge(b, c, x, y)) && inside(edge(c, a, x, y)) && inside(edge(a, b, x, y))
    };
    // 1/z = a.2 + dzdx (x − a.0) + dzdy (y − a.1).
    let dzdx = -((c.1 - b.1) * a.2 + (a.1 - c.1) * b.2 + (b.1 - a.1) * c.2) / area;
    let dzdy = ((c.0 - b.0) * a.2 + (a.0 - c.0) * b.2 + (b.0 - a.0) * c.2) / area;
    let (zlo, zhi) = (a.2.min(b.2).min(c.2), a.2.max(b.2).max(c.2));
    let edges = [(b, c), (c, a), (a, b)].map(|(p, q)| Edge::new(p, q, positive));
    for y in y0 as usize..=y1 as usize {
        let yf = y as f64;
        let Some((mut lo, mut hi)) = row_span(&edges, positive, yf, x0, x1) else {
            continue;
        };
        while lo <= hi && !covers(lo, yf) {
            lo += 1;
        }
        if lo > hi {
            continue;
        }
        while hi > lo && !covers(hi, yf) {
            hi -= 1;
        }
        let row_z = a.2 + dzdy * (yf - a.1);
        let row = y * canvas.width;
        for x in lo..=hi {
            let inv_z = (row_z + dzdx * (x as f64 - a.0)).clamp(zlo, zhi) as f32;
            let i = row + x;
            if inv_z > canvas.inv_depth[i] {
                canvas.inv_depth[i] = inv_z;
                canvas.color[3 * i..3 * i + 3].copy_from_slice(&color);
            }
        }
    }
}

/// The edge function of `p → q` at `(x, y)`.
fn edge(p: (f64, f64, f64), q: (f64, f64, f64), x: f64, y: f64) -> f64 {
    (q.0 - p.0) * (y - p.1) - (q.1 - p.1) * (x - p.0)
}

/// One edge `p → q` of a triangle, for finding its crossing of each row: the crossing's `x`
/// moves by `slope` per row.
#[derive(Clone, Copy)]
struct Edge {
    p: ScreenPoint,
    q: ScreenPoint,
    /// `dx/dy` along the edge (not finite for a horizontal one, or an overflow).
    slope: f64,
    /// Whether the inside lies at or right of the crossing (else at or left of it).
    lower: bool,
}

impl Edge {
    fn new(p: ScreenPoint, q: ScreenPoint, positive: bool) -> Self {
        let d = q.1 - p.1;
        Edge {
            p,
            q,
            slope: (q.0 - p.0) / d,
            lower: (d < 0.0) == positive,
        }
    }
}

/// The pixel columns of row `y` (within `x0..=x1`) that may lie inside every edge: each
/// edge's crossing of the row, widened by more than a pixel either side against rounding.
/// `None` when an edge excludes the whole row.
fn row_span(edges: &[Edge; 3], positive: bool, y: f64, x0: f64, x1: f64) -> Option<(usize, usize)> {
    let (mut lo, mut hi) = (x0, x1);
    for e in edges {
        let (p, q) = (e.p, e.q);
        // e(x) = c − d·(x − p.x), inside where its sign is the area's.
        if q.1 == p.1 {
            let c = (q.0 - p.0) * (y - p.1);
            if positive && c < 0.0 || !positive && c > 0.0 {
                return None;
            }
            continue;
        }
        let root = p.0 + (y - p.1) * e.slope;
        if !root.is_finite() {
            continue;
        }
        // Inside for x ≥ root when e grows with x in the area's sign, else x ≤ root; the
        // crossing is widened against rounding (a truncating cast, cheaper than floor and
        // ceil, saturates far out).
        if e.lower {
            lo = lo.max((root - WIDEN) as i64 as f64);
        } else {
            hi = hi.min((root + WIDEN) as i64 as f64);
        }
    }
    (lo <= hi).then_some((lo as usize, hi as usize))
}

/// How far (pixels) a row's span reaches past each edge's computed crossing before the
/// truncating cast (a floor or ceiling outwards for a crossing at or right of column 0, and
/// rounding towards column 0 left of it, where the span starts at 0 anyway): every pixel
/// less than a pixel inside the computed crossing is in the span, far more than the
/// crossing's rounding.
const WIDEN: f64 = 1.0;

/// Adds Gaussian noise of standard deviation `sigma` (grey levels) to every channel,
/// deterministically for `seed`.
pub fn add_noise(img: &mut RgbImage, sigma: f64, seed: u64) {
    use rand::{RngExt, SeedableRng};
    if sigma <= 0.0 {
        return;
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    for p in img.pixels_mut() {
        for c in p.0.iter_mut() {
            // Box–Muller.
            let (u1, u2): (f64, f64) = (rng.random_range(f64::EPSILON..1.0), rng.random());
            let g = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
            *c = (*c as f64 + sigma * g).round().clamp(0.0, 255.0) as u8;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// The plain rule: every pixel centre of the bounding box tested against the three edges,
    /// with its inverse depth by barycentric weights (`None`: not covered).
    fn covered_reference(w: usize, h: usize, t: [(f64, f64, f64); 3]) -> Vec<Option<f64>> {
        let [a, b, c] = t;
        let mut out = vec![None; w * h];
        let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
        if area.abs() < 1e-12 {
            return out;
        }
        let inside = |e: f64| if area > 0.0 { e >= 0.0 } else { e <= 0.0 };
        for y in 0..h {
            for x in 0..w {
                let (xf, yf) = (x as f64, y as f64);
                let (e0, e1, e2) = (edge(b, c, xf, yf), edge(c, a, xf, yf), edge(a, b, xf, yf));
                if inside(e0) && inside(e1) && inside(e2) {
                    out[y * w + x] = Some((e0 * a.2 + e1 * b.2 + e2 * c.2) / area);
                }
            }
        }
        out
    }

    #[test]
    fn row_spans_fill_exactly_the_pixels_of_the_plain_rule() {
        let (w, h) = (64usize, 48usize);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let (mut filled, mut worst) = (0, 0.0f64);
        for k in 0..4000 {
            let mut v = || {
                // Mostly inside, some far outside, some on pixel centres exactly, slivers.
                let (x, y): (f64, f64) = match k % 4 {
                    0 => (rng.random_range(-10.0..74.0), rng.random_range(-10.0..58.0)),
                    1 => (rng.random_range(-1e4..1e4), rng.random_range(-1e4..1e4)),
                    2 => (
                        rng.random_range(-2..66) as f64,
                        rng.random_range(-2..50) as f64,
                    ),
                    _ => (
                        rng.random_range(0.0..64.0),
                        20.0 + rng.random_range(0.0..1e-3),
                    ),
                };
                (x, y, rng.random_range(0.1..2.0))
            };
            let t = [v(), v(), v()];
            let mut canvas = Canvas {
                width: w,
                height: h,
                margin: 0.0,
                background: [0, 0, 0],
                inv_depth: vec![0.0; w * h],
                color: vec![0; 3 * w * h],
            };
            fill(&mut canvas, t[0], t[1], t[2], [255, 1, 1]);
            let got: Vec<bool> = canvas.inv_depth.iter().map(|&d| d > 0.0).collect();
            let want = covered_reference(w, h, t);
            let covered: Vec<bool> = want.iter().map(Option::is_some).collect();
            assert_eq!(got, covered, "triangle {k}: {t:?}");
            filled += got.iter().filter(|&&f| f).count();
            for (&d, z) in canvas.inv_depth.iter().zip(&want) {
                if let Some(z) = z {
                    worst = worst.max((f64::from(d) - z).abs() / z);
                }
            }
        }
        assert!(
            filled > 100_000,
            "the triangles must cover pixels: {filled}"
        );
        // The affine interpolation agrees with the barycentric one to within f32 rounding.
        assert!(worst < 1e-6, "relative inverse-depth error {worst}");
    }
}
