<launch>
  <!-- The soak run of scripts/soak (docs/robustness.md): the pipeline of experiment.launch in real time at
       the control rate (one manager, kinematic simulator; sca_experiment, started by the script,
       drives the random targets) plus a LatencyProbeNodelet in the manager that measures one
       window after another (repeat) and does not move targets itself. -->
  <arg name="robot" default="humanoid"/>
  <arg name="window" default="60.0" doc="s per latency window of the probe"/>
  <arg name="warmup" default="5.0" doc="s before the probe's first window"/>
  <arg name="manager" default="sca_manager"/>

  <include file="$(find self_collision_avoidance)/launch/experiment.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="lockstep" value="false"/>
  </include>
  <include file="$(find self_collision_avoidance)/launch/include/latency_probe.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="duration" value="$(arg window)"/>
    <arg name="warmup" value="$(arg warmup)"/>
    <arg name="repeat" value="true"/>
    <arg name="move_targets" value="false"/>
  </include>
</launch>
