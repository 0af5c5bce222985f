<launch>
  <!-- The pipeline for experiments (scripts/random_targets, scripts/demo, tests): bringup.launch
       and the experiment's parameters for sca_experiment. By default in lockstep (simulated time,
       as fast as the pipeline computes); lockstep:=false runs in real time at the control rate.
       cores:=true: the parameters only, for the core mode of sca_experiment. -->
  <arg name="robot" default="humanoid"/>
  <arg name="urdf" default="$(find self_collision_avoidance)/urdf/$(arg robot).urdf"/>
  <arg name="config" default="$(find self_collision_avoidance)/config/$(arg robot).yaml"/>
  <arg name="avoidance" default="true" doc="false: the comparison run, collision avoidance disabled (the red-zone stop stays unless red_zone_stop:=false)"/>
  <arg name="red_zone_stop" default="" doc="false: no red-zone stop (the avoidance-off runs that count red-zone entries; scripts/random_targets sets it); empty: the robot YAML's"/>
  <arg name="rviz" default="false"/>
  <arg name="record" default="false"/>
  <arg name="record_dir" default="$(env HOME)/.ros"/>
  <arg name="standalone" default="false"/>
  <arg name="lockstep" default="true" doc="false: real time at the control rate"/>
  <arg name="cores" default="false"
       doc="true: no pipeline, only the robot parameters (the core mode of sca_experiment runs the cores itself)"/>

  <include if="$(arg cores)" file="$(find self_collision_avoidance)/launch/include/robot.launch">
    <arg name="urdf" value="$(arg urdf)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="publish_tf" value="false"/>
  </include>
  <include unless="$(arg cores)" file="$(find self_collision_avoidance)/launch/bringup.launch">
    <arg name="urdf" value="$(arg urdf)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="avoidance" value="$(arg avoidance)"/>
    <arg name="red_zone_stop" value="$(arg red_zone_stop)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="record_dir" value="$(arg record_dir)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
  </include>
  <rosparam command="load" file="$(find self_collision_avoidance)/config/experiment.yaml" ns="sca_experiment/experiment"/>
</launch>
