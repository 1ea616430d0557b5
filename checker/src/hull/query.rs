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

/// The first piece (in `order`, moved to the front when it hits) whose cover at `poses`,
/// each sphere grown by its link's `grow` (metres) and by the hull's reach, meets an occupied
/// voxel of `hull` (inside a partial leaf, a kept sub-box of it). `scratch` is reused (no
/// allocation once grown).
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
        let g = grow.map_or(0.0, |g| g[pc.link]) + reach;
        stack.clear();
        stack.push(0);
        while let Some(i) = stack.pop() {
            let s = &pc.nodes[i as usize];
            let c = pose * s.centre;
            let Some((voxel, point)) = hull.sphere_hit(&c, s.radius + g, states) else {
                continue;
            };
            if s.is_leaf() {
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
