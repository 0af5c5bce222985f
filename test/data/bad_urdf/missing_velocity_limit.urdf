<?xml version="1.0"?>
<!-- <limit> without velocity (URDF requires it). -->
<robot name="missing_velocity_limit">
  <link name="a"/>
  <link name="b"/>
  <joint name="lazy_ankle" type="revolute">
    <parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1"/>
  </joint>
</robot>
