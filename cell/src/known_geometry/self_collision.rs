//! Self-collision of the robot's links, with the pair exclusions of MoveIt's setup assistant.
//!
//! Checked pairs are all pairs of links that both have collision geometry, except:
//!
//! * [`DisableReason::Adjacent`] — parent and child through one joint; links connected only
//!   through fixed joints (or movable joints outside the configuration, which are held) form
//!   one rigid body, and two rigid bodies joined by one moving joint are adjacent as a whole.
//!   Rigid bodies without geometry are looked through: a body's geometric neighbour is its
//!   nearest ancestor body with geometry;
//! * [`DisableReason::Rigid`] — two links of the same rigid body (not parent and child);
//! * [`DisableReason::User`] — pairs named by the caller;
//! * [`DisableReason::AlwaysColliding`] — pairs intersecting in every one of the random
//!   configurations of a [`ContactSampling`].

use argus_checker::RobotModel;
use argus_checker::robot::JointKind;
use nalgebra::Isometry3;

use super::bodies::{Margins, RobotBodies};
use super::sampling::{ContactSampling, with_scratch};
use crate::error::{CellError, Result};

/// Why a pair of links is not checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DisableReason {
    /// Parent and child through one joint (rigid bodies counted as one link).
    Adjacent,
    /// Both links belong to one rigid body (connected through fixed or held joints).
    Rigid,
    /// They intersect in every sampled configuration.
    AlwaysColliding,
    /// Disabled by the caller.
    User,
}

/// A pair that is not checked, with the reason. `a < b` (link indices).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DisabledPair {
    /// Index of the first link in [`RobotModel::links`].
    pub a: usize,
    /// Index of the second link.
    pub b: usize,
    /// Name of the first link.
    pub a_name: String,
    /// Name of the second link.
    pub b_name: String,
    /// Why the pair is not checked.
    pub reason: DisableReason,
}

/// Exact self-collision test of a robot's collision geometry (see the module docs for which
/// pairs are checked). `Sync`; checks allocate nothing.
#[derive(Debug, Clone)]
pub struct SelfCollision {
    bodies: RobotBodies,
    checked: Vec<(usize, usize)>,
    disabled: Vec<DisabledPair>,
}

impl SelfCollision {
    /// Self-collision of `robot` with the default [`ContactSampling`] (1000 configurations,
    /// seed 0); `disabled` names further pairs to skip.
    ///
    /// # Errors
    /// [`CellError::UnknownLink`] for a name in `disabled` that is not a link,
    /// [`CellError::InvalidGeometry`] for geometry that cannot be converted.
    pub fn new(robot: &RobotModel, disabled: &[(String, String)]) -> Result<Self> {
        Self::with_sampling(robot, disabled, &ContactSampling::default())
    }

    /// As [`SelfCollision::new`], with the given always-colliding analysis.
    pub fn with_sampling(
        robot: &RobotModel,
        disabled: &[(String, String)],
        sampling: &ContactSampling,
    ) -> Result<Self> {
        sampling.validate()?;
        let bodies = RobotBodies::new(robot)?;
        let user = resolve_user_pairs(robot, disabled)?;
        let structural = structural_reasons(robot, &bodies);
        let n = bodies.len();
        let mut candidates = Vec::new();
        let mut reasons: Vec<(usize, usize, DisableReason)> = Vec::new();
        for a in 0..n {
            for b in a + 1..n {
                if !bodies.has_geometry(a) || !bodies.has_geometry(b) {
                    continue;
                }
                if let Some(reason) = structural(a, b) {
                    reasons.push((a, b, reason));
                } else if user.contains(&(a, b)) {
                    reasons.push((a, b, DisableReason::User));
                } else {
                    candidates.push((a, b));
                }
            }
        }
        // Always colliding: keep the candidates that intersect in every sample.
        let always = sampling.always_hit(
            robot,
            &candidates,
            |&(a, b)| robot.link_is_fixed(a) && robot.link_is_fixed(b),
            |poses, &(a, b)| bodies.links[a].hits(&poses[a], &bodies.links[b], &poses[b], 0.0),
        );
        candidates.retain(|p| !always.contains(p));
        reasons.extend(
            always
                .iter()
                .map(|&(a, b)| (a, b, DisableReason::AlwaysColliding)),
        );
        reasons.sort_by_key(|&(a, b, _)| (a, b));
        let disabled = reasons
            .into_iter()
            .map(|(a, b, reason)| DisabledPair {
                a,
                b,
                a_name: bodies.link_name(a).to_string(),
                b_name: bodies.link_name(b).to_string(),
                reason,
            })
            .collect();
        Ok(Self {
            bodies,
            checked: candidates,
            disabled,
        })
    }

    /// The link pairs `(a, b)`, `a < b`, that are checked, in checking order.
    pub fn checked_pairs(&self) -> &[(usize, usize)] {
        &self.checked
    }

    /// The pairs of links with geometry that are not checked, with reasons, sorted by indices.
    /// Pairs involving a link without collision geometry are never checked and not listed.
    pub fn disabled_pairs(&self) -> &[DisabledPair] {
        &self.disabled
    }

    /// The robot's collision geometry as converted for these checks.
    pub fn bodies(&self) -> &RobotBodies {
        &self.bodies
    }

    /// The first checked pair that intersects with the links at world-from-link `poses`
    /// (from [`RobotModel::link_poses`]), or `None` if the robot is free of itself.
    /// Too few poses count as a collision of the first pair that lacks one.
    pub fn colliding_pair(&self, poses: &[Isometry3<f64>]) -> Option<(usize, usize)> {
        self.colliding_pair_within(poses, 0.0)
    }

    /// As [`SelfCollision::colliding_pair`], but a pair also counts as colliding when its
    /// links come within `margin` of each other (both links grown by `margin / 2`).
    pub fn colliding_pair_within(
        &self,
        poses: &[Isometry3<f64>],
        margin: f64,
    ) -> Option<(usize, usize)> {
        self.colliding_pair_with(poses, Margins::Uniform(margin))
    }

    /// As [`SelfCollision::colliding_pair_within`], with the pair's margin from `margins`.
    pub(crate) fn colliding_pair_with(
        &self,
        poses: &[Isometry3<f64>],
        margins: Margins<'_>,
    ) -> Option<(usize, usize)> {
        self.checked
            .iter()
            .enumerate()
            .find(|&(i, &(a, b))| match (poses.get(a), poses.get(b)) {
                (Some(pa), Some(pb)) => {
                    self.bodies.links[a].hits(pa, &self.bodies.links[b], pb, margins.pair(i))
                }
                _ => true,
            })
            .map(|(_, &pair)| pair)
    }

    /// Whether `robot` (the model this checker was built from) at configuration `q` is free
    /// of self-collision. Joint limits are not checked; a `q` of the wrong length is not free.
    pub fn is_free(&self, robot: &RobotModel, q: &[f64]) -> bool {
        if q.len() != robot.dof() {
            return false;
        }
        with_scratch(|s| {
            robot.link_poses(q, &mut s.poses);
            self.colliding_pair(&s.poses).is_none()
        })
    }
}

/// Resolves user pairs by name into sorted index pairs.
fn resolve_user_pairs(
    robot: &RobotModel,
    pairs: &[(String, String)],
) -> Result<Vec<(usize, usize)>> {
    let index = |name: &str| {
        robot
            .link_index(name)
            .ok_or_else(|| CellError::UnknownLink {
                name: name.to_string(),
            })
    };
    pairs
        .iter()
        .map(|(a, b)| {
            let (a, b) = (index(a)?, index(b)?);
            Ok((a.min(b), a.max(b)))
        })
        .collect()
}

/// Whether joint `j` moves with the configuration: active, or mimicking (through any chain)
/// an active joint.
fn is_driven(robot: &RobotModel, j: usize) -> bool {
    let joints = robot.joints();
    let mut current = j;
    for _ in 0..=joints.len() {
        let joint = &joints[current];
        if joint.kind == JointKind::Fixed {
            return false;
        }
        if robot.active_joint_indices().contains(&current) {
            return true;
        }
        match joint.mimic {
            Some(m) if m.multiplier != 0.0 && m.joint < joints.len() => current = m.joint,
            _ => return false,
        }
    }
    false
}

/// The structural reason (adjacent or rigid) to skip a pair of links, if any.
fn structural_reasons(
    robot: &RobotModel,
    bodies: &RobotBodies,
) -> impl Fn(usize, usize) -> Option<DisableReason> + use<> {
    let links = robot.links();
    let joints = robot.joints();
    let parent_link = |i: usize| links[i].parent_joint.map(|j| joints[j].parent_link);
    // Rigid groups: links are topologically ordered, so a parent's group is known first.
    let mut group: Vec<usize> = (0..links.len()).collect();
    for (i, link) in links.iter().enumerate() {
        if let Some(j) = link.parent_joint.filter(|&j| !is_driven(robot, j)) {
            group[i] = group[joints[j].parent_link];
        }
    }
    let mut group_geometry = vec![false; links.len()];
    for (i, &g) in group.iter().enumerate() {
        group_geometry[g] |= bodies.has_geometry(i);
    }
    // Per group (its root link's index), the nearest ancestor group with geometry.
    let mut neighbour: Vec<Option<usize>> = vec![None; links.len()];
    for (g, slot) in neighbour.iter_mut().enumerate() {
        if group[g] != g {
            continue;
        }
        let mut up = parent_link(g).map(|p| group[p]);
        while let Some(p) = up {
            if group_geometry[p] {
                break;
            }
            up = parent_link(p).map(|pp| group[pp]);
        }
        *slot = up;
    }
    let parent: Vec<Option<usize>> = (0..links.len()).map(parent_link).collect();
    move |a: usize, b: usize| {
        let (ga, gb) = (group[a], group[b]);
        if parent[a] == Some(b) || parent[b] == Some(a) {
            Some(DisableReason::Adjacent)
        } else if ga == gb {
            Some(DisableReason::Rigid)
        } else if neighbour[ga] == Some(gb) || neighbour[gb] == Some(ga) {
            Some(DisableReason::Adjacent)
        } else {
            None
        }
    }
}
