//! The joint space of a robot: its active joints, bounded by their limits.

use argus_checker::RobotModel;
use argus_planner::JointSpace;

use crate::error::Result;

/// The space of `robot`'s active joints, bounded by their limits and named like them; a
/// continuous joint (no limits) gets `[-π, π]`.
///
/// # Errors
///
/// Inverted or non-finite limits.
pub fn joint_space(robot: &RobotModel) -> Result<JointSpace> {
    let pi = std::f64::consts::PI;
    let (mut lo, mut hi, mut names) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..robot.dof() {
        let j = robot.active_joint(k);
        let (a, b) = (j.limits.lower, j.limits.upper);
        lo.push(if a.is_finite() { a } else { -pi });
        hi.push(if b.is_finite() { b } else { pi });
        names.push(j.name.clone());
    }
    Ok(JointSpace::new(lo, hi, names)?)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    #[test]
    fn limits_bound_the_space_and_a_continuous_joint_gets_one_turn() {
        let urdf = r#"<robot name="r">
            <link name="base"/><link name="a"/><link name="b"/>
            <joint name="lift" type="prismatic"><parent link="base"/><child link="a"/>
              <axis xyz="0 0 1"/><limit lower="-0.25" upper="0.5" effort="1" velocity="1"/></joint>
            <joint name="spin" type="continuous"><parent link="a"/><child link="b"/>
              <axis xyz="0 0 1"/></joint>
        </robot>"#;
        let robot = RobotModel::from_urdf_str(urdf, Path::new("."), &Default::default()).unwrap();
        let space = joint_space(&robot).unwrap();
        let pi = std::f64::consts::PI;
        assert_eq!(space.lower(), &[-0.25, -pi]);
        assert_eq!(space.upper(), &[0.5, pi]);
        assert_eq!(space.names(), &["lift".to_string(), "spin".to_string()]);
    }
}
