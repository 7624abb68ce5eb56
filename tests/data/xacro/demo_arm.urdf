<?xml version="1.0"?>
<!-- demo_arm_description/urdf/demo_arm.urdf.xacro written out by hand as plain URDF
     (robot_model demo100, no prefix, with the gripper), for the xacro import tests. -->
<robot name="demo_arm">
  <link name="world"/>
  <link name="base_link"/>
  <link name="shoulder_link"/>
  <link name="upper_arm_link"/>
  <link name="forearm_link"/>
  <link name="wrist_link"/>
  <link name="left_finger_link"/>
  <link name="right_finger_link"/>
  <joint name="base_fixed" type="fixed">
    <parent link="world"/><child link="base_link"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
  </joint>
  <joint name="waist" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1" velocity="3"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="1" velocity="3"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0.01 0 0.1" rpy="0 -1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="1" velocity="3"/>
  </joint>
  <joint name="wrist_fixed" type="fixed">
    <parent link="forearm_link"/><child link="wrist_link"/>
    <origin xyz="0.1 0 0" rpy="0.1 0 0"/>
  </joint>
  <joint name="left_finger" type="prismatic">
    <parent link="wrist_link"/><child link="left_finger_link"/>
    <origin xyz="0.03 0.015 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.01" upper="0.02" effort="1" velocity="0.1"/>
  </joint>
  <joint name="right_finger" type="prismatic">
    <parent link="wrist_link"/><child link="right_finger_link"/>
    <origin xyz="0.03 -0.015 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.01" upper="0.02" effort="1" velocity="0.1"/>
    <mimic joint="left_finger" multiplier="1" offset="0"/>
  </joint>
</robot>
