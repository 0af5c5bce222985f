<launch>
  <!-- One LatencyProbeNodelet (src/benchmark/latency_probe_nodelet.cpp), in the manager or in a
       process of its own. Used by launch/bench.launch and test/integration/latency_probe.test. -->
  <arg name="name" default="latency_probe"/>
  <arg name="standalone" default="false" doc="true: its own process (sees the pipeline over TCPROS)"/>
  <arg name="manager" default="sca_manager"/>
  <arg name="duration" default="60.0" doc="s of measurement after the warm-up"/>
  <arg name="warmup" default="5.0" doc="s before the measurement starts"/>
  <arg name="repeat" default="false" doc="true: one window after another until stopped, a report each"/>
  <arg name="report_file" default="" doc="where the report (YAML) is written; empty: only on ~report"/>
  <arg name="cpu_nodes" default="[$(arg manager)]" doc="nodes whose processes' CPU is measured"/>
  <arg name="move_targets" default="true" doc="cycle the targets of config/demo_cases.yaml"/>
  <arg name="stage_topics" default="false" doc="also measure joint_states and self_distance (more load)"/>
  <arg name="cycle_thread" default="true" doc="true: the probe's subscriptions on the pipeline's cycle queue, beside the simulator's (it takes each message on the simulator's thread, next to it); false: on the manager's worker threads"/>

  <arg name="mode" value="$(eval 'standalone' if standalone else 'load')"/>
  <arg name="into" value="$(eval '' if standalone else manager)"/>
  <node pkg="nodelet" type="nodelet" name="$(arg name)" output="screen"
        args="$(arg mode) self_collision_avoidance/LatencyProbeNodelet $(arg into)">
    <rosparam command="load" file="$(find self_collision_avoidance)/config/bench.yaml"/>
    <param name="duration" value="$(arg duration)"/>
    <param name="warmup" value="$(arg warmup)"/>
    <param name="repeat" value="$(arg repeat)"/>
    <param name="report_file" value="$(arg report_file)"/>
    <param name="stage_topics" value="$(arg stage_topics)"/>
    <param name="cycle_thread" value="$(arg cycle_thread)"/>
    <param if="$(arg move_targets)" name="targets_file"
           value="$(find self_collision_avoidance)/config/demo_cases.yaml"/>
    <rosparam param="cpu_nodes" subst_value="true">$(arg cpu_nodes)</rosparam>
  </node>
</launch>
