<?xml version="1.0"?>
<!-- Two links without a parent joint: root_one and root_two. -->
<robot name="two_roots">
  <link name="root_one"/>
  <link name="root_two"/>
  <link name="child"/>
  <joint name="j" type="fixed"><parent link="root_one"/><child link="child"/></joint>
</robot>
