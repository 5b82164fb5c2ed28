<?xml version="1.0"?>
<!-- ismc model as URDF (docs/urdf.md). Gravity is not part of URDF: ismc reads it as -9.81 m/s^2 along z (this model's: 0 0 -9.81). Armature is in the <transmission> elements. -->
<robot name="two_link" xmlns:drake="http://drake.mit.edu">
  <link name="world"/>
  <link name="link1">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="2"/><inertia ixx="0" ixy="0" ixz="0" iyy="0.166" iyz="0" izz="0.166"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz="0.6 0 0" rpy="0 0 0"/><mass value="2.5"/><inertia ixx="0" ixy="0" ixz="0" iyy="0.266" iyz="0" izz="0.266"/></inertial>
  </link>
  <link name="tool"/>
  <joint name="joint1" type="continuous">
    <parent link="world"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="joint2" type="continuous">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="tool_joint" type="fixed"><parent link="link2"/><child link="tool"/><origin xyz="1 0 0" rpy="0 0 0"/></joint>
</robot>
