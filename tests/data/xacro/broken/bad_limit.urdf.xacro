<?xml version="1.0"?>
<!-- A bad number inside an included macro: reported at the macro body's line. -->
<robot name="bad_limit" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="bad_limit_macro.xacro"/>
  <link name="base"/>
  <xacro:bad_joint parent="base" upper="abc"/>
</robot>
