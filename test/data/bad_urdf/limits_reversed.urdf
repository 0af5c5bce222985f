<?xml version="1.0"?>
<!-- lower > upper. -->
<robot name="limits_reversed">
  <link name="a"/>
  <link name="b"/>
  <joint name="backwards_knee" type="revolute">
    <parent link="a"/><child link="b"/>
    <axis xyz="0 1 0"/>
    <limit lower="1" upper="-1" effort="1" velocity="1"/>
  </joint>
</robot>
