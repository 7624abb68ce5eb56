<?xml version="1.0"?>
<robot name="needs_arg" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="base"/>
  <link name="tip"/>
  <joint name="j" type="revolute">
    <parent link="base"/><child link="tip"/>
    <origin xyz="0 0 $(arg height)"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1"/>
  </joint>
</robot>
