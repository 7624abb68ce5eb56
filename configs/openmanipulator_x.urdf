<?xml version="1.0"?>
<!-- OpenMANIPULATOR-X kinematics only (no meshes, no inertia), for import tests and examples.
     The gripper's second finger (a mimic joint upstream) is left out: robopose drives one finger. -->
<robot name="OpenMANIPULATOR-X">
  <link name="world"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="link4"/>
  <link name="link5"/>
  <link name="end_effector"/>
  <link name="gripper"/>
  <joint name="world_fixed" type="fixed">
    <parent link="world"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="joint1" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.012 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="1" velocity="4.8"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.0595" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="4.8"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.024 0 0.128" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.4" effort="1" velocity="4.8"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.124 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7" upper="1.97" effort="1" velocity="4.8"/>
  </joint>
  <joint name="end_effector_joint" type="fixed">
    <parent link="link5"/>
    <child link="end_effector"/>
    <origin xyz="0.126 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="gripper" type="prismatic">
    <parent link="link5"/>
    <child link="gripper"/>
    <origin xyz="0.0817 0.021 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.010" upper="0.019" effort="1" velocity="4.8"/>
  </joint>
</robot>
