//! Reference implementations (oracles) that the fast paths are tested against: plain, slow,
//! written for clarity, not for queries. Each fast path either equals its oracle or is more
//! conservative, and a differential test on randomized scenes shows it.
//!
//! * [`pseudo_obstacles_naive`] — the paper's pseudo-obstacles pixel by pixel and region by
//!   region; the oracle of [`Reconstructor`](crate::reconstruct::Reconstructor)
//!   (`checker/tests/reconstruction_oracle.rs`).
//! * The θ-hull's rule point by point is [`Checker::in_theta_hull`](crate::Checker::in_theta_hull)
//!   and, with the pixel tolerance, [`Checker::in_tolerance_hull`](crate::Checker::in_tolerance_hull)
//!   (`hull/point.rs`); they stay on the checker because pictures and explanations use them
//!   too. The voxel hull and its queries are tested against them (`checker/tests/theta_hull.rs`).
//! * [`theta_hull_cameras_in_turn`] — the voxel θ-hull built asking each camera in turn at
//!   every node; the build asks the camera that dropped the last node first, which must
//!   change no voxel (`checker/tests/theta_hull.rs`).

pub use crate::reconstruct::oracle::pseudo_obstacles_naive;

/// The θ-hull of `scene` (no reach) built with the cameras asked in their order at every
/// node: the reference of [`crate::Checker::theta_hull`]'s camera order.
///
/// # Errors
/// As [`crate::Checker::theta_hull`].
pub fn theta_hull_cameras_in_turn(
    checker: &crate::Checker,
    scene: &crate::Scene,
) -> crate::Result<crate::ThetaHull> {
    checker.theta_hull_built(scene, 0.0, false)
}
