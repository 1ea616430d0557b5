//! Building the θ-hull of one frame set: refine the voxel pyramid where undecided.
//!
//! A node (an axis-aligned box) is tested in every camera by its *footprint*: the pixel
//! rectangle containing the images of its eight corners, grown by the tolerance. The
//! rectangle contains the image of every point of the node (a box is the convex hull of its
//! corners and the pinhole projection maps segments in front of the camera to segments), so:
//!
//! - if the footprint holds no pixel of `A = O ∪ R ∪ U` in some camera, stays inside the image,
//!   does not reach the near plane, and static geometry can hide none of the node's points
//!   there, no point of the node is in H (that camera vouches that it is empty);
//! - if fewer than C − θ footprints hold an obstacle pixel (O), no point is in H either.
//!
//! Such nodes are dropped; every other node is split until it is a leaf, which is kept. A node
//! whose footprint lies wholly in A in every camera and wholly in O in at least C − θ cameras
//! is kept whole without splitting (every point of it is in H). Keeping more than H is always
//! safe; a node is dropped only by one of the two proofs above. A footprint that crosses the
//! near plane counts as touching both O and A; one wholly behind it touches A only; one that
//! leaves the image touches A. A camera whose obstacle pixels fill its image (an untrusted
//! camera) counts as seeing an obstacle at every point, in the image or not.

use std::sync::Arc;

use nalgebra::{Matrix3, Point3, Vector3};
use rayon::prelude::*;

use super::area::AreaTable;
use super::grid::{Node, VoxelGrid};
use crate::camera::{Camera, NEAR_PLANE};
use crate::occlusion::HiddenDepth;

/// One camera's inputs to the build (kept by the hull for refining its queries).
#[derive(Clone)]
pub(crate) struct CameraSets {
    /// Obstacle pixels O.
    obstacle: AreaTable,
    /// Pixels it cannot vouch are empty: O ∪ R ∪ U.
    masked: AreaTable,
    /// O fills the image: an obstacle is seen at every point, inside the image or not.
    everywhere: bool,
    /// Static occlusion bound, if static geometry can hide points from this camera.
    hidden: Option<Arc<HiddenDepth>>,
    /// How far what the camera saw may be from where it is at the scene's instant.
    lag: Lag,
    /// Optical-from-world rotation and translation.
    rot: Matrix3<f64>,
    trans: Vector3<f64>,
    /// fx, fy, cx, cy.
    k: [f64; 4],
    /// Image size.
    size: (f64, f64),
}

/// How far a point may have moved between a camera's capture and the scene's instant: `m`
/// metres in 3-D, at most `px` pixels in the camera's image. Footprints grow by `px` and the
/// static-occlusion test reaches `m` farther, so a node containing a point's position at the
/// scene's instant touches whatever its position at the capture touched.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Lag {
    pub(crate) px: f64,
    pub(crate) m: f64,
}

impl PartialEq for CameraSets {
    fn eq(&self, o: &Self) -> bool {
        let hidden = match (&self.hidden, &o.hidden) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        };
        hidden
            && self.obstacle == o.obstacle
            && self.masked == o.masked
            && self.everywhere == o.everywhere
            && self.lag == o.lag
            && self.rot == o.rot
            && self.trans == o.trans
            && self.k == o.k
            && self.size == o.size
    }
}

impl CameraSets {
    pub(crate) fn new(
        camera: &Camera,
        obstacle: AreaTable,
        masked: AreaTable,
        everywhere: bool,
        hidden: Option<Arc<HiddenDepth>>,
        lag: Lag,
    ) -> Self {
        let iso = camera.optical_from_world();
        let i = camera.intrinsics();
        CameraSets {
            obstacle,
            masked,
            everywhere,
            hidden,
            lag,
            rot: *iso.rotation.to_rotation_matrix().matrix(),
            trans: iso.translation.vector,
            k: [i.fx, i.fy, i.cx, i.cy],
            size: (f64::from(camera.width()), f64::from(camera.height())),
        }
    }
}

/// What a node's footprint meets in one camera.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Touch {
    /// Some point may project onto an obstacle pixel.
    obstacle: bool,
    /// Some point may project onto A (or be unseen).
    masked: bool,
    /// Every point projects onto an obstacle pixel.
    all_obstacle: bool,
    /// Every point projects onto A or outside the image.
    all_masked: bool,
}

/// Counters of one build.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BuildStats {
    /// Nodes tested.
    pub nodes: usize,
    /// Nodes kept whole above leaf level.
    pub whole: usize,
}

/// `floor(x)` of a finite `x` (saturating far outside the `i64` range, which every caller
/// clamps to the image anyway); without SSE4.1 `f64::floor` is a library call.
#[inline]
fn floor(x: f64) -> f64 {
    let i = x as i64;
    let f = i as f64;
    if f > x { f - 1.0 } else { f }
}

/// The pixel range `floor(a + ½) ..= floor(b + ½)` (pixel x covers `[x − ½, x + ½)`).
#[inline]
fn pixels(a: f64, b: f64) -> (f64, f64) {
    (floor(a + 0.5), floor(b + 0.5))
}

fn touch(cam: &CameraSets, lo: &Point3<f64>, hi: &Point3<f64>, tol: f64) -> Touch {
    if cam.everywhere {
        return Touch {
            obstacle: true,
            masked: true,
            all_obstacle: true,
            all_masked: true,
        };
    }
    let rot = &cam.rot;
    let centre = nalgebra::center(lo, hi);
    let h = (hi - lo) * 0.5;
    let o = rot * centre.coords + cam.trans;
    let (ex, ey, ez) = (
        rot.column(0) * h.x,
        rot.column(1) * h.y,
        rot.column(2) * h.z,
    );
    let [fx, fy, kcx, kcy] = cam.k;
    let (mut u0, mut v0, mut u1, mut v1) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    let mut behind = 0;
    let mut far2: f64 = 0.0;
    // The corners first, then their images: the eight divisions are independent.
    let corners: [Vector3<f64>; 8] = std::array::from_fn(|s| {
        let sg = |b: usize| if s >> b & 1 == 1 { 1.0 } else { -1.0 };
        o + ex * sg(0) + ey * sg(1) + ez * sg(2)
    });
    for p in &corners {
        // Comparisons that a NaN fails take the NaN (caught below), unlike `f64::max`.
        let d2 = p.norm_squared();
        if d2.is_nan() || d2 > far2 {
            far2 = d2;
        }
        // A hair in front of the near plane counts as behind it (`Camera::project` rounds);
        // NaN fails the comparison and counts as behind too.
        if p.z.is_nan() || p.z < NEAR_PLANE * (1.0 + 1e-9) {
            behind += 1;
        }
    }
    if behind == 0 {
        for p in &corners {
            let inv = 1.0 / p.z;
            let (u, v) = (fx * p.x * inv + kcx, fy * p.y * inv + kcy);
            if u.is_nan() || u < u0 {
                u0 = u;
            }
            if u.is_nan() || u > u1 {
                u1 = u;
            }
            if v.is_nan() || v < v0 {
                v0 = v;
            }
            if v.is_nan() || v > v1 {
                v1 = v;
            }
        }
    }
    // A NaN or infinite image coordinate reaches one of these (NaN is taken, not dropped).
    let check = u0 + u1 + v0 + v1;
    if behind == 8 {
        // Wholly behind the near plane: unseen, no obstacle seen.
        return Touch {
            obstacle: false,
            masked: true,
            all_obstacle: false,
            all_masked: true,
        };
    }
    if behind > 0 || !check.is_finite() || !far2.is_finite() {
        // Across the near plane, or numbers without meaning: assume everything.
        return Touch {
            obstacle: true,
            masked: true,
            all_obstacle: false,
            all_masked: false,
        };
    }
    let (w, hgt) = cam.size;
    let tol = tol + cam.lag.px;
    let (x0, x1) = pixels(u0 - tol, u1 + tol);
    let (y0, y1) = pixels(v0 - tol, v1 + tol);
    let outside = x0 < 0.0 || y0 < 0.0 || x1 > w - 1.0 || y1 > hgt - 1.0;
    let (cx0, cx1) = (x0.max(0.0), x1.min(w - 1.0));
    let (cy0, cy1) = (y0.max(0.0), y1.min(hgt - 1.0));
    if cx0 > cx1 || cy0 > cy1 {
        // Wholly outside the image: unseen, no obstacle seen.
        return Touch {
            obstacle: false,
            masked: true,
            all_obstacle: false,
            all_masked: true,
        };
    }
    let (a, b, cc, d) = (cx0 as u32, cy0 as u32, cx1 as u32, cy1 as u32);
    let area = (cc - a + 1) * (d - b + 1);
    let n_o = cam.obstacle.count(a, b, cc, d);
    let n_a = cam.masked.count(a, b, cc, d);
    let mut masked = outside || n_a > 0;
    if let Some(hidden) = cam.hidden.as_deref().filter(|_| !masked) {
        // Points static geometry may hide count as unseen.
        let far = far2.sqrt() + cam.lag.m;
        masked = f64::from(hidden.min_in_rect(u0 - tol, v0 - tol, u1 + tol, v1 + tol)) <= far;
    }
    Touch {
        obstacle: n_o > 0,
        masked,
        all_obstacle: !outside && n_o == area,
        all_masked: n_a == area,
    }
}

/// The verdict on one node.
pub(crate) enum Decision {
    Drop,
    Keep,
    Split,
}

/// Per camera, what a node's footprint decided for its whole box, so that its children (whose
/// footprints lie inside it: a sub-box projects inside the box's projection, and rounding and
/// growth are monotone) need not test again.
const ALL_MASKED: u8 = 1;
const NO_OBSTACLE: u8 = 2;
const ALL_OBSTACLE: u8 = 4;

fn known(state: u8) -> Option<Touch> {
    if state & ALL_MASKED == 0 || state & (NO_OBSTACLE | ALL_OBSTACLE) == 0 {
        return None;
    }
    let o = state & ALL_OBSTACLE != 0;
    Some(Touch {
        obstacle: o,
        masked: true,
        all_obstacle: o,
        all_masked: true,
    })
}

fn state_of(t: &Touch) -> u8 {
    (if t.all_masked { ALL_MASKED } else { 0 })
        | (if t.obstacle { 0 } else { NO_OBSTACLE })
        | (if t.all_obstacle { ALL_OBSTACLE } else { 0 })
}

/// Tests the node `[lo, hi]` in every camera (inheriting the parent's per-camera `parent`
/// state, writing its own into `out`).
pub(crate) fn decide(
    cams: &[CameraSets],
    needed: usize,
    lo: &Point3<f64>,
    hi: &Point3<f64>,
    tol: f64,
    parent: &[u8],
    out: &mut [u8],
) -> Decision {
    decide_in(cams, needed, (lo, hi), tol, parent, out, None)
}

/// [`decide`], asking the cameras in `order` (all of them, a permutation; `None`: in turn)
/// and moving the camera at which a node is dropped to the front. The order changes no
/// decision: a node is dropped when some camera's footprint misses `O ∪ R ∪ U` or too few
/// touch `O`, kept when all hold everywhere, and otherwise split, whichever camera is asked
/// first; a dropped node's states are not used, the others' are all written.
fn decide_in(
    cams: &[CameraSets],
    needed: usize,
    (lo, hi): (&Point3<f64>, &Point3<f64>),
    tol: f64,
    parent: &[u8],
    out: &mut [u8],
    mut order: Option<&mut [u32]>,
) -> Decision {
    let c = cams.len();
    let (mut obstacle, mut all_obstacle, mut all_masked) = (0, 0, true);
    for k in 0..c {
        let n = order.as_ref().map_or(k, |o| o[k] as usize);
        let t = match known(parent[n]) {
            Some(t) => t,
            None => touch(&cams[n], lo, hi, tol),
        };
        out[n] = parent[n] | state_of(&t);
        obstacle += t.obstacle as usize;
        all_obstacle += t.all_obstacle as usize;
        all_masked &= t.all_masked;
        if !t.masked || obstacle + (c - k - 1) < needed {
            if let Some(o) = order.as_mut() {
                o[..=k].rotate_right(1);
            }
            return Decision::Drop;
        }
    }
    if all_masked && all_obstacle >= needed {
        Decision::Keep
    } else {
        Decision::Split
    }
}

/// The fixed inputs of one build.
struct Job<'a> {
    grid: &'a VoxelGrid,
    cams: &'a [CameraSets],
    needed: usize,
    tol: f64,
}

/// Depth-first refinement of `node` (per-camera state `parent`), collecting kept nodes;
/// `states` holds one camera row per level.
fn refine(
    job: &Job<'_>,
    node: Node,
    parent: &[u8],
    (states, mut order): (&mut [Vec<u8>], Option<&mut [u32]>),
    kept: &mut Vec<(Node, bool)>,
    stats: &mut BuildStats,
) {
    let (lo, hi) = job.grid.node_box(node);
    stats.nodes += 1;
    let level = node.level as usize;
    let mut mine = std::mem::take(&mut states[level]);
    let d = decide_in(
        job.cams,
        job.needed,
        (&lo, &hi),
        job.tol,
        parent,
        &mut mine,
        order.as_deref_mut(),
    );
    match d {
        Decision::Drop => {}
        Decision::Keep => {
            stats.whole += (node.level > 0) as usize;
            kept.push((node, false));
        }
        Decision::Split if node.level == 0 => kept.push((node, true)),
        Decision::Split => {
            for ch in job.grid.children(node) {
                refine(job, ch, &mine, (states, order.as_deref_mut()), kept, stats);
            }
        }
    }
    states[level] = mine;
}

/// Fills `grid` with the θ-hull of `cams` (`needed` = C − θ) at pixel tolerance `tol`. Leaves
/// kept undecided (some of their points may be outside H) are marked partial, for
/// [`super::refine::Refiner`].
/// `reorder`: below the first levels, ask the camera that dropped the last node first (no
/// decision changes, see `decide_in`; `false` is the reference order).
pub(crate) fn build(
    grid: &mut VoxelGrid,
    cams: &[CameraSets],
    needed: usize,
    tol: f64,
    reorder: bool,
) -> BuildStats {
    // A millionth of a pixel more: the corners here and `Camera::project` round differently.
    let tol = tol + 1e-6;
    let c = cams.len();
    // Breadth first down a few levels, then the surviving nodes in parallel.
    let mut stats = BuildStats::default();
    let mut frontier = vec![(grid.top(), vec![0u8; c])];
    let mut kept = Vec::new();
    while frontier.len() < 64 && frontier.iter().any(|(n, _)| n.level > 0) {
        let mut next = Vec::new();
        for (n, parent) in &frontier {
            let (lo, hi) = grid.node_box(*n);
            stats.nodes += 1;
            let mut mine = vec![0u8; c];
            match decide(cams, needed, &lo, &hi, tol, parent, &mut mine) {
                Decision::Drop => {}
                Decision::Keep => kept.push((*n, false)),
                Decision::Split if n.level == 0 => kept.push((*n, true)),
                Decision::Split => {
                    next.extend(grid.children(*n).map(|ch| (ch, mine.clone())));
                }
            }
        }
        frontier = next;
    }
    let job = Job {
        grid,
        cams,
        needed,
        tol,
    };
    let levels = grid.top().level as usize + 1;
    let parts: Vec<(Vec<(Node, bool)>, BuildStats)> = frontier
        .par_iter()
        .map(|(n, parent)| {
            let mut k = Vec::new();
            let mut s = BuildStats::default();
            let mut states = vec![vec![0u8; c]; levels];
            // Neighbouring nodes tend to be dropped by the same camera: it is asked first.
            let mut order: Vec<u32> = (0..c as u32).collect();
            let order = reorder.then_some(&mut order[..]);
            refine(&job, *n, parent, (&mut states, order), &mut k, &mut s);
            (k, s)
        })
        .collect();
    for (n, partial) in kept {
        grid.fill(n, partial);
    }
    for (k, s) in parts {
        stats.nodes += s.nodes;
        stats.whole += s.whole;
        for (n, partial) in k {
            grid.fill(n, partial);
        }
    }
    grid.finish();
    stats
}
