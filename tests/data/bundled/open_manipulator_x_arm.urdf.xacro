<?xml version="1.0"?>
<!-- Extract (joints, links, origins) of ROBOTIS-GIT/open_manipulator
     open_manipulator_description/urdf/open_manipulator_x/open_manipulator_x_arm.urdf.xacro
     at 3fd6fa94727f863deec52d4f461f39a5fe4d2b10, with the macro called as the top file does. -->
<robot name="open_manipulator_x" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="open_manipulator_x" params="prefix=''">
    <link name="${prefix}link1"/>
    <joint name="${prefix}joint1" type="revolute">
      <parent link="${prefix}link1"/>
      <child link="${prefix}link2"/>
      <origin xyz="0.012 0.0 0.0" rpy="0 0 0"/>
      <axis xyz="0 0 1"/>
      <limit velocity="4.8" effort="1000" lower="${-pi}" upper="${pi}" />
    </joint>
    <link name="${prefix}link2"/>
    <joint name="${prefix}joint2" type="revolute">
      <parent link="${prefix}link2"/>
      <child link="${prefix}link3"/>
      <origin xyz="0.0 0.0 0.0595" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit velocity="4.8" effort="1000" lower="${-1.5}" upper="${1.5}" />
    </joint>
    <link name="${prefix}link3"/>
    <joint name="${prefix}joint3" type="revolute">
      <parent link="${prefix}link3"/>
      <child link="${prefix}link4"/>
      <origin xyz="0.024 0 0.128" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit velocity="4.8" effort="1000" lower="${-1.5}" upper="${1.4}" />
    </joint>
    <link name="${prefix}link4"/>
    <joint name="${prefix}joint4" type="revolute">
      <parent link="${prefix}link4"/>
      <child link="${prefix}link5"/>
      <origin xyz="0.124 0.0 0.0" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit velocity="4.8" effort="1000" lower="${-1.7}" upper="${1.97}" />
    </joint>
    <link name="${prefix}link5"/>
    <joint name="${prefix}gripper_left_joint" type="prismatic">
      <parent link="${prefix}link5"/>
      <child link="${prefix}gripper_left_link"/>
      <origin xyz="0.0817 0.021 0.0" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit velocity="4.8" effort="1000" lower="-0.011" upper="0.02" />
    </joint>
    <link name="${prefix}gripper_left_link"/>
    <joint name="${prefix}gripper_right_joint" type="prismatic">
      <parent link="${prefix}link5"/>
      <child link="${prefix}gripper_right_link"/>
      <origin xyz="0.0817 -0.021 0" rpy="0 0 0"/>
      <axis xyz="0 -1 0"/>
      <limit velocity="4.8" effort="1000" lower="-0.011" upper="0.02" />
      <mimic joint="${prefix}gripper_left_joint" multiplier="1"/>
    </joint>
    <link name="${prefix}gripper_right_link"/>
    <joint name="${prefix}end_effector_joint" type="fixed">
      <parent link="${prefix}link5"/>
      <child link="${prefix}end_effector_link"/>
      <origin xyz="0.126 0.0 0.0" rpy="0 0 0"/>
    </joint>
    <link name="${prefix}end_effector_link"/>
  </xacro:macro>
  <xacro:open_manipulator_x/>
</robot>
