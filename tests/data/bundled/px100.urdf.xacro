<?xml version="1.0"?>
<!-- Extract (joints, links, origins, the gripper's xacro:if blocks) of
     Interbotix/interbotix_ros_manipulators
     interbotix_ros_xsarms/interbotix_xsarm_descriptions/urdf/px100.urdf.xacro
     at 0bb2b0e6d0e619bff02cf74dbd5af5681dcf80c9. -->
<robot name="px100" xmlns:xacro="http://ros.org/wiki/xacro">
  <xacro:arg name="robot_name" default="px100"/>
  <xacro:arg name="base_link_frame" default="base_link"/>
  <xacro:arg name="show_gripper_bar" default="true"/>
  <xacro:arg name="show_gripper_fingers" default="true"/>
  <xacro:arg name="load_gazebo_configs" default="false"/>
  <xacro:property name="pi_offset" value="0.00001"/>

  <xacro:if value="$(arg load_gazebo_configs)">
    <xacro:include filename="$(find interbotix_xsarm_gazebo)/config/interbotix_texture.gazebo"/>
  </xacro:if>

  <link name="$(arg robot_name)/$(arg base_link_frame)"/>
  <joint name="waist" type="revolute">
    <axis xyz="0 0 1"/>
    <limit effort="1" lower="${-pi + pi_offset}" upper="${pi - pi_offset}" velocity="${pi}"/>
    <origin rpy="0 0 0" xyz="0 0 0.05085"/>
    <parent link="$(arg robot_name)/$(arg base_link_frame)"/>
    <child link="$(arg robot_name)/shoulder_link"/>
  </joint>
  <link name="$(arg robot_name)/shoulder_link"/>
  <joint name="shoulder" type="revolute">
    <axis xyz="0 1 0"/>
    <limit effort="2" lower="${radians(-111)}" upper="${radians(107)}" velocity="${pi}"/>
    <origin rpy="0 0 0" xyz="0 0 0.04225"/>
    <parent link="$(arg robot_name)/shoulder_link"/>
    <child link="$(arg robot_name)/upper_arm_link"/>
  </joint>
  <link name="$(arg robot_name)/upper_arm_link"/>
  <joint name="elbow" type="revolute">
    <axis xyz="0 1 0"/>
    <limit effort="2" lower="${radians(-121)}" upper="${radians(92)}" velocity="${pi}"/>
    <origin rpy="0 0 0" xyz="0.035 0 0.1"/>
    <parent link="$(arg robot_name)/upper_arm_link"/>
    <child link="$(arg robot_name)/forearm_link"/>
  </joint>
  <link name="$(arg robot_name)/forearm_link"/>
  <joint name="wrist_angle" type="revolute">
    <axis xyz="0 1 0"/>
    <limit effort="1" lower="${radians(-100)}" upper="${radians(123)}" velocity="${pi}"/>
    <origin rpy="0 0 0" xyz="0.1 0 0"/>
    <parent link="$(arg robot_name)/forearm_link"/>
    <child link="$(arg robot_name)/gripper_link"/>
  </joint>
  <link name="$(arg robot_name)/gripper_link"/>
  <joint name="ee_arm" type="fixed">
    <axis xyz="1 0 0"/>
    <origin rpy="0 0 0" xyz="0.063 0 0"/>
    <parent link="$(arg robot_name)/gripper_link"/>
    <child link="$(arg robot_name)/ee_arm_link"/>
  </joint>
  <link name="$(arg robot_name)/ee_arm_link"/>
  <joint name="gripper" type="continuous">
    <axis xyz="1 0 0"/>
    <limit effort="1" velocity="${pi}"/>
    <origin rpy="0 0 0" xyz="0.0055 0 0"/>
    <parent link="$(arg robot_name)/ee_arm_link"/>
    <child link="$(arg robot_name)/gripper_prop_link"/>
  </joint>
  <link name="$(arg robot_name)/gripper_prop_link"/>
  <xacro:if value="$(arg show_gripper_bar)">
    <joint name="gripper_bar" type="fixed">
      <axis xyz="1 0 0"/>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <parent link="$(arg robot_name)/ee_arm_link"/>
      <child link="$(arg robot_name)/gripper_bar_link"/>
    </joint>
    <link name="$(arg robot_name)/gripper_bar_link"/>
    <joint name="ee_bar" type="fixed">
      <axis xyz="1 0 0"/>
      <origin rpy="0 0 0" xyz="0.023 0 0"/>
      <parent link="$(arg robot_name)/gripper_bar_link"/>
      <child link="$(arg robot_name)/fingers_link"/>
    </joint>
    <link name="$(arg robot_name)/fingers_link"/>
    <xacro:if value="$(arg show_gripper_fingers)">
      <joint name="left_finger" type="prismatic">
        <axis xyz="0 1 0"/>
        <limit effort="5" lower="0.015" upper="0.037" velocity="1"/>
        <origin rpy="0 0 0" xyz="0 0 0"/>
        <parent link="$(arg robot_name)/fingers_link"/>
        <child link="$(arg robot_name)/left_finger_link"/>
      </joint>
      <link name="$(arg robot_name)/left_finger_link"/>
      <joint name="right_finger" type="prismatic">
        <axis xyz="0 1 0"/>
        <limit effort="5" lower="-0.037" upper="-0.015" velocity="1"/>
        <origin rpy="0 0 0" xyz="0 0 0"/>
        <parent link="$(arg robot_name)/fingers_link"/>
        <child link="$(arg robot_name)/right_finger_link"/>
        <xacro:unless value="$(arg load_gazebo_configs)">
          <mimic joint="left_finger" multiplier="-1" offset="0"/>
        </xacro:unless>
      </joint>
      <link name="$(arg robot_name)/right_finger_link"/>
      <joint name="ee_gripper" type="fixed">
        <axis xyz="1 0 0"/>
        <origin rpy="0 0 0" xyz="0.027575 0 0"/>
        <parent link="$(arg robot_name)/fingers_link"/>
        <child link="$(arg robot_name)/ee_gripper_link"/>
      </joint>
      <link name="$(arg robot_name)/ee_gripper_link"/>
    </xacro:if>
  </xacro:if>
</robot>
