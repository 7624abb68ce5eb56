<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- Link lengths per model [m], as the Interbotix descriptions keep them. -->
  <xacro:property name="lengths" value="${dict(demo100=[0.05, 0.1, 0.1], demo200=[0.06, 0.2, 0.15])}"/>
  <xacro:property name="elbow_limit" value="${radians(150)}"/>

  <xacro:macro name="demo_arm" params="prefix model">
    <xacro:property name="l" value="${lengths[model]}"/>
    <joint name="${prefix}base_fixed" type="fixed">
      <parent link="world"/>
      <child link="${prefix}base_link"/>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
    </joint>
    <link name="${prefix}base_link"/>
    <joint name="${prefix}waist" type="revolute">
      <parent link="${prefix}base_link"/>
      <child link="${prefix}shoulder_link"/>
      <origin xyz="0 0 ${l[0]}" rpy="0 0 0"/>
      <axis xyz="0 0 1"/>
      <limit lower="${-pi}" upper="${pi}" effort="1" velocity="3"/>
    </joint>
    <link name="${prefix}shoulder_link"/>
    <joint name="${prefix}shoulder" type="revolute">
      <parent link="${prefix}shoulder_link"/>
      <child link="${prefix}upper_arm_link"/>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit lower="${-pi/2}" upper="${pi/2}" effort="1" velocity="3"/>
    </joint>
    <link name="${prefix}upper_arm_link"/>
    <joint name="${prefix}elbow" type="revolute">
      <parent link="${prefix}upper_arm_link"/>
      <child link="${prefix}forearm_link"/>
      <origin xyz="0.01 0 ${l[1]}" rpy="0 ${-pi/2} 0"/>
      <axis xyz="0 1 0"/>
      <limit lower="${-elbow_limit}" upper="${elbow_limit}" effort="1" velocity="3"/>
    </joint>
    <link name="${prefix}forearm_link"/>
    <joint name="${prefix}wrist_fixed" type="fixed">
      <parent link="${prefix}forearm_link"/>
      <child link="${prefix}wrist_link"/>
      <origin xyz="${l[2]} 0 0" rpy="0.1 0 0"/>
    </joint>
    <link name="${prefix}wrist_link"/>
  </xacro:macro>
</robot>
