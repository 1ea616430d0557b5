//! Reusable query buffers: one [`QueryScratch`] per thread, so queries allocate nothing.

use nalgebra::Isometry3;

use crate::silhouette::SilhouetteScratch;

use super::Checker;

/// Reusable buffers for queries: one per thread, no allocation per query.
#[derive(Clone, Debug)]
pub struct QueryScratch {
    pub(crate) poses: Vec<Isometry3<f64>>,
    pub(crate) silhouette: SilhouetteScratch,
    pub(crate) q: Vec<f64>,
    /// Per joint: a motion's total variation over an interval.
    pub(crate) tv: Vec<f64>,
    pub(crate) forced: Vec<bool>,
    pub(crate) intervals: Vec<(f64, f64)>,
    pub(crate) next_intervals: Vec<(f64, f64)>,
    pub(crate) order: Vec<usize>,
    pub(crate) far: Vec<f32>,
    pub(crate) optical: crate::occlusion::OpticalPiece,
    pub(crate) clean: Vec<usize>,
    /// Per link: θ-hull motion growth and speed bound.
    pub(crate) grow: Vec<f64>,
    pub(crate) speed: Vec<f64>,
    /// Buffers and piece order of θ-hull queries.
    pub(crate) hull: crate::hull::query::HullScratch,
    pub(crate) piece_order: Vec<usize>,
    /// When motion checks must stop (not certified: reported not free).
    pub(crate) deadline: Option<std::time::Instant>,
    /// Whether the last motion check stopped at the deadline.
    pub(crate) cut_short: bool,
    /// The buffers of the second half of a long θ-hull motion check, made on first use.
    pub(crate) spare: Option<Box<QueryScratch>>,
}

impl QueryScratch {
    /// Motion checks made with this scratch stop at `deadline`: a motion not certified by then
    /// is reported not free ([`QueryScratch::cut_short`] says so). `None`: no deadline.
    pub fn set_deadline(&mut self, deadline: Option<std::time::Instant>) {
        self.deadline = deadline;
    }

    /// Whether the last motion check stopped at the deadline before deciding (its verdict is
    /// then "not free": not certified).
    pub fn cut_short(&self) -> bool {
        self.cut_short
    }
}

impl Checker {
    /// Fresh query buffers.
    pub fn scratch(&self) -> QueryScratch {
        QueryScratch {
            poses: Vec::with_capacity(self.robot.links().len()),
            silhouette: self.geometry.scratch(),
            q: vec![0.0; self.robot.dof()],
            tv: vec![0.0; self.robot.dof()],
            forced: vec![false; self.cameras().len()],
            intervals: Vec::with_capacity(64),
            next_intervals: Vec::with_capacity(64),
            order: (0..self.cameras().len()).collect(),
            far: vec![0.0; self.geometry.pieces().len()],
            optical: self.geometry.optical_scratch(),
            clean: Vec::with_capacity(self.cameras().len()),
            grow: vec![0.0; self.robot.links().len()],
            speed: vec![0.0; self.robot.links().len()],
            hull: crate::hull::query::HullScratch {
                stack: Vec::with_capacity(256),
                states: vec![0; crate::ThetaHull::scratch_len(self.cameras().len())],
            },
            piece_order: (0..self.geometry.pieces().len()).collect(),
            deadline: None,
            cut_short: false,
            spare: None,
        }
    }

    /// Whether `scratch` was made for a checker of this size (safe to reuse across checkers).
    pub fn scratch_fits(&self, scratch: &QueryScratch) -> bool {
        scratch.silhouette.fits(&self.geometry)
            && scratch.q.len() == self.robot.dof()
            && scratch.tv.len() == self.robot.dof()
            && scratch.forced.len() == self.cameras().len()
            && scratch.order.len() == self.cameras().len()
            && scratch.far.len() == self.geometry.pieces().len()
            && scratch.grow.len() == self.robot.links().len()
            && scratch.speed.len() == self.robot.links().len()
            && scratch.piece_order.len() == self.geometry.pieces().len()
    }
}
