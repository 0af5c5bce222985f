<?xml version="1.0"?>
<!-- velocity="0": the joint could never move. -->
<robot name="zero_velocity_limit">
  <link name="a"/>
  <link name="b"/>
  <joint name="stuck_wrist" type="revolute">
    <parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="0"/>
  </joint>
</robot>
