//! URDF documents shared by the robot module's tests.

use std::path::Path;

use super::{LoadOptions, RobotModel};

/// A planar 2-link arm: `shoulder` (z, at 0.1 above the base) and `elbow` (z, 1 m further
/// along link1's x), both revolute in [-3, 3] and [-2, 2]; a fixed `tool` 0.5 m past the elbow.
pub(crate) const TWO_LINK_ARM: &str = r#"
<robot name="arm2">
  <link name="base">
    <visual><geometry><box size="0.2 0.2 0.1"/></geometry></visual>
  </link>
  <link name="link1">
    <visual><origin xyz="0.5 0 0"/><geometry><box size="1 0.1 0.1"/></geometry></visual>
    <collision>
      <origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="1"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <visual><origin xyz="0.25 0 0"/><geometry><box size="0.5 0.1 0.1"/></geometry></visual>
    <visual><origin xyz="0.5 0 0"/><geometry><sphere radius="0.05"/></geometry></visual>
  </link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="10"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 2"/>
    <limit lower="-2" upper="2" velocity="1.5" effort="5"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/><child link="tool"/>
    <origin xyz="0.5 0 0"/>
  </joint>
</robot>
"#;

/// Loads `xml` with the current directory as base folder, panicking on error.
pub(crate) fn load_str(xml: &str, opts: &LoadOptions) -> RobotModel {
    match RobotModel::from_urdf_str(xml, Path::new("."), opts) {
        Ok(r) => r,
        Err(e) => panic!("fixture does not load: {e}"),
    }
}

/// Loads `xml`, returning the error (panicking if it loads).
pub(crate) fn load_err(xml: &str, opts: &LoadOptions) -> crate::CheckerError {
    match RobotModel::from_urdf_str(xml, Path::new("."), opts) {
        Ok(_) => panic!("fixture unexpectedly loads"),
        Err(e) => e,
    }
}
