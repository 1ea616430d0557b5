<?xml version="1.0"?>
<robot name="planar">
  <link name="world"/>
  <link name="carriage_x"/>
  <link name="carriage_y"/>
  <link name="body">
    <visual><origin xyz="0 0 0.5"/><geometry><box size="0.3 0.3 1.0"/></geometry></visual>
    <collision><origin xyz="0 0 0.5"/><geometry><box size="0.3 0.3 1.0"/></geometry></collision>
  </link>
  <joint name="x" type="prismatic"><parent link="world"/><child link="carriage_x"/>
    <axis xyz="1 0 0"/><limit lower="-1.45" upper="1.45" velocity="1" effort="1"/></joint>
  <joint name="y" type="prismatic"><parent link="carriage_x"/><child link="carriage_y"/>
    <axis xyz="0 1 0"/><limit lower="-1.45" upper="1.45" velocity="1" effort="1"/></joint>
  <joint name="yaw" type="revolute"><parent link="carriage_y"/><child link="body"/>
    <origin xyz="0 0 0.001"/><axis xyz="0 0 1"/><limit lower="-3.2" upper="3.2" velocity="1" effort="1"/></joint>
</robot>
