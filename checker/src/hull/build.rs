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
use crate::occlusion::HiddenBlocks;

/// One camera's inputs to the build (kept by the hull for refining its queries).
#[derive(Clone)]
pub(crate) struct CameraSets {
    /// Counts of the obstacle pixels O and of the pixels it cannot vouch are empty,
    /// A = O ∪ R ∪ U.
    areas: AreaTable,
    /// O fills the image: an obstacle is seen at every point, inside the image or not.
    everywhere: bool,
    /// Static occlusion bound, if static geometry can hide points from this camera.
    hidden: Option<Arc<HiddenBlocks>>,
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
            && self.areas == o.areas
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
        areas: AreaTable,
        everywhere: bool,
        hidden: Option<Arc<HiddenBlocks>>,
        lag: Lag,
    ) -> Self {
        let iso = camera.optical_from_world();
        let i = camera.intrinsics();
        CameraSets {
            areas,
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

/// `if b < a { b } else { a }` (`minsd`'s rule: a NaN `b` is skipped, a NaN `a` kept).
#[inline]
fn lesser(a: f64, b: f64) -> f64 {
    if b < a { b } else { a }
}

/// `if b > a { b } else { a }`.
#[inline]
fn greater(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

/// `f` folded over `w` by a halving tree (four pairs, two, one): with [`lesser`] the least
/// value, with [`greater`] the greatest, when no value is NaN (a NaN may or may not come
/// through: callers decide NaN apart).
#[inline]
fn reduce(w: &[f64; 8], f: fn(f64, f64) -> f64) -> f64 {
    let four: [f64; 4] = std::array::from_fn(|i| f(w[i], w[i + 4]));
    let two: [f64; 2] = std::array::from_fn(|i| f(four[i], four[i + 2]));
    f(two[0], two[1])
}

/// The eight corners of a box in a camera's optical frame, coordinate by coordinate (so that
/// the eight corners' arithmetic runs side by side).
struct Corners {
    x: [f64; 8],
    y: [f64; 8],
    z: [f64; 8],
}

impl Corners {
    /// Corner `s` = `o + ±e[0] ± e[1] ± e[2]` with `+` on axis `a` where bit `a` of
    /// `s` is set, summed in that order
    /// (the two sums of the first axis, the four of the second, the eight of the third).
    #[inline]
    fn new(o: &Vector3<f64>, e: [&Vector3<f64>; 3]) -> Self {
        let coord = |i: usize| {
            let (e0, e1, e2) = (e[0][i], e[1][i], e[2][i]);
            let a = [o[i] - e0, o[i] + e0];
            let b = [a[0] - e1, a[1] - e1, a[0] + e1, a[1] + e1];
            std::array::from_fn(|s| if s < 4 { b[s] - e2 } else { b[s - 4] + e2 })
        };
        Corners {
            x: coord(0),
            y: coord(1),
            z: coord(2),
        }
    }

    /// `[u0, v0, u1, v1]`, the bounds of the corners' images under intrinsics `[fx, fy, cx,
    /// cy]` (every corner in front of the camera). A NaN image coordinate makes every bound
    /// NaN, an infinite one reaches a bound: the caller checks the four are finite.
    #[inline]
    fn image(&self, [fx, fy, kcx, kcy]: [f64; 4]) -> [f64; 4] {
        let inv: [f64; 8] = std::array::from_fn(|s| 1.0 / self.z[s]);
        let u: [f64; 8] = std::array::from_fn(|s| fx * self.x[s] * inv[s] + kcx);
        let v: [f64; 8] = std::array::from_fn(|s| fy * self.y[s] * inv[s] + kcy);
        let nan = u.iter().chain(&v).fold(false, |n, &x| n | x.is_nan());
        if nan {
            return [f64::NAN; 4];
        }
        [
            reduce(&u, lesser),
            reduce(&v, lesser),
            reduce(&u, greater),
            reduce(&v, greater),
        ]
    }

    /// The largest distance from the camera centre to a corner (infinite when it overflows
    /// or is NaN).
    #[inline]
    fn farthest(&self) -> f64 {
        let mut far2: f64 = 0.0;
        for s in 0..8 {
            let d2 = self.x[s] * self.x[s] + self.y[s] * self.y[s] + self.z[s] * self.z[s];
            if d2.is_nan() {
                return f64::INFINITY;
            }
            far2 = greater(far2, d2);
        }
        far2.sqrt()
    }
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
    let c = Corners::new(&o, [&ex, &ey, &ez]);
    // A hair in front of the near plane counts as behind it (`Camera::project` rounds). A
    // NaN depth is not behind: it leaves `behind` below 8 and is caught as not in front.
    let near = NEAR_PLANE * (1.0 + 1e-9);
    let behind = c.z.iter().filter(|&&z| z < near).count();
    let in_front = c.z.iter().filter(|&&z| z >= near).count();
    if behind == 8 {
        // Wholly behind the near plane: unseen, no obstacle seen.
        return Touch {
            obstacle: false,
            masked: true,
            all_obstacle: false,
            all_masked: true,
        };
    }
    let image = (in_front == 8).then(|| c.image(cam.k));
    // Finite bounds are the exact least and greatest corner images (the footprint holds the
    // node's image whatever its distance from the camera).
    let Some([u0, v0, u1, v1]) = image.filter(|b| b.iter().all(|x| x.is_finite())) else {
        // Across the near plane, a NaN depth, or numbers without meaning: assume everything.
        return Touch {
            obstacle: true,
            masked: true,
            all_obstacle: false,
            all_masked: false,
        };
    };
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
    let n = cam.areas.count(a, b, cc, d);
    let (n_a, n_o) = (n.masked, n.obstacle);
    let mut masked = outside || n_a > 0;
    if let Some(hidden) = cam.hidden.as_deref().filter(|_| !masked) {
        // Points static geometry may hide count as unseen. The farthest corner bounds the
        // node's distance; one too far for a number (or NaN) is unseen.
        let far = c.farthest() + cam.lag.m;
        masked = !far.is_finite()
            || f64::from(hidden.min_in_rect(u0 - tol, v0 - tol, u1 + tol, v1 + tol)) <= far;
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

#[cfg(test)]
#[path = "build_tests.rs"]
mod tests;
