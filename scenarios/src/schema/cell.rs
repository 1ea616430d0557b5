//! The `[robot]` and `[workspace]` sections: which robot, where, in which state, and the box
//! the cameras vouch for.
//!
//! Joint counts (`current`, `plan.start`, `check.q` against the URDF's movable joints) need
//! the URDF and are checked by the loader, not here; this module only checks that the joint
//! vectors of one file agree with each other (see [`super::Scenario::validate`]).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::config::Config;
use super::rules::Rules;
use crate::error::Result;

/// `[robot]`: the robot model, its base pose and its joint state at capture time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    /// URDF file (`urdf`), relative to the scenario file.
    pub urdf: String,
    /// `package_dirs`: `package://name/...` lookup, package name to directory (relative to the
    /// scenario file). Default: empty.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub package_dirs: BTreeMap<String, String>,
    /// World position of the URDF root link, metres (`base_position`, default `[0, 0, 0]`).
    #[serde(default)]
    pub base_position: [f64; 3],
    /// World orientation of the root link, fixed-axis roll-pitch-yaw, radians (`base_rpy`,
    /// default `[0, 0, 0]`).
    #[serde(default)]
    pub base_rpy: [f64; 3],
    /// The joints that make up a configuration, in order (`joints`). Default (`None`): the
    /// URDF's movable joints in document order.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joints: Option<Vec<String>>,
    /// Joint state at which the current frames were taken (`current`): values in joint
    /// order, a table by joint name, or an SRDF state's name (see [`Config`]).
    pub current: Config,
    /// Which URDF geometry makes the robot's silhouettes (`geometry`, default `"visual"`).
    #[serde(default)]
    pub geometry: GeometryKind,
    /// Link pairs never checked for self-collision, like an SRDF's disabled collisions
    /// (`disabled_collisions = [["link_a", "link_b"], ...]`, default none). Adjacent, rigidly
    /// joined and always-touching pairs are excluded automatically.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub disabled_collisions: Vec<[String; 2]>,
    /// MoveIt's semantic description (`srdf`, a path, optional): its `<disable_collisions>`
    /// pairs are added to `disabled_collisions`, its `<group_state>`s are configurations by
    /// name (`goal = "home"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub srdf: Option<String>,
}

/// Which URDF geometry elements to use: `"visual"` or `"collision"`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GeometryKind {
    /// `<visual>` elements (what the cameras see).
    #[default]
    Visual,
    /// `<collision>` elements.
    Collision,
}

impl RobotSection {
    /// Checks names and numbers.
    pub(crate) fn validate(&self, r: &Rules<'_>) -> Result<()> {
        r.non_empty("robot.urdf", &self.urdf)?;
        for (name, dir) in &self.package_dirs {
            r.non_empty(&format!("robot.package_dirs.{name}"), dir)?;
        }
        r.coordinates("robot.base_position", &self.base_position)?;
        r.all_finite("robot.base_rpy", &self.base_rpy)?;
        r.all_finite("robot.current", &self.current)?;
        for (i, [a, b]) in self.disabled_collisions.iter().enumerate() {
            r.non_empty(&format!("robot.disabled_collisions[{i}][0]"), a)?;
            r.non_empty(&format!("robot.disabled_collisions[{i}][1]"), b)?;
        }
        if let Some(joints) = &self.joints {
            for (i, j) in joints.iter().enumerate() {
                r.non_empty(&format!("robot.joints[{i}]"), j)?;
            }
            r.unique(joints.iter().map(String::as_str).enumerate(), |i| {
                format!("robot.joints[{i}]")
            })?;
            r.ensure(joints.len() == self.current.len(), "robot.current", || {
                format!(
                    "has {} values but `robot.joints` names {} joints",
                    self.current.len(),
                    joints.len()
                )
            })?;
        }
        Ok(())
    }
}

/// `[workspace]`: the axis-aligned box (world frame) the cameras vouch for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceSection {
    /// Lower corner, metres (`min`).
    pub min: [f64; 3],
    /// Upper corner, metres (`max`), greater than `min` on every axis.
    pub max: [f64; 3],
    /// Growth of the box on every side, metres (`tolerance`, default 0.02, >= 0). Robot
    /// geometry leaving the grown box is a collision (`outside_workspace`); epipolar clipping
    /// uses the grown box too.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
}

fn default_tolerance() -> f64 {
    0.02
}

impl WorkspaceSection {
    /// Checks the corners and the tolerance.
    pub(crate) fn validate(&self, r: &Rules<'_>) -> Result<()> {
        r.coordinates("workspace.min", &self.min)?;
        r.coordinates("workspace.max", &self.max)?;
        for (axis, name) in ["x", "y", "z"].iter().enumerate() {
            let (lo, hi) = (self.min[axis], self.max[axis]);
            r.ensure(lo < hi, "workspace.max", || {
                format!("must exceed `min` on every axis; {name}: min {lo} >= max {hi}")
            })?;
        }
        r.non_negative("workspace.tolerance", self.tolerance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn robot_defaults() {
        let r: RobotSection = toml::from_str("urdf = \"a.urdf\"\ncurrent = [0.0, 1]").unwrap();
        assert_eq!(r.base_position, [0.0; 3]);
        assert_eq!(r.base_rpy, [0.0; 3]);
        assert_eq!(r.geometry, GeometryKind::Visual);
        assert!(r.joints.is_none() && r.package_dirs.is_empty());
        assert_eq!(r.current, vec![0.0, 1.0]);
        let e = toml::from_str::<RobotSection>("urdf = \"a\"\ncurrent = []\ngeometry = \"mesh\"");
        assert!(e.unwrap_err().to_string().contains("mesh"));
    }

    #[test]
    fn robot_joint_names_checked() {
        let rules = Rules::new(Path::new("s.toml"));
        let mut r: RobotSection =
            toml::from_str("urdf = \"a.urdf\"\njoints = [\"j1\", \"j1\"]\ncurrent = [0, 0]")
                .unwrap();
        let e = r.validate(&rules).unwrap_err().to_string();
        assert!(e.contains("robot.joints[1]"), "{e}");
        r.joints = Some(vec!["j1".into()]);
        let e = r.validate(&rules).unwrap_err().to_string();
        assert!(e.contains("robot.current") && e.contains("1 joints"), "{e}");
    }

    #[test]
    fn workspace_box_checked() {
        let rules = Rules::new(Path::new("s.toml"));
        let w: WorkspaceSection = toml::from_str("min = [0, 0, 0]\nmax = [1, 1, 1]").unwrap();
        assert_eq!(w.tolerance, 0.02);
        assert!(w.validate(&rules).is_ok());
        let bad = WorkspaceSection {
            max: [1.0, 0.0, 1.0],
            ..w
        };
        let e = bad.validate(&rules).unwrap_err().to_string();
        assert!(e.contains("workspace.max") && e.contains("y:"), "{e}");
        let bad = WorkspaceSection {
            tolerance: -0.1,
            ..w
        };
        assert!(
            bad.validate(&rules)
                .unwrap_err()
                .to_string()
                .contains("workspace.tolerance")
        );
        assert!(toml::from_str::<WorkspaceSection>("min = [0, 0]\nmax = [1, 1, 1]").is_err());
    }
}
