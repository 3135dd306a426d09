<?xml version="1.0"?>
<!-- Test robot for the URDF reader: a planar base whose joint origins are offset,
     an arm with general origins (xyz, rpy), non-aligned axes, a prismatic joint,
     fixed joints carrying inertia, and a branch. -->
<robot name="test_mobile_arm">
  <link name="world"/>
  <link name="slider_x">
    <inertial><origin xyz="0.01 0 0" rpy="0 0 0"/><mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.04"/></inertial>
  </link>
  <link name="slider_y">
    <inertial><origin xyz="0 0.02 0" rpy="0 0 0"/><mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.015"/></inertial>
  </link>
  <link name="chassis">
    <inertial><origin xyz="0.05 -0.02 0.1" rpy="0.1 0.2 0.3"/><mass value="80"/>
      <inertia ixx="4" ixy="0.1" ixz="0" iyy="5" iyz="0" izz="6"/></inertial>
  </link>
  <joint name="move_x" type="prismatic"><parent link="world"/><child link="slider_x"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-50" upper="50" effort="500" velocity="1.5"/></joint>
  <joint name="move_y" type="prismatic"><parent link="slider_x"/><child link="slider_y"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-50" upper="50" effort="500" velocity="1.5"/></joint>
  <joint name="turn_z" type="continuous"><parent link="slider_y"/><child link="chassis"/>
    <origin xyz="0 0 0" rpy="0 0 0.4"/><axis xyz="0 0 1"/></joint>
  <link name="deck">
    <inertial><origin xyz="0 0 0.02" rpy="0 0 0"/><mass value="5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.15"/></inertial>
  </link>
  <joint name="deck_fixed" type="fixed"><parent link="chassis"/><child link="deck"/>
    <origin xyz="0.2 0.1 0.3" rpy="0 0 0.5"/></joint>
  <link name="l1">
    <inertial><origin xyz="0 0.01 0.1" rpy="0 0 0"/><mass value="3"/>
      <inertia ixx="0.03" ixy="0.001" ixz="0" iyy="0.03" iyz="0.002" izz="0.01"/></inertial>
  </link>
  <joint name="j1" type="revolute"><parent link="deck"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0.1 -0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-2.5" upper="2.5" effort="80" velocity="2"/></joint>
  <link name="l2">
    <inertial><origin xyz="0.15 0 0" rpy="0 0.3 0"/><mass value="2.5"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.04"/></inertial>
  </link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.02 0 0.2" rpy="1.5707963 0 0"/><axis xyz="0.3 0.5 0.8"/><limit lower="-2" upper="2" effort="80" velocity="2"/></joint>
  <link name="l3">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="1.2"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.002"/></inertial>
  </link>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0" rpy="0 1.0 0"/><axis xyz="1 0 1"/><limit lower="0" upper="0.3" effort="100" velocity="0.5"/></joint>
  <link name="l4">
    <inertial><origin xyz="0.02 0.03 0.04" rpy="0.2 0.1 0"/><mass value="0.8"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0.0002" iyy="0.003" iyz="0" izz="0.0025"/></inertial>
  </link>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.05 0.05 0.1" rpy="-0.7 0.4 2.0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="20" velocity="3"/></joint>
  <link name="sensor">
    <inertial><origin xyz="0 0 0.01" rpy="0 0 0"/><mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="sensor_fixed" type="fixed"><parent link="l4"/><child link="sensor"/>
    <origin xyz="0 0 0.08" rpy="0.3 0 0"/></joint>
  <link name="tip"/>
  <joint name="tip_fixed" type="fixed"><parent link="sensor"/><child link="tip"/>
    <origin xyz="0.01 0 0.05" rpy="0 0 0"/></joint>
  <!-- a branch off l1 -->
  <link name="b1">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="0.7"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="jb1" type="revolute"><parent link="l1"/><child link="b1"/>
    <origin xyz="-0.05 0 0.1" rpy="0 0.5 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>
