//! Known static obstacles: named world-fixed shapes (tables, fences, pedestals) tested
//! exactly against the robot's collision geometry.
//!
//! Static objects are part of the cameras' reference frames — they are present in the images
//! the cameras compare against — so the image-space predicate cannot see them; this check is
//! what keeps the robot out of tables and fences.
//!
//! Some contacts are part of the cell's design: the robot's base stands on its pedestal or the
//! floor. Link–object pairs that intersect in every one of the random configurations of a
//! [`ContactSampling`] are ignored automatically and reported
//! ([`DisableReason::AlwaysColliding`]); the caller can ignore further pairs
//! ([`DisableReason::User`]).

use argus_checker::RobotModel;
use argus_checker::geometry::Shape;
use nalgebra::Isometry3;

use super::bodies::{Body, Margins, Part, RobotBodies};
use super::sampling::ContactSampling;
use super::self_collision::DisableReason;
use crate::error::{CellError, Result};

/// A link–object pair that is not checked, with the reason
/// ([`DisableReason::AlwaysColliding`] or [`DisableReason::User`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IgnoredContact {
    /// Index of the link in [`RobotModel::links`].
    pub link: usize,
    /// Name of the link.
    pub link_name: String,
    /// Index of the object in the order given to [`StaticGeometry::new`].
    pub object: usize,
    /// Name of the object.
    pub object_name: String,
    /// Why the pair is not checked.
    pub reason: DisableReason,
}

/// Named static obstacles in world coordinates, with a bounding-sphere broad phase.
/// `Sync`; checks allocate nothing.
#[derive(Debug, Clone)]
pub struct StaticGeometry {
    names: Vec<String>,
    /// One body per object, in world coordinates (identity owner pose).
    bodies: Vec<Body>,
    ignored: Vec<IgnoredContact>,
    /// `mask[link * objects + object]`: the pair is not checked. Empty: nothing ignored.
    mask: Vec<bool>,
}

impl StaticGeometry {
    /// Objects `(name, shape, world-from-shape pose)`; meshes are used as their convex hull.
    ///
    /// # Errors
    /// [`CellError::InvalidGeometry`] naming the object for invalid sizes, a non-finite
    /// pose, a degenerate mesh hull, or a name used twice.
    pub fn new(objects: Vec<(String, Shape, Isometry3<f64>)>) -> Result<Self> {
        let mut names: Vec<String> = Vec::with_capacity(objects.len());
        let mut bodies = Vec::with_capacity(objects.len());
        for (name, shape, pose) in objects {
            let owner = format!("object '{name}'");
            if names.contains(&name) {
                return Err(CellError::InvalidGeometry {
                    owner,
                    reason: "the name is used by another object".into(),
                });
            }
            bodies.push(Body::new(vec![Part::new(&shape, &pose, &owner)?]));
            names.push(name);
        }
        Ok(Self {
            names,
            bodies,
            ignored: Vec::new(),
            mask: Vec::new(),
        })
    }

    /// Number of objects.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Whether there are no objects.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The objects' names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Index of the object called `name`.
    pub fn object_index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The ignored link–object pairs, sorted by (link, object).
    pub fn ignored(&self) -> &[IgnoredContact] {
        &self.ignored
    }

    /// Decides which contacts with `robot` (converted as `bodies`) to ignore, replacing any
    /// earlier decision: the `(link name, object name)` pairs in `user`, and the pairs that
    /// intersect in every configuration of `sampling`. Afterwards [`StaticGeometry::colliding`]
    /// must be given this robot's poses and bodies.
    ///
    /// # Errors
    /// [`CellError::UnknownLink`] / [`CellError::UnknownObject`] for names in `user`,
    /// [`PlannerError::InvalidParameter`](argus_planner::PlannerError::InvalidParameter) (as [`CellError::Planner`]) for zero samples.
    pub fn ignore_contacts(
        &mut self,
        robot: &RobotModel,
        bodies: &RobotBodies,
        user: &[(String, String)],
        sampling: &ContactSampling,
    ) -> Result<()> {
        sampling.validate()?;
        let n_obj = self.len();
        let mut mask = vec![false; bodies.len() * n_obj];
        let mut reasons: Vec<(usize, usize, DisableReason)> = Vec::new();
        for (link_name, object_name) in user {
            let link = robot
                .link_index(link_name)
                .filter(|&l| l < bodies.len())
                .ok_or_else(|| CellError::UnknownLink {
                    name: link_name.clone(),
                })?;
            let object =
                self.object_index(object_name)
                    .ok_or_else(|| CellError::UnknownObject {
                        name: object_name.clone(),
                    })?;
            if !mask[link * n_obj + object] {
                mask[link * n_obj + object] = true;
                reasons.push((link, object, DisableReason::User));
            }
        }
        let candidates: Vec<(usize, usize)> = (0..bodies.len())
            .filter(|&l| bodies.has_geometry(l))
            .flat_map(|l| (0..n_obj).map(move |o| (l, o)))
            .filter(|&(l, o)| !mask[l * n_obj + o])
            .collect();
        let identity = Isometry3::identity();
        let always = sampling.always_hit(
            robot,
            &candidates,
            |&(l, _)| robot.link_is_fixed(l),
            |poses, &(l, o)| {
                poses
                    .get(l)
                    .is_some_and(|pose| bodies.links[l].hits(pose, &self.bodies[o], &identity, 0.0))
            },
        );
        for &(l, o) in &always {
            mask[l * n_obj + o] = true;
            reasons.push((l, o, DisableReason::AlwaysColliding));
        }
        reasons.sort_by_key(|&(l, o, _)| (l, o));
        self.ignored = reasons
            .into_iter()
            .map(|(link, object, reason)| IgnoredContact {
                link,
                link_name: bodies.link_name(link).to_string(),
                object,
                object_name: self.names[object].clone(),
                reason,
            })
            .collect();
        self.mask = mask;
        Ok(())
    }

    /// The first (link, object) pair that intersects with the links at world-from-link
    /// `poses` (from [`RobotModel::link_poses`]), skipping ignored pairs; `None` if free.
    /// A link with geometry but without a pose counts as hitting object 0.
    pub fn colliding(
        &self,
        poses: &[Isometry3<f64>],
        robot: &RobotBodies,
    ) -> Option<(usize, usize)> {
        self.colliding_within(poses, robot, 0.0)
    }

    /// As [`StaticGeometry::colliding`], but a pair also counts as colliding when the link
    /// comes within `margin` of the object (the robot grown by `margin`).
    pub fn colliding_within(
        &self,
        poses: &[Isometry3<f64>],
        robot: &RobotBodies,
        margin: f64,
    ) -> Option<(usize, usize)> {
        self.colliding_with(poses, robot, Margins::Uniform(margin))
    }

    /// As [`StaticGeometry::colliding_within`], with each robot part's margin from `margins`.
    pub(crate) fn colliding_with(
        &self,
        poses: &[Isometry3<f64>],
        robot: &RobotBodies,
        margins: Margins<'_>,
    ) -> Option<(usize, usize)> {
        let identity = Isometry3::identity();
        let n_obj = self.len();
        for (link, (body, pose)) in robot.links.iter().zip(poses).enumerate() {
            if body.is_empty() {
                continue;
            }
            let part = |i: usize| margins.part(robot.part_index(link, i));
            let widest = (0..body.parts.len()).map(part).fold(0.0, f64::max);
            for (object, obstacle) in self.bodies.iter().enumerate() {
                if self
                    .mask
                    .get(link * n_obj + object)
                    .copied()
                    .unwrap_or(false)
                {
                    continue;
                }
                if body.hits_each(pose, obstacle, &identity, widest, part) {
                    return Some((link, object));
                }
            }
        }
        // A link with geometry but no pose cannot be shown free.
        let missing = (poses.len()..robot.len()).find(|&l| robot.has_geometry(l));
        missing.filter(|_| n_obj > 0).map(|l| (l, 0))
    }
}
