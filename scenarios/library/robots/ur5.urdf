<?xml version="1.0"?>
<!-- UR5 with primitive geometry; joint origins from the published UR5 kinematic parameters. -->
<robot name="ur5">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.0425" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.085"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0425" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.085"/></geometry>
    </collision>
  </link>
  <link name="shoulder_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.07 0" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.06" length="0.13"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.07 0" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.06" length="0.13"/></geometry>
    </collision>
  </link>
  <link name="upper_arm_link">
    <visual>
      <origin xyz="0 0 0" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.03 0.2125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.054" length="0.425"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 -0.03 0.2125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.054" length="0.425"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.06 0.425" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.055" length="0.15"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 -0.06 0.425" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.055" length="0.15"/></geometry>
    </collision>
  </link>
  <link name="forearm_link">
    <visual>
      <origin xyz="0 0 0.196" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.39225"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.196" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.39225"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.01 0.39225" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.01 0.39225" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </collision>
  </link>
  <link name="wrist_1_link">
    <visual>
      <origin xyz="0 0.093 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.12"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.093 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="wrist_2_link">
    <visual>
      <origin xyz="0 0.04 0.09465" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.045" length="0.11"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.04 0.09465" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.045" length="0.11"/></geometry>
    </collision>
  </link>
  <link name="wrist_3_link">
    <visual>
      <origin xyz="0 0.07 0" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.03"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.07 0" rpy="-1.570796 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.03"/></geometry>
    </collision>
  </link>
  <link name="tool0">
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" velocity="3.15" effort="150"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.570796 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185" upper="6.283185" velocity="3.15" effort="150"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141593" upper="3.141593" velocity="3.15" effort="150"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="0 0 0.39225" rpy="0 1.570796 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185" upper="6.283185" velocity="3.15" effort="150"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" velocity="3.15" effort="150"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185" upper="6.283185" velocity="3.15" effort="150"/>
  </joint>
  <joint name="tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0.0823 0" rpy="0 0 1.570796"/>
  </joint>
</robot>
