//! Generated robot images: the robot's convex pieces projected into a camera, conservatively.
//!
//! Each piece is a convex polytope containing part of the robot. Its projection is the convex
//! hull of its projected vertices, scan-converted by [`Hull`] in time independent of the
//! dilation (grown motion samples cost no more rows than plain ones).

use std::cell::Cell;

use nalgebra::Isometry3;

use crate::camera::{Camera, NEAR_PLANE};
use crate::geometry::{ConvexPiece, PlacedShape};
use crate::hull_raster::Hull;
use crate::mask::{Mask, PixelRect};
use crate::robot::{GeometrySource, RobotModel};
use crate::{CheckerError, Result};

/// A convex piece fixed to a robot link.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkPiece {
    /// Index of the link in [`RobotModel::links`].
    pub link: usize,
    /// The piece in the link frame.
    pub piece: ConvexPiece,
}

/// The robot's geometry compiled into convex pieces per link.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotGeometry {
    pieces: Vec<LinkPiece>,
    max_vertices: usize,
}

impl RobotGeometry {
    /// Compiles the `source` geometry of `robot` (attached shapes included). Errors: a link
    /// with geometry of the other kind only, or no `source` geometry at all
    /// ([`RobotModel::check_geometry`]).
    pub fn new(robot: &RobotModel, source: GeometrySource) -> Result<Self> {
        Self::compiled(robot, source, true)
    }

    /// [`RobotGeometry::new`] with every mesh's exact convex hull (no bounded outer polytope):
    /// the robot image a scene masks obstacle pixels with must not grow beyond it.
    pub fn exact(robot: &RobotModel, source: GeometrySource) -> Result<Self> {
        Self::compiled(robot, source, false)
    }

    fn compiled(robot: &RobotModel, source: GeometrySource, bound: bool) -> Result<Self> {
        robot.check_geometry(source)?;
        let mut pieces = Vec::new();
        for (link, shape) in robot.shapes(source) {
            let name = &robot.links()[link].name;
            for piece in compile(shape, bound).map_err(|e| match e {
                CheckerError::InvalidParameter {
                    what,
                    value,
                    reason,
                } => CheckerError::UnsupportedGeometry {
                    link: name.clone(),
                    element: what,
                    reason: format!("{value}: {reason}"),
                },
                other => other,
            })? {
                pieces.push(LinkPiece { link, piece });
            }
        }
        Ok(Self::from_pieces(pieces))
    }

    /// Geometry from pieces given directly.
    pub fn from_pieces(pieces: Vec<LinkPiece>) -> Self {
        let max_vertices = pieces
            .iter()
            .map(|p| p.piece.vertices.len())
            .max()
            .unwrap_or(0);
        RobotGeometry {
            pieces,
            max_vertices,
        }
    }

    /// The pieces.
    pub fn pieces(&self) -> &[LinkPiece] {
        &self.pieces
    }

    /// Scratch sized for this geometry (any image size).
    pub fn scratch(&self) -> SilhouetteScratch {
        SilhouetteScratch {
            pts: Vec::with_capacity(self.max_vertices),
            hull: Hull::with_capacity(self.max_vertices),
            block_hull: Hull::with_capacity(self.max_vertices),
            orders: vec![
                (0, Vec::with_capacity(self.max_vertices));
                self.pieces.len() * ORDER_WAYS
            ],
        }
    }

    /// Whether every vertex of every piece at `poses` lies in the workspace box grown by its
    /// tolerance plus `extra` (metres, may be negative).
    pub fn inside_box(
        &self,
        poses: &[Isometry3<f64>],
        ws: &crate::geometry::WorkspaceBox,
        extra: f64,
    ) -> bool {
        self.pieces.iter().all(|lp| {
            let pose = &poses[lp.link];
            let (c, r) = lp.piece.bounding_sphere;
            let wc = pose * c;
            if ws.contains_grown(&(wc + nalgebra::Vector3::repeat(r)), extra)
                && ws.contains_grown(&(wc - nalgebra::Vector3::repeat(r)), extra)
            {
                return true;
            }
            lp.piece
                .vertices
                .iter()
                .all(|v| ws.contains_grown(&(pose * v), extra))
        })
    }

    /// Streams the spans of the robot's image in `camera` at link `poses`: each piece's pixels
    /// whose square grown to half-size `half` touches the piece's projection, clipped to the
    /// image and to `roi` when given (pieces that cannot touch `roi` and lie wholly inside the
    /// image are skipped). `emit(y, x0, x1)` returns `true` to stop. Spans of different pieces
    /// may overlap.
    pub fn spans<F>(
        &self,
        camera: &Camera,
        poses: &[Isometry3<f64>],
        half: f64,
        roi: Option<Roi<'_>>,
        scratch: &mut SilhouetteScratch,
        emit: F,
    ) -> SilhouetteReport
    where
        F: FnMut(u32, u32, u32) -> bool,
    {
        let mut emit = emit;
        self.spans_by_piece(
            camera,
            poses,
            half,
            roi,
            &|_| true,
            scratch,
            |_, y, a, b| emit(y, a, b),
        )
    }

    /// [`RobotGeometry::spans`] of the pieces `keep` accepts (by index into
    /// [`RobotGeometry::pieces`]), with the index of the emitting piece: `emit(piece, y, x0,
    /// x1)`.
    #[allow(clippy::too_many_arguments)]
    pub fn spans_by_piece<F>(
        &self,
        camera: &Camera,
        poses: &[Isometry3<f64>],
        half: f64,
        roi: Option<Roi<'_>>,
        keep: &dyn Fn(usize) -> bool,
        scratch: &mut SilhouetteScratch,
        emit: F,
    ) -> SilhouetteReport
    where
        F: FnMut(usize, u32, u32, u32) -> bool,
    {
        self.spans_impl(
            camera,
            poses,
            half,
            roi,
            None,
            Pass::Pixels,
            keep,
            scratch,
            |_, _, _, _| true,
            emit,
        )
        .1
    }

    /// [`RobotGeometry::spans`] at block resolution: emits the [`ROI_BLOCK`]² blocks (rows and
    /// columns of `blocks`-sized coarse images) that contain a pixel the fine call would emit
    /// (each block's square grown by `(half − ½) / ROI_BLOCK` on top of ½), so "no block
    /// emitted" proves "no pixel emitted". Block images are the camera's size divided by
    /// [`ROI_BLOCK`], rounded up. `outside` and `near` are reported as the fine call
    /// would.
    pub fn block_spans<F>(
        &self,
        camera: &Camera,
        poses: &[Isometry3<f64>],
        half: f64,
        roi: Option<Roi<'_>>,
        scratch: &mut SilhouetteScratch,
        emit: F,
    ) -> SilhouetteReport
    where
        F: FnMut(u32, u32, u32) -> bool,
    {
        let mut emit = emit;
        self.spans_impl(
            camera,
            poses,
            half,
            roi,
            None,
            Pass::Blocks,
            &|_| true,
            scratch,
            |_, _, _, _| true,
            |_, y, a, b| emit(y, a, b),
        )
        .1
    }

    /// Two levels per piece: its [`RobotGeometry::block_spans`] first, where `block_hit(y, x0,
    /// x1)` says whether a block span can matter (it never stops the stream); then, if some did,
    /// its [`RobotGeometry::spans`] restricted to the pixel rows of the first through the last
    /// block row that did. Every pixel span the plain call would emit that meets a block
    /// `block_hit` accepts is emitted, in the same order; `emit` returns `true` to stop.
    /// Pieces at most two block rows tall skip the block pass and go to pixels directly.
    /// Returns whether any piece went on to pixels (if none did, nothing was emitted), and
    /// the report, whose `outside` and `near` are
    /// the plain call's (pieces without such a block take `outside` from their extents and do
    /// not count towards `inside`).
    ///
    /// With `narrow = Some((flag, narrower))`, the region of interest becomes `narrower` for
    /// the pieces after the callbacks set `flag`: pieces that cannot touch it and lie wholly
    /// inside the image are skipped from then on. For consumers that, once they know something
    /// (e.g. that pseudo-obstacles are hit), only care about a subset of the pixels (obstacle
    /// pixels). `narrower`'s rectangle must lie in `roi`'s.
    #[allow(clippy::too_many_arguments)]
    pub fn two_level_spans<G, F>(
        &self,
        camera: &Camera,
        poses: &[Isometry3<f64>],
        half: f64,
        roi: Option<Roi<'_>>,
        narrow: Option<(&Cell<bool>, Roi<'_>)>,
        scratch: &mut SilhouetteScratch,
        block_hit: G,
        emit: F,
    ) -> (bool, SilhouetteReport)
    where
        G: FnMut(u32, u32, u32) -> bool,
        F: FnMut(u32, u32, u32) -> bool,
    {
        let (mut emit, mut block_hit) = (emit, block_hit);
        self.two_level_spans_by_piece(
            camera,
            poses,
            half,
            roi,
            narrow,
            &|_| true,
            scratch,
            |_, y, a, b| block_hit(y, a, b),
            |_, y, a, b| emit(y, a, b),
        )
    }

    /// [`RobotGeometry::two_level_spans`] of the pieces `keep` accepts, with the piece's index
    /// passed to both callbacks: `block_hit(piece, y, x0, x1)`, `emit(piece, y, x0, x1)`.
    #[allow(clippy::too_many_arguments)]
    pub fn two_level_spans_by_piece<G, F>(
        &self,
        camera: &Camera,
        poses: &[Isometry3<f64>],
        half: f64,
        roi: Option<Roi<'_>>,
        narrow: Option<(&Cell<bool>, Roi<'_>)>,
        keep: &dyn Fn(usize) -> bool,
        scratch: &mut SilhouetteScratch,
        block_hit: G,
        emit: F,
    ) -> (bool, SilhouetteReport)
    where
        G: FnMut(usize, u32, u32, u32) -> bool,
        F: FnMut(usize, u32, u32, u32) -> bool,
    {
        self.spans_impl(
            camera,
            poses,
            half,
            roi,
            narrow,
            Pass::TwoLevel,
            keep,
            scratch,
            block_hit,
            emit,
        )
    }

    /// `pass`: pixels, blocks, or blocks then pixels; `block_hit` is used by the two-level
    /// pass only. Returns whether a block mattered (two levels).
    #[allow(clippy::too_many_arguments)]
    fn spans_impl<G, F>(
        &self,
        camera: &Camera,
        poses: &[Isometry3<f64>],
        half: f64,
        roi: Option<Roi<'_>>,
        narrow: Option<(&Cell<bool>, Roi<'_>)>,
        pass: Pass,
        keep: &dyn Fn(usize) -> bool,
        scratch: &mut SilhouetteScratch,
        mut block_hit: G,
        mut emit: F,
    ) -> (bool, SilhouetteReport)
    where
        G: FnMut(usize, u32, u32, u32) -> bool,
        F: FnMut(usize, u32, u32, u32) -> bool,
    {
        let two_level = pass == Pass::TwoLevel;
        let coarse = pass == Pass::Blocks;
        let mut any_block = false;
        let fine_rows = match roi {
            Some(r) => (r.rect.y0, r.rect.y1),
            None => (0, camera.height().saturating_sub(1)),
        };
        let block_size = (
            camera.width().div_ceil(ROI_BLOCK),
            camera.height().div_ceil(ROI_BLOCK),
        );
        let block_half = 0.5 + (half - 0.5) / ROI_BLOCK as f64;
        let mut report = SilhouetteReport::default();
        let k = camera.intrinsics();
        let (w, h) = (camera.width() as f64, camera.height() as f64);
        let (rows, size, raster_half) = if coarse {
            (
                (fine_rows.0 / ROI_BLOCK, fine_rows.1 / ROI_BLOCK),
                block_size,
                block_half,
            )
        } else {
            (fine_rows, (camera.width(), camera.height()), half)
        };
        // Sort orders of the last hull of each piece in this camera (see `ORDER_WAYS`).
        let way =
            (camera as *const Camera as usize / std::mem::size_of::<Camera>().max(1)) % ORDER_WAYS;
        for (pi, lp) in self.pieces.iter().enumerate() {
            if !keep(pi) {
                continue;
            }
            let optical_from_link = camera.optical_from_world() * poses[lp.link];
            let piece = &lp.piece;
            // Bounding-sphere rectangle: skip pieces that cannot reach the region of interest.
            let (bc, br) = piece.bounding_sphere;
            let c = optical_from_link * bc;
            let active = match narrow {
                Some((on, r)) if on.get() => Some(r),
                _ => roi,
            };
            // A ball reaching the near plane has no rectangle: decided vertex by vertex below.
            if let (Some([u0, v0, u1, v1]), Some(roi)) =
                (sphere_image_rect(&c, br, half, k), active)
            {
                let in_image = u0 >= 0.0 && v0 >= 0.0 && u1 <= w - 1.0 && v1 <= h - 1.0;
                let r = roi.rect;
                let misses_roi = u1 < r.x0 as f64 - 1e-6
                    || u0 > r.x1 as f64 + 1e-6
                    || v1 < r.y0 as f64 - 1e-6
                    || v0 > r.y1 as f64 + 1e-6;
                if in_image && (misses_roi || !roi.blocks_touched(u0, v0, u1, v1)) {
                    continue;
                }
            }
            scratch.pts.clear();
            let mut near = false;
            for v in &piece.vertices {
                let p = optical_from_link * v;
                if p.z < NEAR_PLANE {
                    near = true;
                    break;
                }
                scratch
                    .pts
                    .push([k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy]);
            }
            if near {
                report.near = true;
                continue;
            }
            let slot = &mut scratch.orders[pi * ORDER_WAYS + way];
            if slot.0 != camera as *const Camera as usize {
                slot.0 = camera as *const Camera as usize;
                slot.1.clear();
            }
            scratch.hull.build_from_order(&scratch.pts, &mut slot.1);
            let image = (camera.width(), camera.height());
            let fine_outside = scratch.hull.reaches_outside(half, image);
            let s = 1.0 / ROI_BLOCK as f64;
            let to_blocks = (s, 0.5 * s - 0.5);
            let mut rows = rows;
            // A piece at most two block rows tall (dilation included) goes straight to pixels:
            // its block pass would cost about as much as it saves (exact either way; a piece
            // that meets nothing emits nothing that matters).
            let (_, _, vmin, vmax) = scratch.hull.extents();
            if two_level && vmax - vmin + 2.0 * half <= 2.0 * ROI_BLOCK as f64 {
                any_block = true;
            } else if two_level {
                scratch
                    .hull
                    .scaled_into(to_blocks.0, to_blocks.1, &mut scratch.block_hull);
                let (mut first, mut last) = (u32::MAX, 0);
                let block_rows = (fine_rows.0 / ROI_BLOCK, fine_rows.1 / ROI_BLOCK);
                let _ = scratch
                    .block_hull
                    .raster(block_size, block_half, block_rows, |y, a, b| {
                        if block_hit(pi, y, a, b) {
                            first = first.min(y);
                            last = last.max(y);
                        }
                        false
                    });
                if first > last {
                    report.outside |= fine_outside;
                    continue;
                }
                any_block = true;
                rows = (
                    fine_rows.0.max(first * ROI_BLOCK),
                    fine_rows
                        .1
                        .min(last.saturating_mul(ROI_BLOCK).saturating_add(ROI_BLOCK - 1)),
                );
            }
            let hull = if coarse {
                scratch
                    .hull
                    .scaled_into(to_blocks.0, to_blocks.1, &mut scratch.block_hull);
                &scratch.block_hull
            } else {
                &scratch.hull
            };
            let res = hull.raster(size, raster_half, rows, |y, a, b| emit(pi, y, a, b));
            let (r, stopped) = match res {
                Ok(r) => (r, false),
                Err(r) => (r, true),
            };
            report.outside |= if coarse { fine_outside } else { r.outside };
            report.inside |= r.inside;
            if stopped {
                report.stopped = true;
                return (any_block, report);
            }
        }
        (any_block, report)
    }

    /// The robot's image in `camera` at `poses` as a mask, pixels touched with half-size
    /// `half` (½ + dilation).
    pub fn mask(
        &self,
        camera: &Camera,
        poses: &[Isometry3<f64>],
        half: f64,
        scratch: &mut SilhouetteScratch,
    ) -> (Mask, SilhouetteReport) {
        let mut m = Mask::new(camera.width(), camera.height());
        let rep = self.spans(camera, poses, half, None, scratch, |y, a, b| {
            m.set_span(y, a, b);
            false
        });
        m.update_bbox();
        (m, rep)
    }
}

/// A pixel rectangle `[u0, v0, u1, v1]` containing the image of the ball of radius `r` about
/// `c` (optical frame), grown by `half`; `None` when the ball reaches the near plane.
pub(crate) fn sphere_image_rect(
    c: &nalgebra::Point3<f64>,
    r: f64,
    half: f64,
    k: &crate::camera::Intrinsics,
) -> Option<[f64; 4]> {
    let (zn, zf) = (c.z - r, c.z + r);
    if zn < NEAR_PLANE {
        return None;
    }
    // x/z over the ball lies between the extremes of (x ± r) / (z ± r), likewise y/z.
    let range = |a: f64| {
        [(a - r) / zn, (a - r) / zf, (a + r) / zn, (a + r) / zf]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), &v| {
                (l.min(v), u.max(v))
            })
    };
    let ((xl, xu), (yl, yu)) = (range(c.x), range(c.y));
    Some([
        k.fx * xl + k.cx - half,
        k.fy * yl + k.cy - half,
        k.fx * xu + k.cx + half,
        k.fy * yu + k.cy + half,
    ])
}

fn compile(shape: &PlacedShape, bound: bool) -> Result<Vec<ConvexPiece>> {
    if bound {
        ConvexPiece::from_placed(shape)
    } else {
        ConvexPiece::from_placed_exact(shape)
    }
}

/// Cameras whose hull sort orders a scratch remembers per piece (a cache: a miss costs a full
/// sort, never a different result).
const ORDER_WAYS: usize = 8;

/// Side of the blocks of [`Roi::blocks`], pixels.
pub const ROI_BLOCK: u32 = 16;

/// What a span stream rasterizes: pixels, [`ROI_BLOCK`]² blocks, or blocks first and then
/// the pixels under the blocks that matter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pass {
    Pixels,
    Blocks,
    TwoLevel,
}

/// Where a consumer of [`RobotGeometry::spans`] can be hit: a bounding rectangle and,
/// optionally, a coarse mask with one pixel per [`ROI_BLOCK`]² block (set when any pixel of
/// the block can be hit). Pieces wholly inside the image that touch neither are skipped.
#[derive(Clone, Copy, Debug)]
pub struct Roi<'a> {
    /// Bounding rectangle of what can be hit.
    pub rect: PixelRect,
    /// Coarse occupancy, if known.
    pub blocks: Option<&'a Mask>,
}

impl Roi<'_> {
    /// Whether a block under the real rectangle `[u0, u1] × [v0, v1]` is set (true without
    /// blocks).
    fn blocks_touched(&self, u0: f64, v0: f64, u1: f64, v1: f64) -> bool {
        let Some(b) = self.blocks else { return true };
        let bx0 = (u0.max(0.0) as u32) / ROI_BLOCK;
        let by0 = (v0.max(0.0) as u32) / ROI_BLOCK;
        let bx1 = (u1.max(0.0).ceil() as u32) / ROI_BLOCK;
        let by1 = (v1.max(0.0).ceil() as u32) / ROI_BLOCK;
        (by0..=by1.min(b.height().saturating_sub(1))).any(|y| b.any_in_span(y, bx0, bx1))
    }
}

/// Where a generated robot image went.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SilhouetteReport {
    /// Some piece's image (with its dilation) reaches outside the image.
    pub outside: bool,
    /// Some piece reaches the camera's near plane (it cannot be projected).
    pub near: bool,
    /// Some pixel inside the image was touched.
    pub inside: bool,
    /// The consumer stopped the stream early.
    pub stopped: bool,
}

impl SilhouetteReport {
    /// Whether part of the image falls where this camera cannot vouch (outside or near plane).
    pub fn unseen(&self) -> bool {
        self.outside || self.near
    }
}

/// Reusable buffers for [`RobotGeometry::spans`].
#[derive(Clone, Debug)]
pub struct SilhouetteScratch {
    pts: Vec<[f64; 2]>,
    hull: Hull,
    block_hull: Hull,
    /// Per piece and camera slot: the camera's address (a cache tag only) and the piece's
    /// vertices sorted by image height at its last projection there.
    orders: Vec<(usize, Vec<u32>)>,
}

impl SilhouetteScratch {
    /// Whether the buffers serve `geometry` without allocating.
    pub fn fits(&self, geometry: &RobotGeometry) -> bool {
        self.pts.capacity() >= geometry.max_vertices
            && self.hull.fits(geometry.max_vertices)
            && self.block_hull.fits(geometry.max_vertices)
            && self.orders.len() == geometry.pieces.len() * ORDER_WAYS
    }
}
