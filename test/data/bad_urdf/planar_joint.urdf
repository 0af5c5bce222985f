<?xml version="1.0"?>
<!-- A planar joint, which the kinematics refuses. -->
<robot name="planar_joint">
  <link name="world"/>
  <link name="cart"/>
  <joint name="floor_plane" type="planar">
    <parent link="world"/><child link="cart"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
