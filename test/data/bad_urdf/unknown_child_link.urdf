<?xml version="1.0"?>
<!-- Joint j_ghost names a child link that does not exist. -->
<robot name="unknown_child_link">
  <link name="a"/>
  <joint name="j_ghost" type="fixed">
    <parent link="a"/>
    <child link="ghost_link"/>
  </joint>
</robot>
