/// @file
/// Every topic, service and parameter name of the pipeline, in one place (relative names: they
/// resolve in the launch namespace). Units of the data are in the message definitions.
#pragma once

#include <cstdint>

namespace self_collision_avoidance
{
namespace names
{
/// Publisher queue sizes. A roscpp publisher's queue is the outgoing queue of each network
/// subscriber only (another process: rosbag, rostopic, a rostest node, plotting); a nodelet in the
/// same manager gets the message pointer itself and keeps the freshest (its subscriber queue, 1),
/// whatever this is. The data topics keep 1 s of the 1 kHz control cycle for a network subscriber
/// that falls behind, so that a recording loses no message unless it lags by more than that;
/// markers only ever matter as the latest.
constexpr std::uint32_t kRecordedQueueSize = 1000;
constexpr std::uint32_t kLatestOnlyQueueSize = 1;

/// Topics.
constexpr char kJointStates[] = "joint_states";      ///< sensor_msgs/JointState: rad, m, rad/s
/// The kinematic simulator's joint states again at ~display_rate, for robot_state_publisher and
/// other processes that only display them (each 1 kHz message to another process costs the
/// manager a wake-up of its network thread).
constexpr char kDisplayJointStates[] = "sca/display_joint_states";
constexpr char kJointCommand[] = "joint_command";    ///< sensor_msgs/JointState: position + velocity
constexpr char kSelfDistance[] = "self_distance";    ///< SelfDistance: m, root frame
constexpr char kObstacles[] = "obstacles";            ///< Obstacles: any tf frame, m
constexpr char kObstacleCloud[] = "obstacle_cloud";   ///< sensor_msgs/PointCloud2: any tf frame, m
constexpr char kJointCenter[] = "joint_center";      ///< sensor_msgs/JointState: q~ (rad, m)
constexpr char kTaskIntervals[] = "task_intervals";  ///< TaskIntervals: m, root frame
constexpr char kEmergencyStop[] = "emergency_stop";  ///< std_msgs/Bool, latched
constexpr char kAvoidanceState[] = "avoidance_state";  ///< AvoidanceState
constexpr char kWalkRequest[] = "walk_request";      ///< geometry_msgs/TwistStamped: m/s, rad/s
constexpr char kMarkers[] = "sca/markers";           ///< visualization_msgs/MarkerArray
/// Per effector: "<effector>/target" (geometry_msgs/PointStamped, any tf frame) and
/// "<effector>/clear_target" (std_msgs/Empty: drop the target, back to the rest posture).
constexpr char kTargetSuffix[] = "target";
constexpr char kClearTargetSuffix[] = "clear_target";

/// Services.
constexpr char kCheckConfiguration[] = "check_configuration";    ///< CheckConfiguration
constexpr char kResetEmergencyStop[] = "reset_emergency_stop";   ///< ResetEmergencyStop

/// Parameters (in the namespace of the nodelets).
constexpr char kRobotDescriptionParam[] = "robot_description";  ///< URDF text
constexpr char kConfigParam[] = "sca_config";  ///< the robot YAML (config/<robot>.yaml), loaded by rosparam
/// Private, optional (bringup.launch control_rate:=): overrides motion_control.control_rate in the
/// MotionControlNodelet and simulation.rate in the KinematicSimNodelet (Hz).
constexpr char kControlRateParam[] = "control_rate";
/// Private parameter of the collision avoidance nodelet: the reason of a latched emergency stop
/// not reset yet (absent: none). Written when the stop latches, deleted on its reset; a restarted
/// nodelet that finds it starts latched.
constexpr char kLatchedStopParam[] = "latched_stop";

}  // namespace names
}  // namespace self_collision_avoidance
