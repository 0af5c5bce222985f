<?xml version="1.0"?>
<!-- A joint type URDF does not know. -->
<robot name="unknown_joint_type">
  <link name="a"/>
  <link name="b"/>
  <joint name="twister" type="helical"><parent link="a"/><child link="b"/></joint>
</robot>
