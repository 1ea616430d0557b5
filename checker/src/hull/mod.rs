//! The θ-hull: the set of 3-D points the cameras cannot vouch are free, per frame set.
//!
//! For camera j let `O_j` be its obstacle pixels, `R_j` its current robot pixels (dilated by
//! the robot margin) and `U_j` what it cannot vouch for: outside the image, behind its near
//! plane, the invalid area of a rectified image, foreground removed by noise suppression, and,
//! per point, what known static geometry may hide from it (for points outside static
//! objects: no obstacle can be inside one). With C cameras and occlusion threshold θ,
//!
//! ```text
//! H = { x in the grown box :      π_j(x) ∈ O_j ∪ R_j ∪ U_j for every camera j,
//!                                π_j(x) ∈ O_j for at least C − θ cameras }
//! ```
//!
//! (the grown box: the workspace box grown by its tolerance, and by the reach of a live scene).
//! A configuration is in collision when the robot at it meets H dilated by the reach.
//!
//! **Safety.** Take a point x of an obstacle that is masked in at most θ cameras. Where it is
//! masked its pixel lies in `R_j` or `U_j`; where it is not, the camera sees the obstacle and
//! the pixel lies in `O_j`. So x ∈ H, and a robot meeting the obstacle meets H. Everything
//! below only enlarges H (voxels kept whenever a camera's footprint test cannot rule them out,
//! footprints grown by the tolerance) or the robot (spheres covering every convex piece), so
//! every approximation adds collisions and none removes one.
//!
//! **Tighter than the paper's predicate.** A point of H whose pixel lies in `R_j` makes that
//! pixel a pseudo-obstacle pixel (it lies on an epipolar line of obstacle pixels of the other
//! cameras), so a collision with H is a collision of the paper's predicate up to the voxel and
//! tolerance over-approximation; the converse fails for the ghost combinations the per-camera
//! counts of the paper make (hits from different obstacles or depths).
//!
//! The parts: [`area`] (constant-time pixel counts), [`grid`] (voxels with an occupancy
//! pyramid), `build` (refinement where undecided), [`cover`] (sphere trees containing the
//! robot's pieces), [`point`] (the brute-force point test, the oracle), `query` and `motion`
//! (configurations and motions against H).

pub mod area;
mod build;
pub mod cover;
pub mod grid;
mod motion;
pub mod point;
pub(crate) mod query;
#[cfg(test)]
mod query_tests;
mod refine;
mod scene;
#[cfg(test)]
mod tests;

pub use build::BuildStats;
pub use cover::RobotCover;
pub use grid::VoxelGrid;
pub use point::PixelSet;
pub use query::HullWitness;

use std::sync::Arc;

use nalgebra::Point3;

/// The θ-hull of one frame set, as occupied voxels, dilated by a reach.
///
/// The reach (metres, 0 for a still scene) is how far anything may move between the capture
/// and the moment the robot can have stopped: the set the robot must avoid is every point
/// within the reach of an occupied voxel (every query grows the robot by it). The voxels cover
/// the workspace box grown by its tolerance and by the reach, so an obstacle just outside the
/// box that may walk in is kept.
#[derive(Clone, Debug, PartialEq)]
pub struct ThetaHull {
    /// Shared with the hull's views of a smaller reach ([`ThetaHull::with_reach`]).
    grid: Arc<VoxelGrid>,
    tolerance_px: f64,
    stats: BuildStats,
    reach: f64,
    /// The build's per-camera tables, for refining queries inside partial leaves (`None`: no
    /// refinement, every occupied leaf counts whole).
    refiner: Option<Arc<refine::Refiner>>,
}

impl ThetaHull {
    /// Most leaf voxels a hull may have (a larger grid is refused at set-up: 2³⁰ bits are
    /// 128 MiB per level 0).
    pub const MAX_LEAVES: f64 = (1u64 << 30) as f64;

    /// Queries with a sphere larger than this many leaf edges (radius) take partial leaves
    /// whole: refining a large sphere searches every leaf it reaches. Motion checks grow
    /// spheres by their interval's travel; at 4 leaf edges the shortcut of the default cell's
    /// path costs least (2: +50 %, 16: +20 %).
    pub const REFINE_MAX_RADIUS: f64 = 4.0;

    /// An occupied point within `r` of `c` (closed), if any: the centre of the leaf met, or,
    /// inside a partial leaf, of a sub-box the build's tests keep (see [`refine`]); `None`
    /// proves the sphere misses H. Returns the leaf and that point. `states`: scratch of at
    /// least [`ThetaHull::scratch_len`] bytes.
    #[inline]
    pub(crate) fn sphere_hit(
        &self,
        c: &Point3<f64>,
        r: f64,
        states: &mut [u8],
    ) -> Option<([u32; 3], Point3<f64>)> {
        let grid: &VoxelGrid = &self.grid;
        let refiner = self
            .refiner
            .as_deref()
            .filter(|_| r <= Self::REFINE_MAX_RADIUS * grid.leaf_size());
        // The grid's rounding allowance, for the sub-boxes too.
        let rr = r + 1e-9 * (1.0 + r);
        let r2 = rr * rr;
        grid.sphere_find(c, r, &mut |leaf| {
            let (lo, hi) = grid.leaf_box(leaf);
            let (Some(f), Some(ordinal)) = (refiner, grid.partial_index(leaf)) else {
                return Some((leaf, nalgebra::center(&lo, &hi)));
            };
            let mut word = f.word(ordinal, &lo, &hi, states);
            while word != 0 {
                let b = word.trailing_zeros();
                word &= word - 1;
                let idx = [
                    b % refine::SUB,
                    b / refine::SUB % refine::SUB,
                    b / (refine::SUB * refine::SUB),
                ];
                let (slo, shi) = refine::sub_box(&lo, &hi, idx, refine::SUB);
                if refine::box_distance2(&slo, &shi, c) <= r2 {
                    return Some((leaf, nalgebra::center(&slo, &shi)));
                }
            }
            None
        })
    }

    /// Cameras of the refinement's tables (0 without refinement).
    pub(crate) fn refiner_cameras(&self) -> usize {
        self.refiner.as_ref().map_or(0, |f| f.cameras())
    }

    /// Bytes of scratch [`ThetaHull::sphere_hit`] needs for `cameras` cameras.
    pub(crate) fn scratch_len(cameras: usize) -> usize {
        4 * cameras
    }

    /// The voxels.
    pub fn grid(&self) -> &VoxelGrid {
        &self.grid
    }

    /// Pixel tolerance the footprints were grown by.
    pub fn tolerance_px(&self) -> f64 {
        self.tolerance_px
    }

    /// The 3-D dilation, metres.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// The same voxels dilated by `reach` instead, when `0 ≤ reach ≤` [`ThetaHull::reach`]
    /// (`None` otherwise): the hull for a shorter window, what the obstacles of the frame set
    /// can occupy by an earlier instant. Shares the voxels (no copy). A larger reach is
    /// refused, since the voxels cover the box grown by this hull's reach only.
    pub fn with_reach(&self, reach: f64) -> Option<ThetaHull> {
        (reach >= 0.0 && reach <= self.reach).then(|| ThetaHull {
            reach,
            ..self.clone()
        })
    }

    /// Counters of the build.
    pub fn stats(&self) -> BuildStats {
        self.stats
    }

    /// Occupied leaf voxels.
    pub fn leaf_count(&self) -> usize {
        self.grid.count()
    }

    /// Whether `p` lies in the hull as queries see it: in (or on the boundary of) an occupied
    /// leaf that is whole, or in a kept sub-box of a partial one (the reach is not applied).
    /// Allocates a little scratch: for tests and pictures, not for hot paths.
    pub fn contains(&self, p: &Point3<f64>) -> bool {
        let mut states = vec![0; Self::scratch_len(self.refiner_cameras())];
        self.sphere_hit(p, 0.0, &mut states).is_some()
    }

    /// Volume of the occupied voxels, m³.
    pub fn volume(&self) -> f64 {
        self.leaf_count() as f64 * self.grid.leaf_size().powi(3)
    }
}
