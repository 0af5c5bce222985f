<?xml version="1.0"?>
<!-- The root has a child; links ring_a and ring_b form a loop of their own, unreachable. -->
<robot name="detached_loop">
  <link name="root"/>
  <link name="child"/>
  <link name="ring_a"/>
  <link name="ring_b"/>
  <joint name="root_to_child" type="fixed"><parent link="root"/><child link="child"/></joint>
  <joint name="ring_ab" type="fixed"><parent link="ring_a"/><child link="ring_b"/></joint>
  <joint name="ring_ba" type="fixed"><parent link="ring_b"/><child link="ring_a"/></joint>
</robot>
