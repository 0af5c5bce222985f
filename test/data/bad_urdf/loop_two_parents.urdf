<?xml version="1.0"?>
<!-- A loop with a root: link elbow_link is the child of both upper_to_elbow and forearm_to_elbow. -->
<robot name="loop_two_parents">
  <link name="root"/>
  <link name="upper"/>
  <link name="elbow_link"/>
  <link name="forearm"/>
  <joint name="root_to_upper" type="fixed"><parent link="root"/><child link="upper"/></joint>
  <joint name="upper_to_elbow" type="fixed"><parent link="upper"/><child link="elbow_link"/></joint>
  <joint name="elbow_to_forearm" type="fixed"><parent link="elbow_link"/><child link="forearm"/></joint>
  <joint name="forearm_to_elbow" type="fixed"><parent link="forearm"/><child link="elbow_link"/></joint>
</robot>
