//! Configurations given by joint name: a joint state as published (`/joint_states`, an SRDF
//! group state, a CSV header) turned into the robot's configuration vector.

use std::collections::BTreeMap;

use super::model::RobotModel;
use crate::{CheckerError, Result};

/// How far (radians or metres) a value given for a mimic or held joint may differ from what
/// the configuration makes it.
pub const NAMED_TOLERANCE: f64 = 1e-6;

/// A configuration built from named values, with the names that were not joints of the robot.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedConfig {
    /// One value per configuration joint, in [`RobotModel::joint_names`] order.
    pub q: Vec<f64>,
    /// Names given that are no joint of the robot (ignored), in sorted order.
    pub ignored: Vec<String>,
}

impl RobotModel {
    /// The configuration of `values` (joint name → value, any order): every configuration
    /// joint must be named; a mimic joint's value, or a held joint's, must agree with what the
    /// configuration makes it within [`NAMED_TOLERANCE`]; names that are no joint of the robot
    /// are returned in [`NamedConfig::ignored`]. Values of fixed joints are ignored too. The
    /// result is checked like any configuration ([`RobotModel::validate_config`]).
    pub fn config_from_names(&self, values: &BTreeMap<String, f64>) -> Result<NamedConfig> {
        let mut q = Vec::with_capacity(self.dof());
        for k in 0..self.dof() {
            let name = &self.active_joint(k).name;
            let v = values
                .get(name)
                .copied()
                .ok_or_else(|| CheckerError::MissingJoint {
                    name: name.clone(),
                    given: values.keys().cloned().collect::<Vec<_>>().join(", "),
                })?;
            q.push(v);
        }
        self.validate_config(&q)?;
        let mut ignored = Vec::new();
        for (name, &value) in values {
            let Some(j) = self.joints.iter().position(|j| &j.name == name) else {
                ignored.push(name.clone());
                continue;
            };
            if self.active.contains(&j) || !self.joints[j].kind.is_movable() {
                continue;
            }
            let rule = &self.rules[j];
            let expected = rule.value(&q);
            if !(value - expected).abs().le(&NAMED_TOLERANCE) {
                let driver = match rule.config {
                    Some(k) => self.active_joint(k).name.clone(),
                    None => name.clone(),
                };
                return Err(CheckerError::JointDisagrees {
                    joint: name.clone(),
                    value,
                    expected,
                    driver,
                });
            }
        }
        Ok(NamedConfig { q, ignored })
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use crate::CheckerError;
    use crate::robot::LoadOptions;
    use crate::robot::fixtures::load_str;

    /// `a` and `b` configuration joints, `m` mimics `a` (×2 + 0.1), `h` is held (not in the
    /// configuration), `f` is fixed.
    const ARM: &str = r#"<robot name="r">
      <link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/><link name="l5"/>
      <joint name="a" type="revolute"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
      <joint name="b" type="prismatic"><parent link="l1"/><child link="l2"/><axis xyz="1 0 0"/>
        <limit lower="0" upper="0.5" velocity="1" effort="1"/></joint>
      <joint name="m" type="revolute"><parent link="l2"/><child link="l3"/><axis xyz="0 0 1"/>
        <limit lower="-7" upper="7" velocity="1" effort="1"/><mimic joint="a" multiplier="2" offset="0.1"/></joint>
      <joint name="h" type="revolute"><parent link="l3"/><child link="l4"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
      <joint name="f" type="fixed"><parent link="l4"/><child link="l5"/></joint>
    </robot>"#;

    fn named(pairs: &[(&str, f64)]) -> BTreeMap<String, f64> {
        pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
    }

    #[test]
    fn names_in_any_order_extra_names_ignored_mimic_and_held_checked() {
        let opts = LoadOptions {
            joints: Some(vec!["b".into(), "a".into()]),
            ..Default::default()
        };
        let robot = load_str(ARM, &opts);
        // Reordered: the configuration's order is b, a.
        let c = robot
            .config_from_names(&named(&[("a", 0.5), ("b", 0.2), ("gripper", 9.0)]))
            .unwrap();
        assert_eq!(c.q, vec![0.2, 0.5]);
        assert_eq!(c.ignored, vec!["gripper".to_string()]);
        // A mimic joint that agrees (2·0.5 + 0.1), the held joint at 0, a fixed one: accepted.
        let agree = named(&[
            ("a", 0.5),
            ("b", 0.2),
            ("m", 1.1 + 5e-7),
            ("h", 0.0),
            ("f", 3.0),
        ]);
        assert_eq!(robot.config_from_names(&agree).unwrap().q, vec![0.2, 0.5]);
        // Disagreeing: an error naming both joints and values.
        match robot.config_from_names(&named(&[("a", 0.5), ("b", 0.2), ("m", 1.2)])) {
            Err(e @ CheckerError::JointDisagrees { .. }) => {
                let t = e.to_string();
                assert!(
                    t.contains("'m'") && t.contains("1.2") && t.contains("'a'"),
                    "{t}"
                );
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            robot.config_from_names(&named(&[("a", 0.5), ("b", 0.2), ("h", 0.3)])),
            Err(CheckerError::JointDisagrees { .. })
        ));
        // Missing: an error naming the joint.
        match robot.config_from_names(&named(&[("a", 0.5)])) {
            Err(CheckerError::MissingJoint { name, .. }) => assert_eq!(name, "b"),
            other => panic!("{other:?}"),
        }
        // Out of limits: the usual configuration error.
        assert!(matches!(
            robot.config_from_names(&named(&[("a", 0.5), ("b", 0.9)])),
            Err(CheckerError::OutOfLimit { .. })
        ));
    }
}
