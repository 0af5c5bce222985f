<?xml version="1.0"?>
<!-- Joint follower mimics a joint that does not exist. -->
<robot name="mimic_unknown">
  <link name="a"/>
  <link name="b"/>
  <joint name="follower" type="revolute">
    <parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="no_such_leader" multiplier="1" offset="0"/>
  </joint>
</robot>
