<?xml version="1.0"?>
<!-- ismc model as URDF (docs/urdf.md). Gravity is not part of URDF: ismc reads it as -9.81 m/s^2 along z (this model's: 0 0 -9.81). Armature is in the <transmission> elements. -->
<robot name="iust6r" xmlns:drake="http://drake.mit.edu">
  <link name="world"/>
  <link name="link1">
    <inertial><origin xyz="0 6.283968888124856e-18 0.335375" rpy="0 0 0"/><mass value="4.7006"/><inertia ixx="0.0878182" ixy="0" ixz="0" iyy="0.0839206" iyz="4.345836740560259e-18" izz="0.0129477"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz="0.24275844 0 0" rpy="0 0 0"/><mass value="8.75243"/><inertia ixx="0.0425299" ixy="0" ixz="0" iyy="0.0542062" iyz="0" izz="0.025871"/></inertial>
  </link>
  <link name="link3">
    <inertial><origin xyz="0.11706002 0 0" rpy="0 0 0"/><mass value="1.49835"/><inertia ixx="0.00212866" ixy="0" ixz="0" iyy="0.00293318" iyz="0" izz="0.00161714"/></inertial>
  </link>
  <link name="link4">
    <inertial><origin xyz="0.08798177 0.084827 -5.194155701563626e-18" rpy="0 0 0"/><mass value="1.43319"/><inertia ixx="0.00304898" ixy="-0.000488511" ixz="2.991267162491363e-20" iyy="0.00100139" iyz="1.42923629341291e-19" izz="0.00333551"/></inertial>
  </link>
  <link name="link5">
    <inertial><origin xyz="0 0.0774825 4.744434780746739e-18" rpy="0 0 0"/><mass value="1.4216"/><inertia ixx="0.00225117" ixy="0" ixz="0" iyy="0.000755829" iyz="-9.156322846419011e-20" izz="0.00225117"/></inertial>
  </link>
  <link name="link6">
    <inertial><origin xyz="0 0 0.1478" rpy="0 0 0"/><mass value="0.0841656"/><inertia ixx="2.15797e-05" ixy="0" ixz="0" iyy="2.15797e-05" iyz="0" izz="4.17567e-05"/></inertial>
  </link>
  <link name="tool"/>
  <joint name="joint1" type="revolute">
    <parent link="world"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit effort="114" velocity="1.3" lower="-2.6179938779914944" upper="2.6179938779914944"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.438" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit effort="98" velocity="1.04" lower="-2.6179938779914944" upper="0.7853981633974483"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.2515 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit effort="382.2" velocity="0.73" lower="-2.356194490192345" upper="2.356194490192345"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0.125 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit effort="40.4" velocity="0.9" lower="-2.356194490192345" upper="2.356194490192345"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/><child link="link5"/>
    <origin xyz="0.092 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit effort="40.4" velocity="0.9" lower="-2.6179938779914944" upper="0.7853981633974483"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/><child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit effort="40.4" velocity="0.9" lower="-2.6179938779914944" upper="2.6179938779914944"/>
  </joint>
  <joint name="tool_joint" type="fixed"><parent link="link6"/><child link="tool"/><origin xyz="0 0 0.1528" rpy="0 0 0"/></joint>
  <transmission name="drive1"><type>transmission_interface/SimpleTransmission</type><joint name="joint1"/><actuator name="motor1"><drake:rotor_inertia value="0.876923076923077"/><drake:gear_ratio value="1"/></actuator></transmission>
  <transmission name="drive2"><type>transmission_interface/SimpleTransmission</type><joint name="joint2"/><actuator name="motor2"><drake:rotor_inertia value="0.9423076923076923"/><drake:gear_ratio value="1"/></actuator></transmission>
  <transmission name="drive3"><type>transmission_interface/SimpleTransmission</type><joint name="joint3"/><actuator name="motor3"><drake:rotor_inertia value="5.235616438356165"/><drake:gear_ratio value="1"/></actuator></transmission>
  <transmission name="drive4"><type>transmission_interface/SimpleTransmission</type><joint name="joint4"/><actuator name="motor4"><drake:rotor_inertia value="0.44888888888888884"/><drake:gear_ratio value="1"/></actuator></transmission>
  <transmission name="drive5"><type>transmission_interface/SimpleTransmission</type><joint name="joint5"/><actuator name="motor5"><drake:rotor_inertia value="0.44888888888888884"/><drake:gear_ratio value="1"/></actuator></transmission>
  <transmission name="drive6"><type>transmission_interface/SimpleTransmission</type><joint name="joint6"/><actuator name="motor6"><drake:rotor_inertia value="0.44888888888888884"/><drake:gear_ratio value="1"/></actuator></transmission>
</robot>
