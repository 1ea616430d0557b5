//! Static transforms (`/tf_static`) as a tree of frames, and the pose of one frame in another
//! composed along it — how a camera's pose is read from the ROS graph instead of the cell file.
//!
//! Each `geometry_msgs/TransformStamped` gives the child frame in its parent
//! (`header.frame_id`): `p_parent = R · p_child + t`. A frame has at most one parent; a later
//! transform for the same child replaces the earlier one (static broadcasters publish all
//! their transforms again). Frame names are compared without a leading `/`, as tf2 does.
//! [`StaticTransforms::pose`] finds the frames' nearest common ancestor and composes both
//! chains, so `world` need not be the root.
//!
//! A transform with a non-finite entry, or a quaternion whose squared norm is off 1 by more
//! than tf2's 1e-2, is refused (it would make a camera look anywhere); a refusal removes the
//! frame's earlier transform and is named when a lookup needs that frame.

use std::collections::HashMap;

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use thiserror::Error;

use crate::msgs::{self, Header, TfMessage, Time, Transform, TransformStamped};

/// Why one frame's pose could not be composed.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum TfError {
    /// No chain of transforms joins the two frames (yet).
    #[error(
        "no transform chain from '{world}' to '{frame}' (the chain from '{frame}' ends at '{root}'{refused})"
    )]
    Unconnected {
        /// The frame asked for.
        frame: String,
        /// The frame it was asked in.
        world: String,
        /// Where the frame's chain of parents ends.
        root: String,
        /// Why a transform that would have continued the chain was refused, if one was.
        refused: String,
    },
    /// No transform names the frame as its child (none has come yet).
    #[error(
        "no transform to '{frame}' (none has it as child frame), so none from '{world}'{refused}"
    )]
    NoParent {
        /// The frame asked for.
        frame: String,
        /// The frame it was asked in.
        world: String,
        /// Why its transform was refused, if it was.
        refused: String,
    },
    /// The parents of a frame lead back to it.
    #[error("the transforms above '{frame}' form a cycle")]
    Cycle {
        /// The frame.
        frame: String,
    },
}

/// How far a frame on `/tf_static` may be from where the cell puts it, metres and degrees
/// ([`StaticTransforms::compare`]).
pub const PLACEMENT_TOLERANCE: (f64, f64) = (0.005, 0.5);

/// A frame on `/tf_static` against where the cell puts it.
#[derive(Clone, Debug, PartialEq)]
pub enum Placement {
    /// The frame is not joined to the world frame on `/tf_static` (not there, or under
    /// another root): nothing to compare.
    Absent,
    /// The frame's chain is there but cannot be used: a transform on it was refused, or it
    /// is a cycle.
    Unplaced(TfError),
    /// Within [`PLACEMENT_TOLERANCE`].
    Agrees {
        /// Distance, millimetres.
        mm: f64,
        /// Rotation angle, degrees.
        deg: f64,
    },
    /// Beyond [`PLACEMENT_TOLERANCE`].
    Disagrees {
        /// Distance, millimetres.
        mm: f64,
        /// Rotation angle, degrees.
        deg: f64,
    },
}

/// A frame's pose and the chain it was composed along.
#[derive(Clone, Debug, PartialEq)]
pub struct FramePose {
    /// `world_from_frame`: maps frame coordinates into the world frame.
    pub pose: Isometry3<f64>,
    /// The frames passed, from the frame itself up to the common ancestor and down to the
    /// world frame.
    pub chain: Vec<String>,
}

/// The static transforms received so far.
#[derive(Clone, Debug, Default)]
pub struct StaticTransforms {
    /// child → (parent, parent_from_child).
    parents: HashMap<String, (String, Isometry3<f64>)>,
    /// child → why its latest transform was refused.
    refused: HashMap<String, String>,
}

/// How far from 1 a quaternion's squared norm may be (tf2's own bound).
pub const QUATERNION_TOLERANCE: f64 = 1e-2;

/// A tf frame name as tf2 compares it: without a leading `/`.
pub fn frame_name(s: &str) -> &str {
    s.strip_prefix('/').unwrap_or(s)
}

/// The transform putting `child` at `parent_from_child` in `parent` (stamped zero, as static
/// transforms may be).
pub fn transform_stamped(
    parent: &str,
    child: &str,
    parent_from_child: &Isometry3<f64>,
) -> TransformStamped {
    let t = parent_from_child.translation.vector;
    let q = parent_from_child.rotation.coords;
    TransformStamped {
        header: Header::new(Time::ZERO, parent),
        child_frame_id: child.into(),
        transform: Transform {
            translation: msgs::Vector3 {
                x: t.x,
                y: t.y,
                z: t.z,
            },
            rotation: msgs::Quaternion {
                x: q[0],
                y: q[1],
                z: q[2],
                w: q[3],
            },
        },
    }
}

/// `parent_from_child` of one transform, or why it cannot be used.
fn isometry(t: &TransformStamped) -> Result<Isometry3<f64>, String> {
    let v = t.transform.translation;
    let q = t.transform.rotation;
    let entries = [v.x, v.y, v.z, q.x, q.y, q.z, q.w];
    if entries.iter().any(|x| !x.is_finite()) {
        return Err(format!("non-finite entry in {entries:?}"));
    }
    // As tf2: a quaternion whose squared norm is off 1 by more than 1e-2 is not a rotation
    // someone meant (angles pasted into it, say); a nearly unit one is normalised.
    let n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    if (n2 - 1.0).abs() > QUATERNION_TOLERANCE {
        return Err(format!(
            "rotation quaternion not normalised (squared norm {n2}, tf2 takes 1 ± {QUATERNION_TOLERANCE})"
        ));
    }
    let rotation = UnitQuaternion::from_quaternion(Quaternion::new(q.w, q.x, q.y, q.z));
    Ok(Isometry3::from_parts(
        Translation3::from(Vector3::new(v.x, v.y, v.z)),
        rotation,
    ))
}

impl StaticTransforms {
    /// No transforms.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds every transform of `msg` (a later one for the same child replaces the earlier).
    /// Returns one line per transform refused or replacing a different one.
    pub fn add(&mut self, msg: &TfMessage) -> Vec<String> {
        let mut lines = Vec::new();
        for t in &msg.transforms {
            let child = frame_name(&t.child_frame_id).to_string();
            let parent = frame_name(&t.header.frame_id).to_string();
            let problem = if child.is_empty() || parent.is_empty() {
                Err("empty frame name".to_string())
            } else if child == parent {
                Err("a frame cannot be its own parent".to_string())
            } else {
                isometry(t)
            };
            match problem {
                Ok(iso) => {
                    self.refused.remove(&child);
                    if let Some((was_parent, was)) = self.parents.get(&child)
                        && (was_parent != &parent || *was != iso)
                    {
                        let d = was.inverse() * iso;
                        lines.push(format!(
                            "/tf_static: transform '{parent}' → '{child}' replaces the earlier \
                             '{was_parent}' → '{child}' ({:.1} mm, {:.2}° from it)",
                            d.translation.vector.norm() * 1e3,
                            d.rotation.angle().to_degrees()
                        ));
                    }
                    self.parents.insert(child, (parent, iso));
                }
                Err(why) => {
                    lines.push(format!(
                        "/tf_static: transform '{parent}' → '{child}' refused: {why}"
                    ));
                    self.parents.remove(&child);
                    self.refused.insert(child, why);
                }
            }
        }
        lines
    }

    /// Where `/tf_static` puts `frame` in `world` against `cell` (`world_from_frame` as the
    /// cell has it): the robot's root link, say, whose placement must agree with the
    /// cameras' for the checker to judge the robot where it is.
    pub fn compare(&self, world: &str, frame: &str, cell: &Isometry3<f64>) -> Placement {
        let found = match self.pose(world, frame) {
            Ok(found) => found,
            Err(
                TfError::NoParent { ref refused, .. } | TfError::Unconnected { ref refused, .. },
            ) if refused.is_empty() => return Placement::Absent,
            Err(e) => return Placement::Unplaced(e),
        };
        let d = cell.inverse() * found.pose;
        let (mm, deg) = (
            d.translation.vector.norm() * 1e3,
            d.rotation.angle().to_degrees(),
        );
        if mm > PLACEMENT_TOLERANCE.0 * 1e3 || deg > PLACEMENT_TOLERANCE.1 {
            Placement::Disagrees { mm, deg }
        } else {
            Placement::Agrees { mm, deg }
        }
    }

    /// `frame` and its ancestors, each with `ancestor_from_frame`, nearest first.
    fn ancestors(&self, frame: &str) -> Result<Vec<(String, Isometry3<f64>)>, TfError> {
        let mut out = vec![(frame.to_string(), Isometry3::identity())];
        let mut at = frame.to_string();
        let mut acc = Isometry3::identity();
        while let Some((parent, parent_from_at)) = self.parents.get(&at) {
            if out.len() > self.parents.len() {
                return Err(TfError::Cycle {
                    frame: frame.to_string(),
                });
            }
            acc = parent_from_at * acc;
            at = parent.clone();
            out.push((at.clone(), acc));
        }
        Ok(out)
    }

    /// The pose of `frame` in `world` (`world_from_frame`), composed through their nearest
    /// common ancestor.
    ///
    /// # Errors
    ///
    /// The frames are not joined by the transforms received, or a chain is a cycle.
    pub fn pose(&self, world: &str, frame: &str) -> Result<FramePose, TfError> {
        let world = frame_name(world);
        let frame = frame_name(frame);
        let up_world = self.ancestors(world)?;
        let up_frame = self.ancestors(frame)?;
        for (k, (a, a_from_frame)) in up_frame.iter().enumerate() {
            if let Some(j) = up_world.iter().position(|(w, _)| w == a) {
                let a_from_world = up_world[j].1;
                let mut chain: Vec<String> =
                    up_frame[..=k].iter().map(|(n, _)| n.clone()).collect();
                chain.extend(up_world[..j].iter().rev().map(|(n, _)| n.clone()));
                return Ok(FramePose {
                    pose: a_from_world.inverse() * a_from_frame,
                    chain,
                });
            }
        }
        let root = up_frame
            .last()
            .map_or_else(|| frame.to_string(), |(n, _)| n.clone());
        let refused = [&root, &world.to_string()]
            .iter()
            .find_map(|f| {
                self.refused
                    .get(*f)
                    .map(|why| format!("; its transform was refused: {why}"))
            })
            .unwrap_or_default();
        if root == frame {
            return Err(TfError::NoParent {
                frame: frame.to_string(),
                world: world.to_string(),
                refused,
            });
        }
        Err(TfError::Unconnected {
            frame: frame.to_string(),
            world: world.to_string(),
            root,
            refused,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msgs::{Header, Quaternion as Q, Time, Transform, Vector3 as V};
    use nalgebra::Point3;

    fn t(parent: &str, child: &str, xyz: [f64; 3], q: [f64; 4]) -> TransformStamped {
        TransformStamped {
            header: Header::new(Time::ZERO, parent),
            child_frame_id: child.into(),
            transform: Transform {
                translation: V {
                    x: xyz[0],
                    y: xyz[1],
                    z: xyz[2],
                },
                rotation: Q {
                    x: q[0],
                    y: q[1],
                    z: q[2],
                    w: q[3],
                },
            },
        }
    }

    fn msg(ts: Vec<TransformStamped>) -> TfMessage {
        TfMessage { transforms: ts }
    }

    const QZ90: [f64; 4] = [
        0.0,
        0.0,
        std::f64::consts::FRAC_1_SQRT_2,
        std::f64::consts::FRAC_1_SQRT_2,
    ];
    const ID: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

    #[test]
    fn a_chain_composes_child_in_parent() {
        let mut tf = StaticTransforms::new();
        // rig 1 m along world x, turned 90° about z; the camera 0.5 m along the rig's x.
        assert!(
            tf.add(&msg(vec![
                t("world", "rig", [1.0, 0.0, 0.0], QZ90),
                t("/rig", "cam", [0.5, 0.0, 0.0], ID),
            ]))
            .is_empty()
        );
        let p = tf.pose("world", "cam").unwrap();
        let origin = p.pose * Point3::origin();
        assert!(
            (origin - Point3::new(1.0, 0.5, 0.0)).norm() < 1e-12,
            "{origin}"
        );
        let x = p.pose * Vector3::x();
        assert!((x - Vector3::y()).norm() < 1e-12);
        assert_eq!(p.chain, ["cam", "rig", "world"]);
    }

    #[test]
    fn world_need_not_be_the_root() {
        let mut tf = StaticTransforms::new();
        tf.add(&msg(vec![
            t("base", "world", [0.0, 0.0, 1.0], ID),
            t("base", "cam", [2.0, 0.0, 0.0], QZ90),
        ]));
        let p = tf.pose("/world", "cam").unwrap();
        let origin = p.pose * Point3::origin();
        assert!(
            (origin - Point3::new(2.0, 0.0, -1.0)).norm() < 1e-12,
            "{origin}"
        );
        assert_eq!(p.chain, ["cam", "base", "world"]);
        // The world frame itself.
        assert_eq!(
            tf.pose("world", "world").unwrap().pose,
            Isometry3::identity()
        );
    }

    #[test]
    fn a_later_transform_replaces_and_nearly_unit_quaternions_are_normalised() {
        let mut tf = StaticTransforms::new();
        tf.add(&msg(vec![t("world", "cam", [1.0, 0.0, 0.0], ID)]));
        let s = 1.004 * std::f64::consts::FRAC_1_SQRT_2;
        let nearly = t("world", "cam", [3.0, 0.0, 0.0], [0.0, 0.0, s, s]);
        let lines = tf.add(&msg(vec![nearly.clone()]));
        assert!(
            lines[0].contains("replaces") && lines[0].contains("2000.0 mm"),
            "{lines:?}"
        );
        // The same again says nothing.
        assert!(tf.add(&msg(vec![nearly])).is_empty());
        let p = tf.pose("world", "cam").unwrap();
        assert!((p.pose * Point3::origin() - Point3::new(3.0, 0.0, 0.0)).norm() < 1e-12);
        assert!((p.pose * Vector3::x() - Vector3::y()).norm() < 1e-12);
        // Angles pasted into a quaternion: refused, and the earlier transform goes with it.
        let pasted = [0.1, 0.2, 0.3, 0.0];
        let lines = tf.add(&msg(vec![t("world", "cam", [3.0, 0.0, 0.0], pasted)]));
        assert!(lines[0].contains("not normalised"), "{lines:?}");
        let e = tf.pose("world", "cam").unwrap_err().to_string();
        assert!(
            e.contains("refused: rotation quaternion not normalised"),
            "{e}"
        );
    }

    #[test]
    fn a_rotated_world_under_a_common_root_composes_in_the_right_order() {
        // base → world turned 90° about x and shifted; base → cam turned about z and shifted.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let mut tf = StaticTransforms::new();
        tf.add(&msg(vec![
            t("base", "world", [0.5, 1.0, 2.0], [h, 0.0, 0.0, h]),
            t("base", "cam", [2.0, -1.0, 0.5], QZ90),
        ]));
        let p = tf.pose("world", "cam").unwrap();
        let base_from_world = Isometry3::from_parts(
            Translation3::new(0.5, 1.0, 2.0),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
        );
        let base_from_cam = Isometry3::from_parts(
            Translation3::new(2.0, -1.0, 0.5),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
        );
        // A point of the camera frame, mapped both ways into the world.
        let x = Point3::new(0.3, -0.7, 1.9);
        let want = base_from_world.inverse() * (base_from_cam * x);
        assert!(
            (p.pose * x - want).norm() < 1e-12,
            "{} vs {want}",
            p.pose * x
        );
    }

    #[test]
    fn missing_refused_and_cyclic_frames_are_errors() {
        let mut tf = StaticTransforms::new();
        assert_eq!(
            tf.pose("world", "cam").unwrap_err(),
            TfError::NoParent {
                frame: "cam".into(),
                world: "world".into(),
                refused: String::new()
            }
        );
        tf.add(&msg(vec![t("rig", "cam", [0.0; 3], ID)]));
        let e = tf.pose("world", "cam").unwrap_err().to_string();
        assert!(e.contains("ends at 'rig'"), "{e}");
        let lines = tf.add(&msg(vec![t("world", "rig", [f64::NAN, 0.0, 0.0], ID)]));
        assert_eq!(lines.len(), 1, "{lines:?}");
        let e = tf.pose("world", "cam").unwrap_err().to_string();
        assert!(e.contains("refused: non-finite"), "{e}");
        let lines = tf.add(&msg(vec![t("world", "rig", [0.0; 3], [0.0; 4])]));
        assert!(lines[0].contains("not normalised"), "{lines:?}");
        // A good transform afterwards is taken.
        tf.add(&msg(vec![t("world", "rig", [0.0; 3], ID)]));
        assert!(tf.pose("world", "cam").is_ok());
        // a → b → a.
        tf.add(&msg(vec![
            t("b", "a", [0.0; 3], ID),
            t("a", "b", [0.0; 3], ID),
        ]));
        assert_eq!(
            tf.pose("world", "a").unwrap_err(),
            TfError::Cycle { frame: "a".into() }
        );
        assert!(!tf.add(&msg(vec![t("c", "c", [0.0; 3], ID)])).is_empty());
    }

    #[test]
    fn a_frame_is_compared_with_where_the_cell_puts_it() {
        let mut tf = StaticTransforms::new();
        tf.add(&msg(vec![t("world", "base_link", [-0.2, 0.0, 0.6], QZ90)]));
        let cell = Isometry3::from_parts(
            Translation3::new(-0.2, 0.0, 0.6),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
        );
        assert!(matches!(
            tf.compare("world", "base_link", &cell),
            Placement::Agrees { mm, deg } if mm < 1e-9 && deg < 1e-6
        ));
        let off = Isometry3::translation(0.004, 0.0, 0.0) * cell;
        assert!(matches!(
            tf.compare("world", "base_link", &off),
            Placement::Agrees { .. }
        ));
        let off = Isometry3::translation(0.006, 0.0, 0.0) * cell;
        assert!(matches!(
            tf.compare("world", "base_link", &off),
            Placement::Disagrees { mm, .. } if (mm - 6.0).abs() < 1e-6
        ));
        let turned =
            cell * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.6f64.to_radians());
        assert!(matches!(
            tf.compare("world", "base_link", &turned),
            Placement::Disagrees { .. }
        ));
        assert_eq!(tf.compare("world", "tool0", &cell), Placement::Absent);
        // Under another root: absent; a refused transform on the chain: unplaced.
        tf.add(&msg(vec![t(
            "base_footprint",
            "base_inertia",
            [0.0; 3],
            ID,
        )]));
        assert_eq!(
            tf.compare("world", "base_inertia", &cell),
            Placement::Absent
        );
        tf.add(&msg(vec![t(
            "world",
            "base_link",
            [0.0; 3],
            [0.1, 0.2, 0.3, 0.0],
        )]));
        assert!(matches!(
            tf.compare("world", "base_link", &cell),
            Placement::Unplaced(TfError::NoParent { .. })
        ));
    }
}
