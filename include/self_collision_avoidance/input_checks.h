/// @file
/// Checks of the inputs every nodelet receives ("bad input"): what is refused, with a
/// message naming the field. ROS-free; the nodelets call them through src/ros/message_checks.cpp.
///
/// A refused input never reaches the algorithm: the last valid value stays in force (targets,
/// joint center) or the component holds (joint states: the motion control commands from the last
/// valid measurement and holds once it is older than motion_control.joint_state_timeout; the self
/// distance publishes nothing, so the avoidance holds its outputs).
#pragma once

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <string>

namespace self_collision_avoidance
{
/// YAML section input_checks of the robot config (config/humanoid.yaml documents every entry).
/// Optional: a missing section or entry keeps the value below, which is the shipped one.
struct InputChecks
{
  double joint_limit_tolerance = 0.01;  ///< rad or m: a measured position further outside its URDF
                                        ///< limits is refused
  double max_target_distance = 5.0;     ///< m: a target further than this from the effector's
                                        ///< current position is refused
  double max_stamp_offset = 10.0;       ///< s: a stamp further than this from now is refused
};

/// Throws ConfigError naming the entry (unknown key, a number that is not > 0). `node` may be
/// undefined (then the defaults).
InputChecks parseInputChecks(const YAML::Node& node, const std::string& path);

/// Each returns true when the input is acceptable, else false with `error` naming the problem.
/// All three coordinates finite.
bool checkFinitePoint(const Eigen::Vector3d& point, std::string& error);
/// |target - effector| <= max_distance.
bool checkTargetDistance(const Eigen::Vector3d& target, const Eigen::Vector3d& effector, double max_distance,
                         std::string& error);
/// |stamp - now| <= max_offset (s). A zero stamp means "now" (as `rostopic pub` sends it): accepted.
bool checkStamp(double stamp, double now, double max_offset, std::string& error);

}  // namespace self_collision_avoidance
