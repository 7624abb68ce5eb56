<?xml version="1.0"?>
<package format="3">
  <name>demo_gripper_description</name>
  <version>0.1.0</version>
  <description>A parallel gripper whose right finger mimics the left.</description>
  <maintainer email="nobody@example.com">nobody</maintainer>
  <license>BSD-3-Clause</license>
</package>
