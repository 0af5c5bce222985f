<?xml version="1.0"?>
<!-- Joint follower mimics the fixed joint rigid. -->
<robot name="mimic_fixed">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="rigid" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="follower" type="revolute">
    <parent link="b"/><child link="c"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="rigid"/>
  </joint>
</robot>
