<launch>
  <!-- The same pipeline as bringup.launch, every nodelet in its own process, connected over
       TCPROS: the pipeline splits across processes (and, with ROS_MASTER_URI, across hosts). -->
  <arg name="robot" default="humanoid"/>
  <arg name="sim" default="true"/>
  <arg name="rviz" default="false"/>
  <arg name="record" default="false"/>
  <arg name="control_rate" default=""/>
  <include file="$(find self_collision_avoidance)/launch/bringup.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="sim" value="$(arg sim)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="control_rate" value="$(arg control_rate)"/>
    <arg name="standalone" value="true"/>
  </include>
</launch>
