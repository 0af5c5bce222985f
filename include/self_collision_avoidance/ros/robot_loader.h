/// @file
/// Loading the robot for a nodelet: the URDF from the parameter robot_description and the robot
/// YAML from the parameter namespace sca_config (launch/include/robot.launch sets both), parsed by
/// the core.
#pragma once

#include <self_collision_avoidance/cycle_source.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

namespace self_collision_avoidance
{
/// The robot a nodelet loaded: model, parsed config and the whole YAML.
struct LoadedRobot
{
  std::shared_ptr<const KinematicModel> model;
  RobotConfig config;
  YAML::Node yaml;  ///< the whole robot YAML, for the sections of the other modules
};

/// Throws std::runtime_error with a message that names the parameter or the YAML entry at fault.
LoadedRobot loadRobot(const ros::NodeHandle& nh);

/// A private rate override in Hz (e.g. ~control_rate): false when the parameter is not set, else
/// true with `rate` set; throws ConfigError naming the parameter when it is not a number > 0.
bool readRateOverride(const ros::NodeHandle& pnh, const std::string& name, double& rate);

/// The cycle source of a private parameter (e.g. ~cycle_on_joint_state): true or "joint_state",
/// false or "timer", "auto"; not set: `fallback`. Throws ConfigError naming the parameter for
/// anything else.
CycleSourceConfig::Mode readCycleSourceMode(const ros::NodeHandle& pnh, const std::string& name,
                                            CycleSourceConfig::Mode fallback);

/// The parameter server's value as a YAML node (maps, lists, scalars), for the core's parsers.
YAML::Node toYaml(const XmlRpc::XmlRpcValue& value);

}  // namespace self_collision_avoidance
