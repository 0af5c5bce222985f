<?xml version="1.0"?>
<!-- Not well-formed XML: the joint element is never closed. -->
<robot name="malformed">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="fixed">
    <parent link="a"/>
    <child link="b"/>
</robot>
