<?xml version="1.0"?>
<!-- The top file: arguments, includes from two packages found by $(find), a gazebo include
     of a package that is not installed, and the macros called. -->
<robot name="demo_arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="robot_model" default="demo100"/>
  <xacro:arg name="prefix" default=""/>
  <xacro:arg name="use_gripper" default="true"/>
  <xacro:property name="model" value="$(arg robot_model)"/>

  <xacro:include filename="$(find demo_arm_description)/urdf/arm.xacro"/>
  <xacro:include filename="$(find demo_gripper_description)/urdf/gripper.xacro"/>
  <xacro:include filename="$(find demo_gazebo_plugins)/urdf/demo_arm.gazebo.xacro"/>

  <link name="world"/>
  <xacro:demo_arm prefix="$(arg prefix)" model="${model}"/>
  <xacro:if value="$(arg use_gripper)">
    <xacro:demo_gripper prefix="$(arg prefix)" parent="$(arg prefix)wrist_link"/>
  </xacro:if>

  <gazebo>
    <plugin name="demo_control" filename="libdemo_control.so"/>
  </gazebo>
</robot>
