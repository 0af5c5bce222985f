<?xml version="1.0"?>
<!-- A revolute joint needs <limit>. -->
<robot name="revolute_without_limit">
  <link name="a"/>
  <link name="b"/>
  <joint name="unlimited_elbow" type="revolute">
    <parent link="a"/><child link="b"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
