<?xml version="1.0" ?>
<!-- Extract (joints, links, origins) of AlexanderKoch-Koch/low_cost_robot
     ros2_ws/src/low_cost_robot_description/urdf/low_cost_robot.xacro
     at 3958a190794b6eafaaf6569f61a8ee9f141c3d47: the Koch follower arm's ROS description
     (its materials, transmission and gazebo includes are left out). -->
<robot name="low_cost_robot" xmlns:xacro="http://www.ros.org/wiki/xacro">
<link name="base_link"/>
<link name="link1_1"/>
<link name="link2_1"/>
<link name="link3_1"/>
<link name="link4_1"/>
<link name="gripper_static_1"/>
<link name="gripper_moving_1"/>
<joint name="joint1" type="continuous">
  <origin xyz="0.0 0.0 0.039" rpy="0 0 0"/>
  <parent link="base_link"/>
  <child link="link1_1"/>
  <axis xyz="0.0 0.0 1.0"/>
</joint>
<joint name="joint2" type="continuous">
  <origin xyz="-0.0002 -0.0 0.0173" rpy="0 0 0"/>
  <parent link="link1_1"/>
  <child link="link2_1"/>
  <axis xyz="-1.0 -0.0 0.0"/>
</joint>
<joint name="joint3" type="continuous">
  <origin xyz="0.00025 0.014791 0.108347" rpy="0 0 0"/>
  <parent link="link2_1"/>
  <child link="link3_1"/>
  <axis xyz="1.0 0.0 0.0"/>
</joint>
<joint name="joint4" type="continuous">
  <origin xyz="0.000125 0.090467 0.002747" rpy="0 0 0"/>
  <parent link="link3_1"/>
  <child link="link4_1"/>
  <axis xyz="1.0 0.0 0.0"/>
</joint>
<joint name="joint5" type="continuous">
  <origin xyz="0.001353 7e-06 -0.045" rpy="0 0 0"/>
  <parent link="link4_1"/>
  <child link="gripper_static_1"/>
  <axis xyz="0.0 0.0 -1.0"/>
</joint>
<joint name="joint_gripper" type="continuous">
  <origin xyz="-0.0074 -0.00025 -0.01315" rpy="0 0 0"/>
  <parent link="gripper_static_1"/>
  <child link="gripper_moving_1"/>
  <axis xyz="-0.0 -1.0 -0.0"/>
</joint>
</robot>
