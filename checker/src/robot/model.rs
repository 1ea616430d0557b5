//! The robot model's types: links, joints, load options, and the [`RobotModel`] accessors.

use std::collections::BTreeMap;
use std::path::PathBuf;

use nalgebra::{Isometry3, Unit, Vector3};

use crate::geometry::PlacedShape;
use crate::{CheckerError, Result};

/// Slack allowed when checking configuration values against joint limits.
pub const LIMIT_SLACK: f64 = 1e-9;

/// The kind of motion a joint allows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, within limits.
    Revolute,
    /// Rotation about the axis without limits.
    Continuous,
    /// Translation along the axis, within limits.
    Prismatic,
    /// No motion.
    Fixed,
}

impl JointKind {
    /// Whether the joint moves (everything but [`JointKind::Fixed`]).
    pub fn is_movable(self) -> bool {
        self != JointKind::Fixed
    }

    /// Whether the joint rotates (revolute or continuous).
    pub fn is_rotational(self) -> bool {
        matches!(self, JointKind::Revolute | JointKind::Continuous)
    }
}

/// Joint limits in radians or metres, and the velocity and effort limits from the URDF.
///
/// Continuous joints have `lower = -INFINITY`, `upper = INFINITY`; fixed joints have zeros.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lower position limit.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Velocity limit as given by the URDF.
    pub velocity: f64,
    /// Effort limit as given by the URDF.
    pub effort: f64,
}

/// A joint that copies another one: `value = multiplier * driver + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mimic {
    /// Index of the driving joint in [`RobotModel::joints`].
    pub joint: usize,
    /// Multiplier applied to the driver's value.
    pub multiplier: f64,
    /// Offset added afterwards.
    pub offset: f64,
}

/// One joint of the robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Name from the URDF.
    pub name: String,
    /// Motion type.
    pub kind: JointKind,
    /// Index of the parent link in [`RobotModel::links`].
    pub parent_link: usize,
    /// Index of the child link in [`RobotModel::links`].
    pub child_link: usize,
    /// Parent-link-from-joint transform at value 0.
    pub origin: Isometry3<f64>,
    /// Unit axis of motion in the joint frame (URDF default `1 0 0`).
    pub axis: Unit<Vector3<f64>>,
    /// Position, velocity and effort limits.
    pub limits: JointLimits,
    /// Set when the joint mimics another one (never for fixed joints).
    pub mimic: Option<Mimic>,
}

/// One link with its geometry in the link frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// Name from the URDF.
    pub name: String,
    /// Index in [`RobotModel::joints`] of the joint whose child this link is; `None` for the root.
    pub parent_joint: Option<usize>,
    /// Visual geometry (plus attached shapes).
    pub visual: Vec<PlacedShape>,
    /// Collision geometry (plus attached shapes).
    pub collision: Vec<PlacedShape>,
}

/// Which geometry of the links to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GeometrySource {
    /// The `<visual>` elements (what the cameras see).
    #[default]
    Visual,
    /// The `<collision>` elements.
    Collision,
}

impl GeometrySource {
    /// `"visual"` or `"collision"`, as in URDF and the scenario format.
    pub fn as_str(&self) -> &'static str {
        match self {
            GeometrySource::Visual => "visual",
            GeometrySource::Collision => "collision",
        }
    }

    /// 0 for visual, 1 for collision.
    pub(crate) fn index(&self) -> usize {
        match self {
            GeometrySource::Visual => 0,
            GeometrySource::Collision => 1,
        }
    }

    /// The other kind.
    pub fn other(&self) -> GeometrySource {
        match self {
            GeometrySource::Visual => GeometrySource::Collision,
            GeometrySource::Collision => GeometrySource::Visual,
        }
    }
}

/// Options for loading a URDF.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// Folders of ROS packages by name, for `package://name/...` mesh URIs.
    pub package_dirs: BTreeMap<String, PathBuf>,
    /// The joints of a configuration, in order. `None`: every movable non-mimic joint, in URDF
    /// document order. Movable joints left out are held at 0 clamped into their limits.
    pub joints: Option<Vec<String>>,
    /// World-from-root-link transform.
    pub base: Isometry3<f64>,
    /// The one kind of geometry to load (`None`: both). Mesh files of the other kind are not
    /// opened; its elements are only counted, so that a link described by the other kind
    /// alone is still caught ([`RobotModel::check_geometry`]).
    pub geometry: Option<GeometrySource>,
}

/// How a joint's value follows from a configuration:
/// `coeff * (config.map(|k| q[k]).unwrap_or(held)) + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ValueRule {
    /// Configuration index of the (ultimate) driving joint, if it is active.
    pub config: Option<usize>,
    /// The driver's value when it is not active.
    pub held: f64,
    /// Composed mimic multiplier (1 for non-mimic joints).
    pub coeff: f64,
    /// Composed mimic offset (0 for non-mimic joints).
    pub offset: f64,
}

impl ValueRule {
    /// The joint value for configuration `q`.
    #[inline]
    pub(crate) fn value(&self, q: &[f64]) -> f64 {
        let driver = match self.config {
            Some(k) => q[k],
            None => self.held,
        };
        self.coeff * driver + self.offset
    }
}

/// A robot: links in topological order, joints, the configuration's joints, and the base pose.
///
/// Built by [`RobotModel::from_urdf_file`] or [`RobotModel::from_urdf_str`].
#[derive(Clone, Debug)]
pub struct RobotModel {
    pub(crate) name: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
    /// Joint indices of the configuration values.
    pub(crate) active: Vec<usize>,
    /// Per joint: how its value is computed.
    pub(crate) rules: Vec<ValueRule>,
    pub(crate) base: Isometry3<f64>,
    /// The kinds of geometry loaded, `[visual, collision]`.
    pub(crate) loaded: [bool; 2],
    /// Per link, the `[visual, collision]` elements its URDF declares (loaded or not).
    pub(crate) declared: Vec<[usize; 2]>,
}

impl RobotModel {
    /// The robot's name from the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of configuration values.
    pub fn dof(&self) -> usize {
        self.active.len()
    }

    /// A valid configuration: every joint at 0, clamped to its limits (for what does not
    /// depend on the configuration, such as the poses of the links fixed to the root).
    pub fn zero_within_limits(&self) -> Vec<f64> {
        (0..self.dof())
            .map(|k| {
                let l = &self.active_joint(k).limits;
                0.0f64.max(l.lower).min(l.upper)
            })
            .collect()
    }

    /// Names of the configuration's joints, in configuration order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.active
            .iter()
            .map(|&j| self.joints[j].name.as_str())
            .collect()
    }

    /// The joint of the `k`-th configuration value.
    ///
    /// # Panics
    /// If `k >= self.dof()`.
    pub fn active_joint(&self, k: usize) -> &Joint {
        &self.joints[self.active[k]]
    }

    /// Indices into [`RobotModel::joints`] of the configuration's joints, in order.
    pub fn active_joint_indices(&self) -> &[usize] {
        &self.active
    }

    /// All links in topological order (each after its parent); `links()[0]` is the root.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// All joints, in URDF document order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// World-from-root-link transform.
    pub fn base(&self) -> &Isometry3<f64> {
        &self.base
    }

    /// Checks a configuration: its length, finiteness, and limits (with a 1e-9 slack).
    pub fn validate_config(&self, q: &[f64]) -> Result<()> {
        if q.len() != self.dof() {
            return Err(CheckerError::DofMismatch {
                input: q.len(),
                required: self.dof(),
            });
        }
        for (k, &value) in q.iter().enumerate() {
            let joint = self.active_joint(k);
            if !value.is_finite() {
                return Err(CheckerError::NotFinite {
                    joint: joint.name.clone(),
                    value,
                });
            }
            let (min, max) = (joint.limits.lower, joint.limits.upper);
            if value < min - LIMIT_SLACK || value > max + LIMIT_SLACK {
                return Err(CheckerError::OutOfLimit {
                    joint: joint.name.clone(),
                    value,
                    min,
                    max,
                });
            }
        }
        Ok(())
    }

    /// Fixes a tool or workpiece to `link` (`shape.origin` is link-from-shape). The shape is
    /// appended to the visual and the collision geometry of the link (each if loaded).
    pub fn attach(&mut self, link: &str, shape: PlacedShape) -> Result<()> {
        let index = self
            .link_index(link)
            .ok_or_else(|| CheckerError::UnknownLink {
                name: link.to_string(),
            })?;
        let l = &mut self.links[index];
        let n_attached = l.visual.len();
        shape
            .shape
            .validate(&format!("link '{link}' attached[{n_attached}]"))?;
        let finite = shape
            .origin
            .translation
            .vector
            .iter()
            .all(|c| c.is_finite())
            && shape.origin.rotation.coords.iter().all(|c| c.is_finite());
        if !finite {
            return Err(CheckerError::InvalidParameter {
                what: format!("link '{link}' attached shape origin"),
                value: format!("{:?}", shape.origin),
                reason: "must be finite".into(),
            });
        }
        if self.loaded[0] {
            l.visual.push(shape.clone());
        }
        if self.loaded[1] {
            l.collision.push(shape);
        }
        Ok(())
    }

    /// Whether link `link` sits at the same pose in every configuration: no movable joint
    /// (held or mimic joints included) lies between it and the root.
    pub fn link_is_fixed(&self, link: usize) -> bool {
        let mut l = link;
        while let Some(j) = self.links[l].parent_joint {
            let joint = &self.joints[j];
            if joint.kind.is_movable() {
                return false;
            }
            l = joint.parent_link;
        }
        true
    }

    /// Whether `source` geometry was loaded (see [`LoadOptions::geometry`]); when it was not,
    /// [`RobotModel::shapes`] has none of it.
    pub fn has_loaded(&self, source: GeometrySource) -> bool {
        self.loaded[source.index()]
    }

    /// The geometry exact known-geometry checks (self-collision, static objects) use: the
    /// collision geometry when it was loaded and the robot has some, else the visual.
    pub fn body_source(&self) -> GeometrySource {
        let has = |source| {
            self.links
                .iter()
                .any(|l| !link_shapes(l, source).is_empty())
        };
        if self.has_loaded(GeometrySource::Collision) && has(GeometrySource::Collision) {
            GeometrySource::Collision
        } else {
            GeometrySource::Visual
        }
    }

    /// Checks that `source` geometry describes the whole robot: an error names a link that has
    /// geometry of the other kind only (its body would be missing from every silhouette: a
    /// false "free" through it; counted from the URDF when the other kind was not loaded), or
    /// says that the robot has no `source` geometry at all or that it was not loaded.
    pub fn check_geometry(&self, source: GeometrySource) -> Result<()> {
        if !self.has_loaded(source) {
            return Err(CheckerError::NoGeometry {
                robot: self.name.clone(),
                selected: source.as_str(),
            });
        }
        for (i, l) in self.links.iter().enumerate() {
            let other = self
                .declared
                .get(i)
                .map_or(0, |d| d[source.other().index()]);
            if link_shapes(l, source).is_empty()
                && (other > 0 || !link_shapes(l, source.other()).is_empty())
            {
                return Err(CheckerError::MissingGeometry {
                    link: l.name.clone(),
                    selected: source.as_str(),
                    present: source.other().as_str(),
                });
            }
        }
        if self.links.iter().all(|l| link_shapes(l, source).is_empty()) {
            return Err(CheckerError::NoGeometry {
                robot: self.name.clone(),
                selected: source.as_str(),
            });
        }
        Ok(())
    }

    /// Every shape of `source` over all links, with the index of its link.
    pub fn shapes(&self, source: GeometrySource) -> Vec<(usize, &PlacedShape)> {
        self.links
            .iter()
            .enumerate()
            .flat_map(|(i, l)| link_shapes(l, source).iter().map(move |s| (i, s)))
            .collect()
    }
}

/// The shapes of `link` for `source`.
pub(crate) fn link_shapes(link: &Link, source: GeometrySource) -> &[PlacedShape] {
    match source {
        GeometrySource::Visual => &link.visual,
        GeometrySource::Collision => &link.collision,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;
    use crate::robot::fixtures::{TWO_LINK_ARM, load_str};

    #[test]
    fn validate_config_reports_each_error_with_fields() {
        let robot = load_str(TWO_LINK_ARM, &LoadOptions::default());
        assert!(robot.validate_config(&[0.1, -0.2]).is_ok());
        assert!(
            robot.validate_config(&[3.0 + 0.5e-9, 0.0]).is_ok(),
            "1e-9 slack"
        );
        match robot.validate_config(&[0.0]) {
            Err(CheckerError::DofMismatch {
                input: 1,
                required: 2,
            }) => {}
            other => panic!("{other:?}"),
        }
        match robot.validate_config(&[0.0, f64::NAN]) {
            Err(CheckerError::NotFinite { joint, value }) => {
                assert_eq!(joint, "elbow");
                assert!(value.is_nan());
            }
            other => panic!("{other:?}"),
        }
        match robot.validate_config(&[3.5, 0.0]) {
            Err(CheckerError::OutOfLimit {
                joint,
                value,
                min,
                max,
            }) => {
                assert_eq!(
                    (joint.as_str(), value, min, max),
                    ("shoulder", 3.5, -3.0, 3.0)
                );
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn attach_adds_to_both_lists_and_rejects_unknown_links() {
        let mut robot = load_str(TWO_LINK_ARM, &LoadOptions::default());
        let tool = PlacedShape {
            shape: Shape::Sphere { radius: 0.05 },
            origin: Isometry3::translation(0.1, 0.0, 0.0),
        };
        let (nv, nc) = (
            robot.shapes(GeometrySource::Visual).len(),
            robot.shapes(GeometrySource::Collision).len(),
        );
        robot.attach("link2", tool.clone()).unwrap();
        let l2 = robot.link_index("link2").unwrap();
        for source in [GeometrySource::Visual, GeometrySource::Collision] {
            let shapes = robot.shapes(source);
            assert!(shapes.iter().any(|(l, s)| *l == l2 && **s == tool));
        }
        assert_eq!(robot.shapes(GeometrySource::Visual).len(), nv + 1);
        assert_eq!(robot.shapes(GeometrySource::Collision).len(), nc + 1);
        match robot.attach("gripper", tool) {
            Err(CheckerError::UnknownLink { name }) => assert_eq!(name, "gripper"),
            other => panic!("{other:?}"),
        }
        let bad = PlacedShape {
            shape: Shape::Sphere { radius: -1.0 },
            origin: Isometry3::identity(),
        };
        assert!(matches!(
            robot.attach("link2", bad),
            Err(CheckerError::InvalidParameter { .. })
        ));
    }
}
