<!-- One library per concern: the production pipeline, the kinematic simulator (for running
     without a robot) and the benchmark probe. -->
<class_libraries>
<library path="lib/libsca_nodelets">
  <class name="self_collision_avoidance/SelfDistanceNodelet"
         type="self_collision_avoidance::SelfDistanceNodelet" base_class_type="nodelet::Nodelet">
    <description>Self distance on the two-layer capsule model (paper Section II).</description>
  </class>
  <class name="self_collision_avoidance/CollisionAvoidanceNodelet"
         type="self_collision_avoidance::CollisionAvoidanceNodelet" base_class_type="nodelet::Nodelet">
    <description>Virtual force, joint center, task intervals and red-zone stop (paper Section III.B-C).</description>
  </class>
  <class name="self_collision_avoidance/MotionControlNodelet"
         type="self_collision_avoidance::MotionControlNodelet" base_class_type="nodelet::Nodelet">
    <description>Whole-body motion control with nullspace criteria (paper Section III.A, IV).</description>
  </class>
</library>
<library path="lib/libsca_sim_nodelets">
  <class name="self_collision_avoidance/KinematicSimNodelet"
         type="self_collision_avoidance::KinematicSimNodelet" base_class_type="nodelet::Nodelet">
    <description>Kinematic simulator: integrates joint_command, publishes joint_states.</description>
  </class>
</library>
<library path="lib/libsca_benchmark">
  <class name="self_collision_avoidance/LatencyProbeNodelet"
         type="self_collision_avoidance::LatencyProbeNodelet" base_class_type="nodelet::Nodelet">
    <description>Performance probe (scripts/bench): latency from joint state to avoidance output and joint command, missed control deadlines, CPU, zero-copy evidence.</description>
  </class>
</library>
</class_libraries>
