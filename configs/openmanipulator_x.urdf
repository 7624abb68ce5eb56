<?xml version="1.0"?>
<!-- OpenMANIPULATOR-X kinematics and collision shapes (no meshes, no inertia), for import tests
     and examples. The collision cylinders are read as capsules of the same axis and radius:
     they are the capsules of openmanipulator_x.yaml's collision section.
     Joint frames from ROBOTIS-GIT/open_manipulator open_manipulator_description/urdf/
     open_manipulator_x/open_manipulator_x_arm.urdf.xacro at 3fd6fa94727f863deec52d4f461f39a5fe4d2b10
     (joint names as openmanipulator_x.yaml's); the second finger, gripper_sub, mimics the first
     as it does there. -->
<robot name="OpenMANIPULATOR-X">
  <link name="world"/>
  <link name="link1">
    <!-- joint1's servo standing on the base plate, 46.5 mm tall -->
    <collision>
      <origin xyz="0.012 0 0.021" rpy="0 0 0"/>
      <geometry><cylinder radius="0.017" length="0.008"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <!-- the turning bracket, from 20 mm up to joint2 -->
    <collision>
      <origin xyz="0 0 0.03975" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.0395"/></geometry>
    </collision>
  </link>
  <link name="link3">
    <!-- joint2 to joint3; 15 mm covers the XM430's 28.5 mm face -->
    <collision>
      <origin xyz="0.012 0 0.064" rpy="0 0.18534794999569476 0"/>
      <geometry><cylinder radius="0.015" length="0.13023056476879766"/></geometry>
    </collision>
  </link>
  <link name="link4">
    <!-- joint3 to joint4 -->
    <collision>
      <origin xyz="0.062 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.015" length="0.124"/></geometry>
    </collision>
  </link>
  <link name="link5">
    <!-- the wrist: gripper servo and palm (about 40 mm across) -->
    <collision>
      <origin xyz="0.035 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.07"/></geometry>
    </collision>
  </link>
  <link name="end_effector"/>
  <link name="gripper">
    <!-- one finger, 44 mm long and 15 mm thick -->
    <collision>
      <origin xyz="0.022 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0075" length="0.044"/></geometry>
    </collision>
  </link>
  <link name="gripper_sub">
    <!-- the other finger -->
    <collision>
      <origin xyz="0.022 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0075" length="0.044"/></geometry>
    </collision>
  </link>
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
  <joint name="gripper_sub" type="prismatic">
    <parent link="link5"/>
    <child link="gripper_sub"/>
    <origin xyz="0.0817 -0.021 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.010" upper="0.019" effort="1" velocity="4.8"/>
    <mimic joint="gripper" multiplier="1" offset="0"/>
  </joint>
</robot>
