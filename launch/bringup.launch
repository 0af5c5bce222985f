<launch>
  <!-- Real-time self-collision avoidance (Sugiura et al. 2006): one nodelet manager with the
       self-distance, collision-avoidance, whole-body motion-control and (sim:=true) kinematic
       simulation nodelets, plus robot_state_publisher. See the README for the arguments. -->
  <arg name="robot" default="humanoid" doc="robot name: urdf/ROBOT.urdf + config/ROBOT.yaml"/>
  <arg name="urdf" default="$(find self_collision_avoidance)/urdf/$(arg robot).urdf" doc="URDF path (overrides robot)"/>
  <arg name="config" default="$(find self_collision_avoidance)/config/$(arg robot).yaml" doc="robot YAML path (overrides robot)"/>
  <arg name="sim" default="true" doc="start the kinematic simulator"/>
  <arg name="rviz" default="false" doc="open rviz with the shipped config and the hand-target interactive markers"/>
  <arg name="record" default="false" doc="record a bag of every pipeline topic into record_dir"/>
  <arg name="record_dir" default="$(env HOME)/.ros" doc="folder for the bag (record:=true)"/>
  <arg name="manager" default="sca_manager" doc="nodelet manager name"/>
  <arg name="start_manager" default="true" doc="false: load into an existing manager named by manager"/>
  <arg name="standalone" default="false" doc="every nodelet in its own process (TCPROS) instead of one manager"/>
  <arg name="avoidance" default="true" doc="false: collision avoidance disabled (comparison experiments only)"/>
  <arg name="num_worker_threads" default="4" doc="worker threads of the nodelet manager"/>
  <arg name="cycle_on_joint_state" default="false" doc="true: the motion control cycles on each joint state instead of on its timer"/>

  <include file="$(find self_collision_avoidance)/launch/include/robot.launch">
    <arg name="urdf" value="$(arg urdf)"/>
    <arg name="config" value="$(arg config)"/>
  </include>
  <include if="$(eval start_manager and not standalone)"
           file="$(find self_collision_avoidance)/launch/include/manager.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="num_worker_threads" value="$(arg num_worker_threads)"/>
  </include>

  <!-- "load CLASS MANAGER" into the manager, or "standalone CLASS" in a process of its own. -->
  <arg name="mode" value="$(eval 'standalone' if standalone else 'load')"/>
  <arg name="into" value="$(eval '' if standalone else manager)"/>
  <node pkg="nodelet" type="nodelet" name="self_distance" output="screen" required="true"
        args="$(arg mode) self_collision_avoidance/SelfDistanceNodelet $(arg into)"/>
  <node pkg="nodelet" type="nodelet" name="collision_avoidance" output="screen" required="true"
        args="$(arg mode) self_collision_avoidance/CollisionAvoidanceNodelet $(arg into)">
    <param name="enabled" value="$(arg avoidance)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="motion_control" output="screen" required="true"
        args="$(arg mode) self_collision_avoidance/MotionControlNodelet $(arg into)">
    <param name="cycle_on_joint_state" value="$(arg cycle_on_joint_state)"/>
  </node>
  <node if="$(arg sim)" pkg="nodelet" type="nodelet" name="kinematic_sim" output="screen" required="true"
        args="$(arg mode) self_collision_avoidance/KinematicSimNodelet $(arg into)"/>

  <group if="$(arg rviz)">
    <node pkg="self_collision_avoidance" type="target_markers" name="target_markers" output="screen">
      <param name="marker_scale" value="0.06"/>
    </node>
    <node pkg="rviz" type="rviz" name="rviz" args="-d $(find self_collision_avoidance)/rviz/sca.rviz"/>
  </group>

  <node if="$(arg record)" pkg="rosbag" type="record" name="sca_record" output="screen"
        args="-o $(arg record_dir)/sca --regex '/(joint_states|joint_command|self_distance|joint_center|task_intervals|emergency_stop|avoidance_state|walk_request|tf|tf_static|sca/markers|.*/target|.*/clear_target)'"/>
</launch>
