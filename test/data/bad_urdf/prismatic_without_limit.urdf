<?xml version="1.0"?>
<!-- A prismatic joint needs <limit>. -->
<robot name="prismatic_without_limit">
  <link name="a"/>
  <link name="b"/>
  <joint name="unlimited_slider" type="prismatic">
    <parent link="a"/><child link="b"/>
    <axis xyz="1 0 0"/>
  </joint>
</robot>
