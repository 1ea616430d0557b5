//! The epipolar region of a pixel of one camera in another, and the exact test of whether it
//! touches object pixels there.
//!
//! Region of pixel p of camera i in camera j: the four corner rays of p's pixel square taken
//! between p's depth range `[z0, z1]` (see [`super::DepthMap`]) form a truncated pyramid;
//! its projection into j (clipped at j's near plane) is the region, grown by the epipolar
//! tolerance. An object pixel q of j is hit when q's square, grown to half-size ½ + tolerance,
//! touches the projection. This one definition serves the oracle and the fast path.

use nalgebra::Point3;

use crate::camera::{Camera, NEAR_PLANE};
use crate::mask::Mask;
use crate::raster::{Rasterizer, ceil, floor};

/// Edges of the truncated pyramid: near quad, far quad, the four corner rays.
const FRUSTUM_EDGES: [[usize; 2]; 12] = [
    [0, 1],
    [1, 2],
    [2, 3],
    [3, 0],
    [4, 5],
    [5, 6],
    [6, 7],
    [7, 4],
    [0, 4],
    [1, 5],
    [2, 6],
    [3, 7],
];

/// Scratch for [`region_hits`].
#[derive(Clone, Debug)]
pub struct RegionScratch {
    raster: Rasterizer,
    pts: Vec<[f64; 2]>,
    coarse: Vec<[f64; 2]>,
}

impl RegionScratch {
    /// Scratch for target images up to `width` x `height`.
    pub fn new(width: u32, height: u32) -> Self {
        RegionScratch {
            raster: Rasterizer::new(width, height),
            pts: Vec::with_capacity(32),
            coarse: Vec::with_capacity(32),
        }
    }
}

/// The pixel whose epipolar region is wanted: camera, pixel, depth range.
#[derive(Clone, Copy, Debug)]
pub struct RegionSource<'a> {
    /// The camera the pixel belongs to.
    pub camera: &'a Camera,
    /// Column.
    pub x: u32,
    /// Row.
    pub y: u32,
    /// The pixel's depth range in the workspace box.
    pub depth: (f64, f64),
}

/// The 8 world points of the region of pixel `(x, y)` of `cam_i` with depth range `z`.
pub fn frustum_points(cam_i: &Camera, x: u32, y: u32, z: (f64, f64)) -> [Point3<f64>; 8] {
    let (u, v) = (x as f64, y as f64);
    let corners = [
        (u - 0.5, v - 0.5),
        (u + 0.5, v - 0.5),
        (u + 0.5, v + 0.5),
        (u - 0.5, v + 0.5),
    ];
    let c = cam_i.center();
    std::array::from_fn(|k| {
        let (cu, cv) = corners[k % 4];
        let depth = if k < 4 { z.0 } else { z.1 };
        c + cam_i.pixel_ray(cu, cv) * depth
    })
}

/// Whether the projection into `cam_j` of the centre ray of pixel `(x, y)`, between depths
/// `z`, passes through a set pixel of `objects_j`. Every point of that segment lies in the
/// region, so `true` is a hit; `false` decides nothing. Samples at most half a pixel apart.
fn centre_ray_hits(
    source: &RegionSource<'_>,
    cam_j: &Camera,
    objects_j: &Mask,
    bbox: crate::mask::PixelRect,
    hint: &mut Option<f64>,
) -> bool {
    let RegionSource {
        camera: cam_i,
        x,
        y,
        depth: z,
    } = *source;
    let ray = cam_i.pixel_ray(x as f64, y as f64);
    let c = cam_i.center();
    let ofw = cam_j.optical_from_world();
    let k = cam_j.intrinsics();
    // The depth of the last hit (a neighbouring pixel's, usually): one projection decides.
    if let Some(zh) = *hint
        && zh >= z.0
        && zh <= z.1
    {
        let p = ofw * (c + ray * zh);
        if p.z >= NEAR_PLANE {
            let (u, v) = (
                (k.fx * p.x / p.z + k.cx).round(),
                (k.fy * p.y / p.z + k.cy).round(),
            );
            if u >= 0.0 && v >= 0.0 && objects_j.get(u as u32, v as u32) {
                return true;
            }
        }
    }
    let (a, b) = (ofw * (c + ray * z.0), ofw * (c + ray * z.1));
    if a.z < NEAR_PLANE || b.z < NEAR_PLANE {
        return false;
    }
    let (pa, pb) = (
        [k.fx * a.x / a.z + k.cx, k.fy * a.y / a.z + k.cy],
        [k.fx * b.x / b.z + k.cx, k.fy * b.y / b.z + k.cy],
    );
    // Clip the 2-D segment to the bounding box (Liang–Barsky).
    let (x0, y0, x1, y1) = (
        bbox.x0 as f64 - 0.5,
        bbox.y0 as f64 - 0.5,
        bbox.x1 as f64 + 0.5,
        bbox.y1 as f64 + 0.5,
    );
    let d = [pb[0] - pa[0], pb[1] - pa[1]];
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d[0], pa[0] - x0),
        (d[0], x1 - pa[0]),
        (-d[1], pa[1] - y0),
        (d[1], y1 - pa[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    // Row by row: the segment's x-extent inside each row band names pixels it passes through.
    let (qa, qb) = (
        [pa[0] + t0 * d[0], pa[1] + t0 * d[1]],
        [pa[0] + t1 * d[0], pa[1] + t1 * d[1]],
    );
    let (top, bottom) = if qa[1] <= qb[1] { (qa, qb) } else { (qb, qa) };
    let dv = bottom[1] - top[1];
    let r0 = (top[1] - 0.5).ceil().max(0.0);
    let r1 = (bottom[1] + 0.5)
        .floor()
        .min(objects_j.height() as f64 - 1.0);
    let mut r = r0;
    while r <= r1 {
        let (xa, xb) = if dv <= 1e-12 {
            (top[0].min(bottom[0]), top[0].max(bottom[0]))
        } else {
            let ta = (((r - 0.5).max(top[1]) - top[1]) / dv).clamp(0.0, 1.0);
            let tb = (((r + 0.5).min(bottom[1]) - top[1]) / dv).clamp(0.0, 1.0);
            let (u, w) = (
                top[0] + ta * (bottom[0] - top[0]),
                top[0] + tb * (bottom[0] - top[0]),
            );
            (u.min(w), u.max(w))
        };
        let (u0, u1) = (ceil(xa - 0.5).max(0.0), floor(xb + 0.5));
        if u1 >= u0 && objects_j.any_in_span(r as u32, u0 as u32, u1 as u32) {
            // Remember the depth of this hit: 2-D parameter t along pa→pb maps to the 3-D
            // parameter λ = t·w_a / (w_b − t·(w_b − w_a)) along the ray segment.
            let t = if dv <= 1e-12 {
                t0
            } else {
                t0 + (t1 - t0) * ((r - top[1]) / dv).clamp(0.0, 1.0)
            };
            let t = if qa[1] <= qb[1] { t } else { t1 - (t - t0) };
            let lambda = t * a.z / (b.z - t * (b.z - a.z));
            *hint = Some(z.0 + lambda.clamp(0.0, 1.0) * (z.1 - z.0));
            return true;
        }
        r += 1.0;
    }
    false
}

/// Whether the region of pixel `(x, y)` of `cam_i` (depth range `z`) touches a set pixel of
/// `objects_j` (a mask of `cam_j` with an up-to-date bounding box), with pixel half-size
/// `half` = ½ + epipolar tolerance.
pub fn region_hits(
    source: &RegionSource<'_>,
    cam_j: &Camera,
    objects_j: &Mask,
    half: f64,
    scratch: &mut RegionScratch,
) -> bool {
    region_hits_with(source, cam_j, objects_j, None, half, scratch, &mut None)
}

/// Block size of the coarse object masks used by [`region_hits_with`].
pub const COARSE: u32 = 8;

/// The coarse version of an object mask: a pixel per [`COARSE`]² block, set when any pixel
/// of the block is.
pub fn coarse_mask(m: &Mask) -> Mask {
    let mut c = Mask::new(m.width().div_ceil(COARSE), m.height().div_ceil(COARSE));
    for (x, y) in m.iter_ones() {
        c.set(x / COARSE, y / COARSE, true);
    }
    c.update_bbox();
    c
}

/// [`region_hits`] with a depth `hint` (where the last hit along a neighbouring ray was:
/// tried first, updated on a hit) and an optional coarse mask of `objects_j` ([`coarse_mask`]) that rules
/// out most misses cheaply. The coarse test is a necessary condition (a block is touched
/// whenever one of its pixels is), so the answer is the same as without it.
pub fn region_hits_with(
    source: &RegionSource<'_>,
    cam_j: &Camera,
    objects_j: &Mask,
    coarse_j: Option<&Mask>,
    half: f64,
    scratch: &mut RegionScratch,
    hint: &mut Option<f64>,
) -> bool {
    let RegionSource {
        camera: cam_i,
        x,
        y,
        depth: z,
    } = *source;
    let Some(bbox) = objects_j.bbox() else {
        return false;
    };
    // Sufficient test first: walk the projection of p's centre ray (inside the region) through
    // the object pixels' bounding box; the pixel containing any point of it is touched.
    if centre_ray_hits(source, cam_j, objects_j, bbox, hint) {
        return true;
    }
    let world = frustum_points(cam_i, x, y, z);
    let ofw = cam_j.optical_from_world();
    let opt: [Point3<f64>; 8] = std::array::from_fn(|k| ofw * world[k]);
    let k = cam_j.intrinsics();
    let project = |p: &Point3<f64>| [k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy];
    scratch.pts.clear();
    let all_front = opt.iter().all(|p| p.z >= NEAR_PLANE);
    if all_front {
        scratch.pts.extend(opt.iter().map(project));
    } else {
        // Truncate the pyramid at j's near plane: kept vertices plus edge crossings.
        for p in opt.iter().filter(|p| p.z >= NEAR_PLANE) {
            scratch.pts.push(project(p));
        }
        for [a, b] in FRUSTUM_EDGES {
            let (pa, pb) = (opt[a], opt[b]);
            if (pa.z >= NEAR_PLANE) != (pb.z >= NEAR_PLANE) {
                let t = (NEAR_PLANE - pa.z) / (pb.z - pa.z);
                let m = pa + (pb - pa) * t;
                scratch
                    .pts
                    .push(project(&Point3::new(m.x, m.y, NEAR_PLANE)));
            }
        }
        if scratch.pts.is_empty() {
            return false;
        }
    }
    if let Some(coarse) = coarse_j {
        let Some(cb) = coarse.bbox() else {
            return false;
        };
        let s = 1.0 / COARSE as f64;
        scratch.coarse.clear();
        scratch.coarse.extend(
            scratch
                .pts
                .iter()
                .map(|p| [(p[0] + 0.5) * s - 0.5, (p[1] + 0.5) * s - 0.5]),
        );
        let n = scratch.coarse.len();
        let half_c = 0.5 + (half - 0.5) * s;
        let hit = |yy: u32, x0: u32, x1: u32| {
            x1 >= cb.x0 && x0 <= cb.x1 && coarse.any_in_span(yy, x0, x1)
        };
        let size = (coarse.width(), coarse.height());
        let res = if all_front {
            scratch.raster.raster(
                size,
                &scratch.coarse,
                FRUSTUM_EDGES.iter().copied(),
                half_c,
                (cb.y0, cb.y1),
                hit,
            )
        } else {
            let pairs = (0..n).flat_map(move |a| (a..n).map(move |b| [a, b]));
            scratch
                .raster
                .raster(size, &scratch.coarse, pairs, half_c, (cb.y0, cb.y1), hit)
        };
        if res.is_ok() {
            return false;
        }
    }
    let n = scratch.pts.len();
    let rows = (bbox.y0, bbox.y1);
    let hit = |yy: u32, x0: u32, x1: u32| {
        x1 >= bbox.x0 && x0 <= bbox.x1 && objects_j.any_in_span(yy, x0, x1)
    };
    let res = if all_front {
        scratch.raster.raster(
            (cam_j.width(), cam_j.height()),
            &scratch.pts,
            FRUSTUM_EDGES.iter().copied(),
            half,
            rows,
            hit,
        )
    } else {
        let pairs = (0..n).flat_map(move |a| (a..n).map(move |b| [a, b]));
        scratch.raster.raster(
            (cam_j.width(), cam_j.height()),
            &scratch.pts,
            pairs,
            half,
            rows,
            hit,
        )
    };
    res.is_err()
}
