<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="bad_joint" params="parent upper">
    <link name="tip"/>
    <joint name="j" type="revolute">
      <parent link="${parent}"/>
      <child link="tip"/>
      <axis xyz="0 0 1"/>
      <limit lower="-1" upper="${upper}"/>
    </joint>
  </xacro:macro>
</robot>
