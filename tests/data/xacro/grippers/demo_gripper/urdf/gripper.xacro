<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="demo_gripper" params="prefix parent">
    <joint name="${prefix}left_finger" type="prismatic">
      <parent link="${parent}"/>
      <child link="${prefix}left_finger_link"/>
      <origin xyz="0.03 0.015 0" rpy="0 0 0"/>
      <axis xyz="0 1 0"/>
      <limit lower="-0.01" upper="0.02" effort="1" velocity="0.1"/>
    </joint>
    <link name="${prefix}left_finger_link"/>
    <joint name="${prefix}right_finger" type="prismatic">
      <parent link="${parent}"/>
      <child link="${prefix}right_finger_link"/>
      <origin xyz="0.03 -0.015 0" rpy="0 0 0"/>
      <axis xyz="0 -1 0"/>
      <limit lower="-0.01" upper="0.02" effort="1" velocity="0.1"/>
      <mimic joint="${prefix}left_finger" multiplier="1" offset="0"/>
    </joint>
    <link name="${prefix}right_finger_link"/>
  </xacro:macro>
</robot>
