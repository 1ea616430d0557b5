//! Per-pixel depth range of the grown workspace box along each pixel's viewing cone.
//!
//! For pixel p, `[z0, z1]` bounds the optical depth of every point of the workspace box (grown
//! by its tolerance) inside p's cone (the rays through p's pixel square). It is exact, not just
//! the corner rays' range: a box edge or vertex can poke into the cone nearer (or farther)
//! than any corner ray meets the box, so box edges are clipped to every cone they cross too.

use nalgebra::Point3;

use crate::camera::{Camera, NEAR_PLANE};
use crate::geometry::WorkspaceBox;
use crate::raster::Rasterizer;

/// Depth ranges per pixel of one camera; `None` where the cone misses the box.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthMap {
    width: u32,
    height: u32,
    z: Vec<[f64; 2]>,
}

const NONE: [f64; 2] = [f64::INFINITY, f64::NEG_INFINITY];

impl DepthMap {
    /// Computes the map of `camera` for `ws`.
    pub fn new(camera: &Camera, ws: &WorkspaceBox) -> Self {
        let (w, h) = (camera.width(), camera.height());
        let mut z = vec![NONE; (w * h) as usize];
        let centre = camera.center();
        // 1. Corner rays, shared between neighbouring pixels.
        let gw = (w + 1) as usize;
        let corner: Vec<Option<(f64, f64)>> = (0..(h + 1) as usize * gw)
            .map(|k| {
                let (i, j) = ((k % gw) as f64 - 0.5, (k / gw) as f64 - 0.5);
                ws.clip_ray(&centre, &camera.pixel_ray(i, j))
            })
            .collect();
        for y in 0..h as usize {
            for x in 0..w as usize {
                let cell = &mut z[y * w as usize + x];
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    if let Some((a, b)) = corner[(y + dy) * gw + x + dx] {
                        cell[0] = cell[0].min(a);
                        cell[1] = cell[1].max(b);
                    }
                }
            }
        }
        // 2. Box edges (their end points cover box vertices inside a cone).
        let c = ws.grown_corners();
        let ofw = camera.optical_from_world();
        let k = camera.intrinsics();
        let mut raster = Rasterizer::new(w, h);
        for a in 0..8usize {
            for axis in 0..3 {
                let b = a | (1 << axis);
                if b == a {
                    continue;
                }
                let Some((pa, pb)) = clip_near(ofw * c[a], ofw * c[b]) else {
                    continue;
                };
                let pts = [
                    [k.fx * pa.x / pa.z + k.cx, k.fy * pa.y / pa.z + k.cy],
                    [k.fx * pb.x / pb.z + k.cx, k.fy * pb.y / pb.z + k.cy],
                ];
                let _ = raster.raster(
                    (w, h),
                    &pts,
                    std::iter::once([0usize, 1]),
                    0.5,
                    (0, h - 1),
                    |y, x0, x1| {
                        for x in x0..=x1 {
                            if let Some((za, zb)) =
                                clip_to_pixel_cone(&pa, &pb, x as f64, y as f64, k)
                            {
                                let cell = &mut z[(y * w + x) as usize];
                                cell[0] = cell[0].min(za);
                                cell[1] = cell[1].max(zb);
                            }
                        }
                        false
                    },
                );
            }
        }
        // Box edges were clipped at the near plane above; if part of the box is that close to
        // (or behind) the camera, the nearest depth inside a cone may be lost: start every
        // cone that sees the box at the camera centre instead.
        if c.iter().any(|p| (ofw * p).z < NEAR_PLANE) {
            for cell in z.iter_mut().filter(|c| c[0] <= c[1]) {
                cell[0] = 0.0;
            }
        }
        DepthMap {
            width: w,
            height: h,
            z,
        }
    }

    /// The depth range of pixel `(x, y)`, if its cone meets the box.
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> Option<(f64, f64)> {
        let [a, b] = self.z[(y * self.width + x) as usize];
        (a <= b).then_some((a.max(0.0), b))
    }

    /// Image size.
    pub fn dimensions(&self) -> (u32, u32) {
        (self.width, self.height)
    }
}

/// The part of segment `a`–`b` (optical frame) at depth >= NEAR_PLANE.
fn clip_near(a: Point3<f64>, b: Point3<f64>) -> Option<(Point3<f64>, Point3<f64>)> {
    match (a.z >= NEAR_PLANE, b.z >= NEAR_PLANE) {
        (true, true) => Some((a, b)),
        (false, false) => None,
        (ina, _) => {
            let t = (NEAR_PLANE - a.z) / (b.z - a.z);
            let m = a + (b - a) * t;
            let m = Point3::new(m.x, m.y, NEAR_PLANE);
            Some(if ina { (a, m) } else { (m, b) })
        }
    }
}

/// Clips segment `a`–`b` (optical frame, z > 0) to the cone of pixel `(u, v)`; returns the
/// depths of the clipped end points (min, max).
fn clip_to_pixel_cone(
    a: &Point3<f64>,
    b: &Point3<f64>,
    u: f64,
    v: f64,
    k: &crate::camera::Intrinsics,
) -> Option<(f64, f64)> {
    let (xl, xh) = ((u - 0.5 - k.cx) / k.fx, (u + 0.5 - k.cx) / k.fx);
    let (yl, yh) = ((v - 0.5 - k.cy) / k.fy, (v + 0.5 - k.cy) / k.fy);
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    // Each constraint g(t) = g0 + t * g1 >= 0.
    let cons = [
        (a.x - xl * a.z, d.x - xl * d.z),
        (xh * a.z - a.x, xh * d.z - d.x),
        (a.y - yl * a.z, d.y - yl * d.z),
        (yh * a.z - a.y, yh * d.z - d.y),
    ];
    let slack = 1e-12 * (1.0 + a.coords.norm() + b.coords.norm());
    for (g0, g1) in cons {
        let g0 = g0 + slack;
        if g1.abs() < 1e-300 {
            if g0 < 0.0 {
                return None;
            }
            continue;
        }
        let t = -g0 / g1;
        if g1 > 0.0 {
            t0 = t0.max(t);
        } else {
            t1 = t1.min(t);
        }
        if t0 > t1 {
            return None;
        }
    }
    let (za, zb) = (a.z + t0 * d.z, a.z + t1 * d.z);
    Some((za.min(zb), za.max(zb)))
}
