<?xml version="1.0"?>
<!-- Joints ping and pong mimic each other: no driving DOF. -->
<robot name="mimic_cycle">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ping" type="revolute">
    <parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="pong"/>
  </joint>
  <joint name="pong" type="revolute">
    <parent link="b"/><child link="c"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="ping"/>
  </joint>
</robot>
