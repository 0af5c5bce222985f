<?xml version="1.0"?>
<!-- <limit> without lower/upper: urdfdom defaults both to 0, an empty range. -->
<robot name="limits_missing_range">
  <link name="a"/>
  <link name="b"/>
  <joint name="frozen_hip" type="revolute">
    <parent link="a"/><child link="b"/>
    <axis xyz="0 1 0"/>
    <limit effort="1" velocity="1"/>
  </joint>
</robot>
