//! Known-geometry validity: joint limits, self-collision and static (modelled) obstacles,
//! checked exactly with parry3d on the robot's collision geometry (its visual geometry when
//! only that was loaded).
//!
//! The image-space predicate only sees what the cameras see *relative to their reference
//! frames*; geometry that is part of those frames (tables, fences, the robot's own links) is
//! invisible to it. This module supplies the complementary checks:
//!
//! * [`SelfCollision`] — link pairs of the robot, minus adjacent, rigidly attached,
//!   always-colliding (sampled, as MoveIt's setup assistant does) and user-disabled pairs;
//! * [`StaticGeometry`] — named world-fixed shapes, minus contacts that always occur (the base
//!   standing on its pedestal) and user-ignored contacts;
//! * [`KnownGeometry`] — joint limits ∧ self-collision-free ∧ static-free as a
//!   [`StateValidity`](argus_planner::StateValidity) and conservative
//!   [`MotionValidity`](argus_planner::MotionValidity), with [`KnownGeometry::explain`] naming the
//!   culprit;
//!
//! All checks take `&self`, are `Sync`, and do not allocate: per-thread scratch buffers hold
//! the link poses and interpolated configurations.

mod bodies;
mod bounds;
mod combined;
mod memo;
mod sampling;
mod self_collision;
mod static_geometry;
mod sweep;

pub use bodies::RobotBodies;
pub use combined::{Collision, CollisionKind, DEFAULT_MAX_STEP_M, KnownGeometry};
pub use sampling::{ContactSampling, DEFAULT_SAMPLES};
pub use self_collision::{DisableReason, DisabledPair, SelfCollision};
pub use static_geometry::{IgnoredContact, StaticGeometry};
