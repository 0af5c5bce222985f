<launch>
  <!-- Real-time self-collision avoidance (Sugiura et al. 2006): one nodelet manager with the
       self-distance, collision-avoidance, whole-body motion-control and (sim:=true) kinematic
       simulation nodelets, plus robot_state_publisher. -->
  <arg name="robot" default="humanoid" doc="robot name: urdf/ROBOT.urdf + config/ROBOT.yaml"/>
  <arg name="urdf" default="$(find self_collision_avoidance)/urdf/$(arg robot).urdf" doc="URDF path (overrides robot)"/>
  <arg name="config" default="$(find self_collision_avoidance)/config/$(arg robot).yaml" doc="robot YAML path (overrides robot)"/>
  <arg name="sim" default="true" doc="start the kinematic simulator"/>
  <arg name="rviz" default="false" doc="open rviz with the shipped config"/>
  <arg name="manager" default="sca_manager" doc="nodelet manager name"/>
  <arg name="start_manager" default="true" doc="false: join an existing manager named by manager"/>

  <include file="$(find self_collision_avoidance)/launch/include/robot.launch">
    <arg name="urdf" value="$(arg urdf)"/>
    <arg name="config" value="$(arg config)"/>
  </include>
  <include if="$(arg start_manager)" file="$(find self_collision_avoidance)/launch/include/manager.launch">
    <arg name="manager" value="$(arg manager)"/>
  </include>

  <node pkg="nodelet" type="nodelet" name="self_distance" output="screen" required="true"
        args="load self_collision_avoidance/SelfDistanceNodelet $(arg manager)"/>
  <node pkg="nodelet" type="nodelet" name="collision_avoidance" output="screen" required="true"
        args="load self_collision_avoidance/CollisionAvoidanceNodelet $(arg manager)"/>
  <node pkg="nodelet" type="nodelet" name="motion_control" output="screen" required="true"
        args="load self_collision_avoidance/MotionControlNodelet $(arg manager)"/>
  <node if="$(arg sim)" pkg="nodelet" type="nodelet" name="kinematic_sim" output="screen" required="true"
        args="load self_collision_avoidance/KinematicSimNodelet $(arg manager)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find self_collision_avoidance)/rviz/sca.rviz"/>
</launch>
