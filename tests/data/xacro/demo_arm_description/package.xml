<?xml version="1.0"?>
<!-- The folder's name differs from the package's on purpose: packages are found by <name>. -->
<package format="3">
  <name>demo_arm_description</name>
  <version>0.1.0</version>
  <description>A three-joint arm with a two-finger gripper, for the xacro import tests.</description>
  <maintainer email="nobody@example.com">nobody</maintainer>
  <license>BSD-3-Clause</license>
</package>
