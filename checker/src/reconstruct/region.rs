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
use crate::raster::Rasterizer;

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
}

impl RegionScratch {
    /// Scratch for target images up to `width` x `height`.
    pub fn new(width: u32, height: u32) -> Self {
        RegionScratch {
            raster: Rasterizer::new(width, height),
            pts: Vec::with_capacity(32),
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
    let RegionSource {
        camera: cam_i,
        x,
        y,
        depth: z,
    } = *source;
    let Some(bbox) = objects_j.bbox() else {
        return false;
    };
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
