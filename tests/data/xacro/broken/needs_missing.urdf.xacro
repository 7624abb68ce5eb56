<?xml version="1.0"?>
<!-- The arm's own macro comes from a package that is not installed: loading fails and says so. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="$(find demo_missing_description)/urdf/arm.xacro"/>
  <link name="base"/>
  <xacro:missing_arm parent="base"/>
</robot>
