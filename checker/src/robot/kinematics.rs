//! Forward kinematics and configuration-independent speed bounds.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use super::model::{GeometrySource, Joint, JointKind, LIMIT_SLACK, RobotModel, link_shapes};
use crate::geometry::{ConvexPiece, PlacedShape};

/// Parent-link-from-child-link transform of `joint` at `value`: `origin * motion(value)`.
#[inline]
pub(crate) fn joint_transform(joint: &Joint, value: f64) -> Isometry3<f64> {
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => {
            joint.origin * UnitQuaternion::from_axis_angle(&joint.axis, value)
        }
        JointKind::Prismatic => joint.origin * Translation3::from(joint.axis.into_inner() * value),
        JointKind::Fixed => joint.origin,
    }
}

impl RobotModel {
    /// World-from-link poses of every link for configuration `q` (index = [`RobotModel::links`]
    /// index). `out` is resized only when its length differs, so repeated calls with the same
    /// vector do not allocate. Joints outside the configuration are held, mimic joints follow
    /// their drivers. `q` should have been checked by [`RobotModel::validate_config`].
    pub fn link_poses(&self, q: &[f64], out: &mut Vec<Isometry3<f64>>) {
        debug_assert_eq!(q.len(), self.dof(), "configuration length");
        if out.len() != self.links.len() {
            out.resize(self.links.len(), Isometry3::identity());
        }
        out[0] = self.base;
        for (i, link) in self.links.iter().enumerate().skip(1) {
            if let Some(j) = link.parent_joint {
                let joint = &self.joints[j];
                out[i] = out[joint.parent_link] * joint_transform(joint, self.rules[j].value(q));
            }
        }
    }

    /// Per configuration index `k`, a bound `r_k` (independent of the configuration) such
    /// that along any linear joint-space motion every point of the `source` geometry
    /// (attached shapes included) moves with speed at most `Σ_k |dq_k/dt| r_k`; hence a
    /// straight step `Δq` moves every point by at most `Σ_k |Δq_k| r_k`.
    ///
    /// Derivation: a point `p` on link `L` has velocity `Σ_j c_j q̇_k (ω_j × (p - o_j))` over
    /// the rotational joints `j` on the chain root → `L` driven by `k` (`c_j` = 1, or the
    /// composed mimic multiplier), plus `Σ_j c_j q̇_k a_j` over the prismatic ones. So
    /// `r_k = max over shapes of Σ_j |c_j| d_j`, with `d_j = 1` for prismatic `j` and, for
    /// rotational `j`, `d_j` an upper bound on `|p - o_j|` (`o_j` the joint origin, on the
    /// axis) by the triangle inequality along the chain: the norms of the joint-origin
    /// translations between `j` and `L`, plus each prismatic joint's largest travel (from the
    /// limits of the configuration value driving it, or its held value), plus the shape's
    /// bound from the link origin: `|origin.translation| + bounding_radius()`, raised if
    /// needed to cover the vertices of its [`ConvexPiece`]s (which circumscribe the shape).
    /// Geometry upstream of a joint does not move with it. A prismatic mimic driven by an
    /// unbounded (continuous) joint makes the bound infinite.
    pub fn motion_bounds(&self, source: GeometrySource) -> Vec<f64> {
        let mut bounds = vec![0.0; self.dof()];
        for link in self.link_motion_bounds(source) {
            for (b, l) in bounds.iter_mut().zip(link) {
                *b = larger_bound(*b, l);
            }
        }
        bounds
    }

    /// [`RobotModel::motion_bounds`] link by link: per link (index of
    /// [`RobotModel::links`]), per configuration index `k`, `r_{L,k}` such that a straight
    /// step `Δq` moves every point of link L's `source` geometry by at most
    /// `Σ_k |Δq_k| r_{L,k}` (all zeros for a link without such geometry). Links near the base
    /// move less than the hand: per-link margins certify their motions sooner.
    pub fn link_motion_bounds(&self, source: GeometrySource) -> Vec<Vec<f64>> {
        let n = self.dof();
        self.shape_motion_bounds(source)
            .into_iter()
            .map(|shapes| {
                let mut bounds = vec![0.0; n];
                for shape in shapes {
                    for (b, s) in bounds.iter_mut().zip(shape) {
                        *b = larger_bound(*b, s);
                    }
                }
                bounds
            })
            .collect()
    }

    /// [`RobotModel::link_motion_bounds`] shape by shape: per link, per `source` shape of it
    /// (in [`RobotModel::shapes`] order), per configuration index `k`, `r_{S,k}` such that a
    /// straight step `Δq` moves every point of shape S by at most `Σ_k |Δq_k| r_{S,k}`. A
    /// shape near a joint's axis moves less than the link's far end: a check with a margin
    /// per shape certifies its motions sooner.
    pub fn shape_motion_bounds(&self, source: GeometrySource) -> Vec<Vec<Vec<f64>>> {
        (0..self.links.len())
            .map(|li| {
                let shapes = link_shapes(&self.links[li], source);
                if shapes.is_empty() {
                    return Vec::new();
                }
                let levers = self.link_levers(li);
                shapes
                    .iter()
                    .map(|shape| shape_levers(&levers, shape))
                    .collect()
            })
            .collect()
    }

    /// [`RobotModel::shape_motion_bounds`] of one shape placed on link `link` (any shape
    /// carried by it, e.g. one of its own read from [`RobotModel::shapes`]).
    pub fn shape_motion_bound(&self, link: usize, shape: &PlacedShape) -> Vec<f64> {
        shape_levers(&self.link_levers(link), shape)
    }

    /// Lever arms of link `link`: per configuration index `k`, `(a_k, b_k)` such that along
    /// any linear joint-space motion every point within distance `ρ` of the link's origin
    /// moves with speed at most `Σ_k |dq_k/dt| (a_k + b_k ρ)`, whatever the configuration
    /// (the chain argument of [`RobotModel::motion_bounds`], for one link).
    pub fn link_levers(&self, link: usize) -> Vec<(f64, f64)> {
        self.levers_below(link, None)
    }

    /// [`RobotModel::link_levers`] relative to the frame of `ancestor` (a link on the chain
    /// from the root to `link`, or `None`: the world): only the joints between them count.
    fn levers_below(&self, link: usize, ancestor: Option<usize>) -> Vec<(f64, f64)> {
        let mut levers = vec![(0.0, 0.0); self.dof()];
        // Distance bound from the current joint's child-link origin to `link`'s origin.
        let mut dist = 0.0;
        let mut current = link;
        while Some(current) != ancestor {
            let Some(j) = self.links[current].parent_joint else {
                break;
            };
            let joint = &self.joints[j];
            let rule = &self.rules[j];
            // A joint driven with multiplier 0 never moves (and 0 · ∞ must not become NaN).
            if let Some(k) = rule.config.filter(|_| rule.coeff != 0.0) {
                let c = rule.coeff.abs();
                match joint.kind {
                    JointKind::Revolute | JointKind::Continuous => {
                        levers[k].0 += c * dist;
                        levers[k].1 += c;
                    }
                    JointKind::Prismatic => levers[k].0 += c,
                    JointKind::Fixed => {}
                }
            }
            dist += joint.origin.translation.vector.norm();
            if joint.kind == JointKind::Prismatic {
                dist += self.max_travel(j);
            }
            current = joint.parent_link;
        }
        levers
    }

    /// Per configuration index `k`, `r_k` such that over a straight step `Δq` the distance
    /// between any point of link `a`'s `source` geometry and any point of link `b`'s changes
    /// by at most `Σ_k |Δq_k| r_k`. Only the joints between the two links and their nearest
    /// common ancestor count (the chain argument of [`RobotModel::motion_bounds`] in that
    /// ancestor's frame, which moves both links alike): two links of the wrist move little
    /// relative to each other when the shoulder swings them both.
    pub fn pair_motion_bounds(&self, a: usize, b: usize, source: GeometrySource) -> Vec<f64> {
        self.pairs_motion_bounds(&[(a, b)], source)
            .pop()
            .unwrap_or_default()
    }

    /// [`RobotModel::pair_motion_bounds`] of every pair in `pairs`, in order (each link's
    /// shapes bounded once).
    pub fn pairs_motion_bounds(
        &self,
        pairs: &[(usize, usize)],
        source: GeometrySource,
    ) -> Vec<Vec<f64>> {
        let mut radii: Vec<Option<Vec<f64>>> = vec![None; self.links.len()];
        let mut radii_of = |link: usize| -> Vec<f64> {
            radii[link]
                .get_or_insert_with(|| {
                    link_shapes(&self.links[link], source)
                        .iter()
                        .map(shape_bound)
                        .collect()
                })
                .clone()
        };
        pairs
            .iter()
            .map(|&(a, b)| {
                let mut above_a = vec![false; self.links.len()];
                let mut l = Some(a);
                while let Some(i) = l {
                    above_a[i] = true;
                    l = self.links[i]
                        .parent_joint
                        .map(|j| self.joints[j].parent_link);
                }
                let mut common = Some(b);
                while let Some(i) = common.filter(|&i| !above_a[i]) {
                    common = self.links[i]
                        .parent_joint
                        .map(|j| self.joints[j].parent_link);
                }
                let mut bounds = vec![0.0; self.dof()];
                for link in [a, b] {
                    let levers = self.levers_below(link, common);
                    let mut own = vec![0.0f64; self.dof()];
                    for r in radii_of(link) {
                        for (o, (fixed, per_radius)) in own.iter_mut().zip(&levers) {
                            *o = larger_bound(*o, fixed + per_radius * r);
                        }
                    }
                    for (b, o) in bounds.iter_mut().zip(own) {
                        *b += o;
                    }
                }
                bounds
            })
            .collect()
    }

    /// Largest |value| joint `j` can take (with the validation slack on its driver).
    fn max_travel(&self, j: usize) -> f64 {
        let rule = &self.rules[j];
        match rule.config {
            None => rule.value(&[]).abs(),
            Some(k) => {
                let l = &self.active_joint(k).limits;
                let at = |x: f64| (rule.coeff * x + rule.offset).abs();
                f64::max(at(l.lower - LIMIT_SLACK), at(l.upper + LIMIT_SLACK))
            }
        }
    }
}

/// Per configuration index, `a_k + b_k ρ_S` for a shape S of a link with lever arms `levers`
/// (`ρ_S`: [`shape_bound`]).
fn shape_levers(levers: &[(f64, f64)], shape: &PlacedShape) -> Vec<f64> {
    let b = shape_bound(shape);
    levers
        .iter()
        .map(|(fixed, per_radius)| fixed + per_radius * b)
        .collect()
}

/// The larger of two travel bounds, a NaN counting as infinite: a bound that is not a number
/// bounds nothing (`f64::max` would drop it and keep the other).
fn larger_bound(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::INFINITY
    } else {
        a.max(b)
    }
}

/// Radius about the link origin containing the shape and its convex pieces.
fn shape_bound(shape: &PlacedShape) -> f64 {
    let analytic = shape.origin.translation.vector.norm() + shape.shape.bounding_radius();
    let pieces = ConvexPiece::from_placed(shape).unwrap_or_default();
    let from_pieces = pieces
        .iter()
        .flat_map(|p| p.vertices.iter())
        .map(|v| v.coords.norm())
        .fold(0.0, f64::max);
    analytic.max(from_pieces) * (1.0 + 1e-12)
}

#[cfg(test)]
#[path = "kinematics_tests.rs"]
mod tests;
