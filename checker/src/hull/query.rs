//! Configurations against the θ-hull: the robot's sphere trees, with early exit.

use nalgebra::{Isometry3, Point3};

use super::ThetaHull;
use super::cover::RobotCover;

/// Reused buffers of θ-hull queries: the sphere-tree stack and the refinement's per-camera
/// states.
#[derive(Clone, Debug, Default)]
pub(crate) struct HullScratch {
    pub(crate) stack: Vec<u32>,
    pub(crate) states: Vec<u8>,
}

/// Where the robot meets the θ-hull.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullWitness {
    /// Link index (in [`crate::RobotModel::links`]) of the piece that met it.
    pub link: usize,
    /// Index of that piece in [`crate::silhouette::RobotGeometry::pieces`].
    pub piece: usize,
    /// The hull voxel met.
    pub voxel: [u32; 3],
    /// A point of H's cover there: the voxel's centre, or the centre of the sub-box of it that
    /// the refined query kept.
    pub point: Point3<f64>,
}

/// A grown query (a motion interval's) takes an inner sphere of a tree that is smaller than
/// twice its growth for its leaves: the sphere holds every point of the piece in its box, so
/// when it, grown, misses H so do they, and when it meets H the interval is split rather than
/// certified. Below that size the leaves would tighten a test by little next to the growth it
/// carries, at the price of many more lookups. Instructions of 400 random motions of up to
/// 0.3 rad per joint (1 rad), against exact leaves: default cell −38 % (−45 %), generated mesh
/// UR5 −17 % (−20 %), vendor UR5e −21 % (−22 %), with up to 18 % more queries and the same
/// verdicts; the default cell's whole `argus plan` −8 %.
const GROWN_LEAF_RATIO: f64 = 2.0;

/// The first piece (in `order`, moved to the front when it hits) whose cover at `poses`,
/// each sphere grown by its link's `grow` (metres) and by the hull's reach, meets an occupied
/// voxel of `hull` (inside a partial leaf, a kept sub-box of it). With `grow`, a sphere of
/// the tree smaller than twice its growth counts as a leaf ([`GROWN_LEAF_RATIO`]): `None` still
/// proves that no point of the robot's pieces, grown, meets H, but a witness may be an inner
/// sphere's. `scratch` is reused (no allocation once grown).
pub(crate) fn cover_hit(
    cover: &RobotCover,
    hull: &ThetaHull,
    poses: &[Isometry3<f64>],
    grow: Option<&[f64]>,
    order: &mut [usize],
    scratch: &mut HullScratch,
) -> Option<HullWitness> {
    let HullScratch { stack, states } = scratch;
    let need = ThetaHull::scratch_len(hull.refiner_cameras());
    if states.len() < need {
        states.resize(need, 0);
    }
    let grid = hull.grid();
    if grid.count_is_zero() {
        return None;
    }
    let reach = hull.reach();
    for n in 0..order.len() {
        let k = order[n];
        let pc = &cover.pieces()[k];
        let pose = &poses[pc.link];
        let grown = grow.map_or(0.0, |g| g[pc.link]);
        let g = grown + reach;
        // Inner spheres this small stand for their subtrees (see GROWN_LEAF_RATIO); an inner
        // sphere without children covers nothing and never does.
        let small = GROWN_LEAF_RATIO * grown;
        stack.clear();
        stack.push(0);
        while let Some(i) = stack.pop() {
            let s = &pc.nodes[i as usize];
            let c = pose * s.centre;
            let Some((voxel, point)) = hull.sphere_hit(&c, s.radius + g, states) else {
                continue;
            };
            if s.is_leaf() || (s.radius < small && !s.children().is_empty()) {
                order[..=n].rotate_right(1);
                return Some(HullWitness {
                    link: pc.link,
                    piece: k,
                    voxel,
                    point,
                });
            }
            stack.extend(s.children().map(|c| c as u32));
        }
    }
    None
}
