<launch>
  <!-- The performance run of scripts/bench: the pipeline of bringup.launch (with the kinematic
       simulator at the control rate) plus a LatencyProbeNodelet, which moves the targets through
       the cases of config/demo_cases.yaml and reports latencies, missed control deadlines, CPU
       and zero-copy evidence (src/benchmark/latency_probe_nodelet.cpp).
       standalone:=false: everything in one manager, the probe too (zero-copy).
       standalone:=true: every nodelet in its own process, the probe too (TCPROS). -->
  <arg name="robot" default="humanoid"/>
  <arg name="standalone" default="false"/>
  <arg name="duration" default="60.0" doc="s of measurement after the warm-up"/>
  <arg name="warmup" default="5.0" doc="s before the measurement starts"/>
  <arg name="report_file" default="" doc="where the probe writes its report (YAML)"/>
  <arg name="manager" default="sca_manager"/>
  <arg name="num_worker_threads" default="2" doc="worker threads of the nodelet manager, for what is not the control cycle (markers, diagnostics, services, the stop topic; two, so that one callback that blocks does not hold up the others)"/>
  <arg name="realtime_priority" default="$(optenv SCA_REALTIME_PRIORITY 50)" doc="as bringup.launch"/>
  <arg name="cpu_affinity" default="$(optenv SCA_CPU_AFFINITY auto)" doc="as bringup.launch"/>
  <arg name="cycle_on_joint_state" default="auto" doc="auto, true or false: as bringup.launch"/>
  <arg name="cycle_thread" default="true" doc="as bringup.launch"/>
  <arg name="probe_cycle_thread" default="$(arg cycle_thread)" doc="the probe's subscriptions on the cycle queue (launch/include/latency_probe.launch)"/>
  <arg name="stage_topics" default="false" doc="the probe also measures joint_states and self_distance (more load)"/>
  <arg name="obstacles" default="0" doc="this many external obstacles around the robot (scripts/publish_obstacles; 0: none)"/>

  <include file="$(find self_collision_avoidance)/launch/bringup.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="sim" value="true"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="num_worker_threads" value="$(arg num_worker_threads)"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <arg name="cpu_affinity" value="$(arg cpu_affinity)"/>
    <arg name="cycle_on_joint_state" value="$(arg cycle_on_joint_state)"/>
    <arg name="cycle_thread" value="$(arg cycle_thread)"/>
  </include>
  <node if="$(eval int(arg('obstacles')) > 0)" pkg="self_collision_avoidance" type="publish_obstacles"
        name="publish_obstacles" args="--count $(arg obstacles)" output="log"/>
  <include file="$(find self_collision_avoidance)/launch/include/latency_probe.launch">
    <arg name="stage_topics" value="$(arg stage_topics)"/>
    <arg name="cycle_thread" value="$(arg probe_cycle_thread)"/>
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="warmup" value="$(arg warmup)"/>
    <arg name="report_file" value="$(arg report_file)"/>
    <!-- CPU of the pipeline: the manager, or the four processes of the split pipeline. -->
    <arg name="cpu_nodes" value="$(eval '[self_distance, collision_avoidance, motion_control, kinematic_sim]' if standalone else '[' + manager + ']')"/>
  </include>
</launch>
