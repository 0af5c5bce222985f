<?xml version="1.0"?>
<!-- A floating joint (6 DOF free body), which the kinematics refuses. -->
<robot name="floating_joint">
  <link name="world"/>
  <link name="pelvis"/>
  <joint name="free_flyer" type="floating"><parent link="world"/><child link="pelvis"/></joint>
</robot>
