<?xml version="1.0"?>
<!-- A spatial arm of four moving joints and two coordinates: the elbow (about y) mimics the
     shoulder (about z) with multiplier -0.5 and offset 0.3, the wrist (about x) mimics the
     slide (prismatic along x) with multiplier 2 and offset -0.1. Drives on the mimic joints
     (mimic_slider.toml) act through the coupling. For tests/tests/all/mimic.rs. -->
<robot name="mimic_slider">
  <link name="base"/>
  <link name="l1">
    <inertial><origin xyz="0.1 0.02 0.05" rpy="0.1 0.2 0.3"/><mass value="3.0"/>
      <inertia ixx="0.04" ixy="0.002" ixz="0.001" iyy="0.05" iyz="0.003" izz="0.03"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.2 0 -0.03"/><mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0.001" iyy="0.03" iyz="0" izz="0.025"/></inertial>
  </link>
  <link name="l3">
    <inertial><origin xyz="0.05 0.01 0"/><mass value="1.2"/>
      <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.012" iyz="0" izz="0.011"/></inertial>
  </link>
  <link name="l4">
    <inertial><origin xyz="0.03 0 0.02"/><mass value="0.6"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0.0005" izz="0.003"/></inertial>
  </link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0.3"/><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <joint name="elbow" type="revolute">
    <origin xyz="0.4 0 0.05" rpy="0 0 0.2"/><parent link="l1"/><child link="l2"/><axis xyz="0 1 0"/>
    <mimic joint="shoulder" multiplier="-0.5" offset="0.3"/>
  </joint>
  <joint name="slide" type="prismatic">
    <origin xyz="0.35 0 0"/><parent link="l2"/><child link="l3"/><axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
  <joint name="wrist" type="revolute">
    <origin xyz="0.1 0 0"/><parent link="l3"/><child link="l4"/><axis xyz="1 0 0"/>
    <mimic joint="slide" multiplier="2" offset="-0.1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <origin xyz="0.08 0.01 0" rpy="0 1.5707963267948966 0"/><parent link="l4"/><child link="tool"/>
  </joint>
</robot>
