//! Configurations against the θ-hull: the robot's sphere trees, with early exit.

use nalgebra::{Isometry3, Point3};

use super::ThetaHull;
use super::cover::RobotCover;

/// Where the robot meets the θ-hull.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullWitness {
    /// Link index (in [`crate::RobotModel::links`]) of the piece that met it.
    pub link: usize,
    /// Index of that piece in [`crate::silhouette::RobotGeometry::pieces`].
    pub piece: usize,
    /// The hull voxel met.
    pub voxel: [u32; 3],
    /// That voxel's centre.
    pub point: Point3<f64>,
}

/// The first piece (in `order`, moved to the front when it hits) whose cover at `poses`,
/// each sphere grown by its link's `grow` (metres) and by the hull's reach, meets an occupied
/// voxel of `hull`. `stack` is reused (no allocation once grown).
pub(crate) fn cover_hit(
    cover: &RobotCover,
    hull: &ThetaHull,
    poses: &[Isometry3<f64>],
    grow: Option<&[f64]>,
    order: &mut [usize],
    stack: &mut Vec<u32>,
) -> Option<HullWitness> {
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
            let Some(voxel) = grid.sphere_hit(&c, s.radius + g) else {
                continue;
            };
            if s.is_leaf() {
                order[..=n].rotate_right(1);
                let (lo, hi) = grid.leaf_box(voxel);
                return Some(HullWitness {
                    link: pc.link,
                    piece: k,
                    voxel,
                    point: nalgebra::center(&lo, &hi),
                });
            }
            stack.extend(s.children().map(|c| c as u32));
        }
    }
    None
}
