<launch>
  <!-- Real-time self-collision avoidance (Sugiura et al. 2006): one nodelet manager with the
       self-distance, collision-avoidance, whole-body motion-control and (sim:=true) kinematic
       simulation nodelets, plus robot_state_publisher. README.md lists the arguments. -->
  <arg name="robot" default="humanoid" doc="robot name: urdf/ROBOT.urdf + config/ROBOT.yaml"/>
  <arg name="urdf" default="$(find self_collision_avoidance)/urdf/$(arg robot).urdf" doc="URDF path (overrides robot)"/>
  <arg name="config" default="$(find self_collision_avoidance)/config/$(arg robot).yaml" doc="robot YAML path (overrides robot)"/>
  <arg name="sim" default="true" doc="start the kinematic simulator"/>
  <arg name="display_rate" default="50.0" doc="Hz (sim): the simulator's joint states again on sca/display_joint_states, which robot_state_publisher reads (the pipeline reads joint_states at the control rate); robot_state_publisher publishes /tf at most at its publish_frequency (50 Hz, launch/include/robot.launch)"/>
  <arg name="rviz" default="false" doc="open rviz with the shipped config and the hand-target interactive markers"/>
  <arg name="record" default="false" doc="record a bag of every pipeline topic into record_dir"/>
  <arg name="record_dir" default="$(env HOME)/.ros" doc="folder for the bag (record:=true)"/>
  <arg name="manager" default="sca_manager" doc="nodelet manager name"/>
  <arg name="start_manager" default="true" doc="false: load into an existing manager named by manager"/>
  <arg name="standalone" default="false" doc="every nodelet in its own process (TCPROS) instead of one manager"/>
  <arg name="avoidance" default="true" doc="false: collision avoidance disabled (no virtual force, no task interval; comparison experiments only); the red-zone stop stays"/>
  <arg name="red_zone_stop" default="" doc="empty: the robot YAML's collision_avoidance.red_zone_stop (default true); false: NO red-zone emergency stop (avoidance-off comparison runs in simulation only; warned loudly at start-up)"/>
  <arg name="control_rate" default="" doc="Hz, control cycle of the motion control and step of the simulator; empty: the config's motion_control.control_rate and simulation.rate (1000 Hz)"/>
  <arg name="lockstep" default="false" doc="true (with sim): simulated time on /clock, advanced one control period per computed command (as fast as the pipeline computes)"/>

  <arg name="bond" default="true" doc="false: the loaders keep no bond with the manager, so a nodelet unloaded (and loaded again) through the manager's unload_nodelet / load_nodelet services does not end the launch (test/integration/faults.test)"/>
  <arg name="num_worker_threads" default="2" doc="worker threads of the nodelet manager, for what is not the control cycle (markers, diagnostics, services, the stop topic; two, so that one callback that blocks does not hold up the others)"/>
  <arg name="realtime_priority" default="$(optenv SCA_REALTIME_PRIORITY 50)" doc="0: normal scheduling; 1-99: the manager runs SCHED_FIFO at this priority (needs root or an rtprio limit; where refused: one warning saying what to set, and normal scheduling); lockstep: always normal scheduling"/>
  <arg name="cpu_affinity" default="$(optenv SCA_CPU_AFFINITY auto)" doc="auto: every thread of the manager on the last CPU (when there are several) if it runs at SCHED_FIFO, else any CPU; empty: any CPU; a CPU list (taskset -c, e.g. 1): those CPUs only"/>
  <arg name="cycle_thread" default="true" doc="true: the control cycle's subscriptions of the four nodelets (joint states, self distance, task intervals and joint center, joint commands) on one thread of their own, where each message is taken without a thread hand-off; false: on the manager's worker threads"/>
  <arg name="cycle_on_joint_state" default="auto" doc="auto: the motion control cycles on each joint state while they come at the control rate, on its timer otherwise; true: always on each joint state; false: always on its timer"/>

  <param if="$(arg lockstep)" name="/use_sim_time" value="true"/>

  <include file="$(find self_collision_avoidance)/launch/include/robot.launch">
    <arg name="urdf" value="$(arg urdf)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="joint_states" value="$(eval 'sca/display_joint_states' if sim else 'joint_states')"/>
  </include>
  <include if="$(eval start_manager and not standalone)"
           file="$(find self_collision_avoidance)/launch/include/manager.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="num_worker_threads" value="$(arg num_worker_threads)"/>
    <!-- Lockstep computes as fast as it can: at SCHED_FIFO that would hold its CPU busy. -->
    <arg name="realtime_priority" value="$(eval 0 if lockstep else realtime_priority)"/>
    <arg name="cpu_affinity" value="$(arg cpu_affinity)"/>
  </include>

  <!-- "load CLASS MANAGER" into the manager, or "standalone CLASS" in a process of its own. -->
  <arg name="mode" value="$(eval 'standalone' if standalone else 'load')"/>
  <!-- Lockstep: no bond between loader and manager (bond heartbeats time out on a simulated clock
       that runs faster than the wall clock); the manager is required, so losing it still ends all.
       bond:=false: no bond either (nodelets unloaded and reloaded at run time). -->
  <arg name="into" value="$(eval ('' if standalone else manager) + (' --no-bond' if (lockstep or not bond) and not standalone else ''))"/>
  <node pkg="nodelet" type="nodelet" name="self_distance" output="screen" required="true"
        args="$(arg mode) self_collision_avoidance/SelfDistanceNodelet $(arg into)">
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="cycle_thread" value="$(arg cycle_thread)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="collision_avoidance" output="screen" required="true"
        args="$(arg mode) self_collision_avoidance/CollisionAvoidanceNodelet $(arg into)">
    <param name="enabled" value="$(arg avoidance)"/>
    <param if="$(eval red_zone_stop != '')" name="red_zone_stop" type="bool" value="$(arg red_zone_stop)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="cycle_thread" value="$(arg cycle_thread)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="motion_control" output="screen" required="true"
        args="$(arg mode) self_collision_avoidance/MotionControlNodelet $(arg into)">
    <param if="$(eval control_rate != '')" name="control_rate" type="double" value="$(arg control_rate)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="cycle_thread" value="$(arg cycle_thread)"/>
    <param name="cycle_on_joint_state" value="$(arg cycle_on_joint_state)"/>
  </node>
  <node if="$(arg sim)" pkg="nodelet" type="nodelet" name="kinematic_sim" output="screen" required="true"
        args="$(arg mode) self_collision_avoidance/KinematicSimNodelet $(arg into)">
    <param if="$(eval control_rate != '')" name="control_rate" type="double" value="$(arg control_rate)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="cycle_thread" value="$(arg cycle_thread)"/>
    <param name="display_rate" type="double" value="$(arg display_rate)"/>
  </node>

  <include if="$(arg rviz)" file="$(find self_collision_avoidance)/launch/include/rviz.launch"/>

  <include if="$(arg record)" file="$(find self_collision_avoidance)/launch/include/record.launch">
    <arg name="record_dir" value="$(arg record_dir)"/>
  </include>
</launch>
