<?xml version="1.0"?>
<!-- The planar two-link arm of planar_two_link.toml (l1 = 0.8, lc1 = 0.35, lc2 = 0.25,
     m1 = 2.5, m2 = 1.5, I1 = 0.12, I2 = 0.05 about z) whose elbow mimics the shoulder:
     q_elbow = -0.5 q_shoulder + 0.3. One coordinate; the closed form is the two-link arm's
     reduced by A = [1, -0.5]^T. -->
<robot name="planar_mimic">
  <link name="base"/>
  <link name="upper">
    <inertial><origin xyz="0.35 0 0"/><mass value="2.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.12" iyz="0" izz="0.12"/></inertial>
  </link>
  <link name="fore">
    <inertial><origin xyz="0.25 0 0"/><mass value="1.5"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>
  <link name="hand"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="40" velocity="2"/>
  </joint>
  <joint name="elbow" type="revolute">
    <origin xyz="0.8 0 0"/><parent link="upper"/><child link="fore"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="2"/>
    <mimic joint="shoulder" multiplier="-0.5" offset="0.3"/>
  </joint>
  <joint name="hand_joint" type="fixed">
    <origin xyz="0.6 0 0"/><parent link="fore"/><child link="hand"/>
  </joint>
</robot>
