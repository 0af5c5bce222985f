<?xml version="1.0"?>
<package format="3">
  <name>self_collision_avoidance</name>
  <version>0.1.0</version>
  <description>
    Real-time self-collision avoidance for humanoids by nullspace criteria and task intervals
    (Sugiura, Gienger, Janssen, Goerick, Humanoids 2006), as a ROS 1 nodelet suite: self distance
    on FCL capsules (coarse/fine), collision avoidance (virtual force, joint center, task
    interval, red-zone stop), whole-body motion control and a kinematic simulator.
  </description>
  <maintainer email="sca@example.org">self_collision_avoidance developers</maintainer>
  <license file="LICENSE">BSD-3-Clause</license>
  <author email="sca@example.org">self_collision_avoidance developers</author>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>shape_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>interactive_markers</depend>
  <depend>urdf</depend>
  <depend>liburdfdom-dev</depend>
  <depend>eigen</depend>
  <depend>fcl</depend>
  <depend>octomap</depend>
  <depend>yaml-cpp</depend>
  <!-- fit_capsules: mesh files through assimp, package:// paths through roslib -->
  <depend>assimp-dev</depend>
  <depend>roslib</depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>kdl_parser</test_depend>
  <test_depend>orocos_kdl</test_depend>
  <test_depend>benchmark</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <rosdoc config="rosdoc.yaml"/>
  </export>
</package>
