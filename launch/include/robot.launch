<launch>
  <!-- The robot: URDF on robot_description, the robot YAML under sca_config, tf from
       robot_state_publisher. Used by bringup.launch and by the tests. -->
  <arg name="robot" default="humanoid"/>
  <arg name="urdf" default="$(find self_collision_avoidance)/urdf/$(arg robot).urdf"/>
  <arg name="config" default="$(find self_collision_avoidance)/config/$(arg robot).yaml"/>
  <arg name="publish_tf" default="true"/>
  <arg name="joint_states" default="joint_states" doc="the joint states robot_state_publisher reads"/>

  <param name="robot_description" textfile="$(arg urdf)"/>
  <rosparam command="load" file="$(arg config)" ns="sca_config"/>
  <node if="$(arg publish_tf)" pkg="robot_state_publisher" type="robot_state_publisher"
        name="robot_state_publisher">
    <param name="publish_frequency" value="50.0"/>
    <remap from="joint_states" to="$(arg joint_states)"/>
  </node>
</launch>
