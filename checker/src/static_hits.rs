//! Static occlusion in the predicate: a camera counts as hit where the robot at the queried
//! configuration may touch a point that known static geometry hides from it.
//!
//! Static occlusion relates two models, the robot's and the static objects', through the
//! camera centre alone; unlike the robot images it involves no observed pixel, so the robot
//! margin (slack between the model's image and what the camera shows) is not added. The models
//! must cover the real objects, as for the planner's known-geometry checks.
//!
//! An obstacle point `x` hidden from camera j by a table shows the table's colour there: no
//! obstacle pixel, no pseudo-obstacle pixel. For camera j it is as unseen as a point outside
//! the image, and the predicate treats it the same way: a generated robot image that may
//! contain such a point is a pseudo-obstacle ("unseen") hit in camera j. The robot at q may
//! contain a hidden point imaged in pixel p only if its piece covering p reaches as far from
//! the optical centre as the pixel's [`HiddenDepth`] bound; a piece reaches no farther than its
//! bounding sphere's far side (plus the 3-D slack of a motion interval). So the test is, piece
//! by piece over the piece's own image: some pixel with bound ≤ the piece's far distance.

use std::sync::{Arc, OnceLock};

use nalgebra::Isometry3;
use rayon::prelude::*;

use crate::Result;
use crate::camera::{Camera, Intrinsics};
use crate::checker::{Checker, QueryScratch};
use crate::geometry::PlacedShape;
use crate::occlusion::{
    HiddenBlocks, HiddenDepth, OpticalPiece, StaticGeometry, far_in_window, reach_bound,
};
use crate::silhouette::{RobotGeometry, Roi, SilhouetteScratch, sphere_image_rect};

/// A camera that sees less than this fraction of the workspace box past the static objects
/// gets [`crate::Warning::HiddenByStatics`].
pub const STATIC_VIEW_WARNING: f64 = 0.5;

/// One camera's per-pixel static-occlusion bound, and whether the robot's fixed links (never
/// moved by a joint) have a point static geometry may hide from it (then every query of the
/// paper predicate is hit there).
#[derive(Clone, Debug)]
pub(crate) struct PixelOcclusion {
    pub(crate) depth: Option<Arc<HiddenDepth>>,
    pub(crate) fixed: bool,
}

impl Checker {
    /// One warning per camera whose view of the workspace box the static objects hide for the
    /// most part (it sees less than [`STATIC_VIEW_WARNING`] of the box's sample points, counted
    /// as [`crate::camera::WorkspaceView::fraction_seen`] is, past the static objects). A point
    /// counts as hidden when static geometry hides it ([`StaticGeometry::hides`]) and it is
    /// not inside it. The camera's bound for the block of each point's pixel counts first (a
    /// lookup per point, never fewer hidden than the ray test); only a camera that count
    /// would warn about is counted again by the ray test, for the points the bound does not
    /// clear.
    pub fn static_view_warnings(&self) -> Vec<crate::Warning> {
        if self.statics.is_empty() {
            return Vec::new();
        }
        self.cameras()
            .iter()
            .zip(&self.hidden_blocks)
            .enumerate()
            .filter_map(|(k, (c, hidden))| {
                let r = self.rig.rectifier(k);
                let eye = c.center();
                let seen = |exact: bool| {
                    let accept = |p: &nalgebra::Point3<f64>, (u, v): (u32, u32)| {
                        r.valid().get(u, v)
                            && hidden.as_deref().is_none_or(|h| {
                                (p - eye).norm() < f64::from(h.at_pixel(u, v))
                                    || exact
                                        && (!self.statics.hides(&eye, p)
                                            || self.statics.is_solid(p))
                            })
                    };
                    c.workspace_view_where(self.workspace(), &accept)
                        .fraction_seen
                };
                if seen(false) >= STATIC_VIEW_WARNING {
                    return None;
                }
                let fraction = seen(true);
                (fraction < STATIC_VIEW_WARNING).then(|| crate::Warning::HiddenByStatics {
                    camera: c.name().into(),
                    fraction,
                })
            })
            .collect()
    }

    /// This checker with `shapes` (world poses) as the cell's known static geometry: points
    /// they hide from a camera count, for that camera, as points it cannot vouch for. A
    /// checker of a cell with static objects must be given them: without them an obstacle
    /// behind a table is reported free.
    ///
    /// The bound per block of pixels (the θ-hull's) is built here; the bound per pixel (the
    /// paper predicate's) too when that is the method, else on first use.
    pub fn with_static_geometry(mut self, shapes: &[PlacedShape]) -> Result<Self> {
        let statics = StaticGeometry::new(shapes)?;
        self.hidden_blocks = self
            .cameras()
            .par_iter()
            .map(|c| statics.hidden_blocks(c))
            .collect();
        self.statics = statics;
        self.pixel_occlusion = (0..self.cameras().len()).map(|_| OnceLock::new()).collect();
        if self.config.method == crate::Method::Paper {
            (0..self.cameras().len()).into_par_iter().for_each(|k| {
                self.pixel_occlusion(k);
            });
        }
        Ok(self)
    }

    /// Camera `k`'s per-pixel bound and fixed-link verdict, built on first use (serially: a
    /// parallel build inside the lock could wait on work that waits on the lock).
    pub(crate) fn pixel_occlusion(&self, k: usize) -> &PixelOcclusion {
        self.pixel_occlusion[k].get_or_init(|| {
            let camera = &self.cameras()[k];
            let depth = self.statics.hidden_depth(camera);
            // The fixed links are where they are in every configuration: decided once.
            let fixed = depth.as_deref().is_some_and(|hidden| {
                let mut poses = Vec::new();
                self.robot
                    .link_poses(&self.robot.zero_within_limits(), &mut poses);
                let mut scratch = self.scratch();
                statically_hidden(
                    &self.geometry,
                    camera,
                    &poses,
                    0.5,
                    0.0,
                    hidden,
                    &|pi| !self.piece_moves[pi],
                    &mut scratch.silhouette,
                    &mut scratch.far,
                    &mut scratch.optical,
                )
            });
            PixelOcclusion { depth, fixed }
        })
    }

    /// Whether static geometry may hide from camera `k` a point of the robot at
    /// `scratch.poses` (images of half-size `half`, reaching `slack` metres farther). It is a
    /// 3-D relation between the robot model and the static models, so the robot margin (image
    /// slack between the model and what the camera shows) is taken off `half`; the growth of a
    /// motion interval stays.
    pub(crate) fn static_hit(
        &self,
        k: usize,
        half: f64,
        slack: f64,
        scratch: &mut QueryScratch,
    ) -> bool {
        let occlusion = self.pixel_occlusion(k);
        let Some(hidden) = occlusion.depth.as_deref() else {
            return false;
        };
        occlusion.fixed
            || crate::static_hits::statically_hidden(
                &self.geometry,
                &self.cameras()[k],
                &scratch.poses,
                half - self.config.robot_margin_px as f64,
                slack,
                hidden,
                &|pi| self.piece_moves[pi],
                &mut scratch.silhouette,
                &mut scratch.far,
                &mut scratch.optical,
            )
    }

    /// The cell's known static geometry.
    pub fn static_geometry(&self) -> &StaticGeometry {
        &self.statics
    }

    /// The static-occlusion bound per pixel of camera `cam` (`None`: static geometry hides
    /// nothing there); built on first use.
    pub fn hidden_depth(&self, cam: usize) -> Option<&HiddenDepth> {
        self.pixel_occlusion(cam).depth.as_deref()
    }

    /// The static-occlusion bound per block of pixels of camera `cam` (`None`: static
    /// geometry hides nothing there).
    pub fn hidden_blocks(&self, cam: usize) -> Option<&HiddenBlocks> {
        self.hidden_blocks[cam].as_deref()
    }
}

impl RobotGeometry {
    /// Scratch for one piece in a camera's optical frame (the largest piece fits).
    pub(crate) fn optical_scratch(&self) -> OpticalPiece {
        let v = self
            .pieces()
            .iter()
            .map(|p| p.piece.vertices.len())
            .max()
            .unwrap_or(0);
        let f = self
            .pieces()
            .iter()
            .map(|p| p.piece.faces.len())
            .max()
            .unwrap_or(0);
        OpticalPiece::with_capacity(v, f)
    }
}

/// Whether `geometry` at `poses`, rasterized in `camera` with pixel half-size `half`, has a
/// piece reaching (with `slack` metres more) at least as far as `hidden`'s bound in some pixel
/// of its image (pieces `only` accepts): the farthest point of the piece among those imaged within `half` of the
/// pixel's centre (½ for one configuration; more for the midpoint of a motion interval, whose
/// images move by up to that much). `far` is scratch of one slot per piece, `optical` scratch
/// for one piece.
#[allow(clippy::too_many_arguments)]
pub(crate) fn statically_hidden(
    geometry: &RobotGeometry,
    camera: &Camera,
    poses: &[Isometry3<f64>],
    half: f64,
    slack: f64,
    hidden: &HiddenDepth,
    only: &dyn Fn(usize) -> bool,
    scratch: &mut SilhouetteScratch,
    far: &mut [f32],
    optical: &mut OpticalPiece,
) -> bool {
    let Some(rect) = hidden.bbox() else {
        return false;
    };
    let centre = camera.center();
    let pieces = geometry.pieces();
    let up = |d: f64| reach_bound(d, slack);
    // First the bounding sphere's far side, then the farthest vertex, then (per span and per
    // pixel, below) the farthest point imaged near the pixels that need it.
    let mut any = false;
    let k = camera.intrinsics();
    for (pi, lp) in pieces.iter().enumerate() {
        if !only(pi) {
            far[pi] = f32::NEG_INFINITY;
            continue;
        }
        let (c, r) = lp.piece.bounding_sphere;
        let pose = &poses[lp.link];
        let sphere_far = up((pose * c - centre).norm() + r);
        far[pi] = if sphere_far < hidden.min()
            || sphere_far
                < near_bound(
                    &(camera.optical_from_world() * pose * c),
                    r,
                    half,
                    k,
                    hidden,
                ) {
            f32::NEG_INFINITY
        } else {
            let d = lp
                .piece
                .vertices
                .iter()
                .map(|v| (pose * v - centre).norm_squared())
                .fold(0.0, f64::max)
                .sqrt();
            up(d)
        };
        any |= far[pi] >= hidden.min();
    }
    if !any {
        return false;
    }
    let roi = Roi {
        rect,
        blocks: Some(hidden.blocks()),
    };
    let mut loaded = usize::MAX;
    let mut found = false;
    let keep = |pi: usize| far[pi] >= hidden.min();
    let far = &*far;
    let block_hit =
        |pi: usize, by: u32, bx0: u32, bx1: u32| hidden.any_block_within(by, bx0, bx1, far[pi]);
    let emit = |pi: usize, y: u32, a: u32, b: u32| {
        if !hidden.any_within(y, a, b, far[pi]) {
            return false;
        }

        if loaded != pi {
            let lp = &pieces[pi];
            optical.load(&lp.piece, &(camera.optical_from_world() * poses[lp.link]));
            loaded = pi;
        }
        let (v0, v1) = (y as f64 - half, y as f64 + half);
        let window = |x0: u32, x1: u32| {
            let w = [x0 as f64 - half, x1 as f64 + half, v0, v1];
            up(far_in_window(optical, &pieces[pi].piece.edges, k, w))
        };
        found = bisect(a, b, &|x0, x1| hidden.any_within(y, x0, x1, window(x0, x1)));
        found
    };
    geometry.two_level_spans_by_piece(
        camera,
        poses,
        half,
        Some(roi),
        None,
        &keep,
        scratch,
        block_hit,
        emit,
    );
    found
}

/// Whether some single column `x` of `a..=b` passes `test(x, x)`, where `test(x0, x1)` is
/// implied by `test(x, x)` for every `x` in `x0..=x1` (a window's reach covers its columns'):
/// halves that fail as a whole are dropped without looking at their columns.
fn bisect(a: u32, b: u32, test: &dyn Fn(u32, u32) -> bool) -> bool {
    if !test(a, b) {
        return false;
    }
    if a == b {
        return true;
    }
    let m = a + (b - a) / 2;
    bisect(a, m, test) || bisect(m + 1, b, test)
}

/// The smallest bound over the pixels the sphere of radius `r` about `c` (optical frame) can be
/// imaged in, grown by `half` (`−∞`, i.e. no help, when the sphere reaches the near plane).
fn near_bound(
    c: &nalgebra::Point3<f64>,
    r: f64,
    half: f64,
    k: &Intrinsics,
    hidden: &HiddenDepth,
) -> f32 {
    match sphere_image_rect(c, r, half, k) {
        Some([u0, v0, u1, v1]) => hidden.min_in_rect(u0, v0, u1, v1),
        None => f32::NEG_INFINITY,
    }
}
