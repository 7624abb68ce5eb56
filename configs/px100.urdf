<?xml version="1.0"?>
<!-- Interbotix PincherX-100 kinematics (no meshes, inertia or transmissions), from
     Interbotix/interbotix_ros_manipulators
     interbotix_ros_xsarms/interbotix_xsarm_descriptions/urdf/px100.urdf.xacro
     at 0bb2b0e6d0e619bff02cf74dbd5af5681dcf80c9, expanded with its default arguments
     (gripper bar and fingers shown, no world frame) and the robot_name/ prefix of the link
     names dropped. The fingers are a mimic pair: right_finger = -1 x left_finger. -->
<robot name="px100">
  <link name="base_link"/>
  <link name="shoulder_link"/>
  <link name="upper_arm_link"/>
  <link name="forearm_link"/>
  <link name="gripper_link"/>
  <link name="ee_arm_link"/>
  <link name="gripper_prop_link"/>
  <link name="gripper_bar_link"/>
  <link name="fingers_link"/>
  <link name="left_finger_link"/>
  <link name="right_finger_link"/>
  <link name="ee_gripper_link"/>
  <joint name="waist" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0.05085" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- ±(pi - 1e-5) -->
    <limit lower="-3.141582653589793" upper="3.141582653589793" effort="1" velocity="3.141592653589793"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.04225" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -111° .. 107° -->
    <limit lower="-1.9373154697137058" upper="1.8675022996339325" effort="2" velocity="3.141592653589793"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="0.035 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -121° .. 92° -->
    <limit lower="-2.111848394913139" upper="1.6057029118347832" effort="2" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_angle" type="revolute">
    <parent link="forearm_link"/><child link="gripper_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -100° .. 123° -->
    <limit lower="-1.7453292519943295" upper="2.1467549799530254" effort="1" velocity="3.141592653589793"/>
  </joint>
  <joint name="ee_arm" type="fixed">
    <parent link="gripper_link"/><child link="ee_arm_link"/>
    <origin xyz="0.063 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="gripper" type="continuous">
    <parent link="ee_arm_link"/><child link="gripper_prop_link"/>
    <origin xyz="0.0055 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="gripper_bar" type="fixed">
    <parent link="ee_arm_link"/><child link="gripper_bar_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="ee_bar" type="fixed">
    <parent link="gripper_bar_link"/><child link="fingers_link"/>
    <origin xyz="0.023 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="left_finger" type="prismatic">
    <parent link="fingers_link"/><child link="left_finger_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.015" upper="0.037" effort="5" velocity="1"/>
  </joint>
  <joint name="right_finger" type="prismatic">
    <parent link="fingers_link"/><child link="right_finger_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.037" upper="-0.015" effort="5" velocity="1"/>
    <mimic joint="left_finger" multiplier="-1" offset="0"/>
  </joint>
  <joint name="ee_gripper" type="fixed">
    <parent link="fingers_link"/><child link="ee_gripper_link"/>
    <origin xyz="0.027575 0 0" rpy="0 0 0"/>
  </joint>
</robot>
