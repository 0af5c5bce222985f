<launch>
  <!-- rviz with the shipped config and the interactive markers of the hand targets (drag one and
       the arm follows). Included by bringup.launch (rviz:=true); the rviz test starts it alone,
       on a virtual display, next to a running pipeline. -->
  <node pkg="self_collision_avoidance" type="target_markers" name="target_markers" output="screen">
    <param name="marker_scale" value="0.06"/>
  </node>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(find self_collision_avoidance)/rviz/sca.rviz"/>
</launch>
