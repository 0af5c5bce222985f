#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/topic_names.h>

#include <self_collision_avoidance/config_util.h>

#include <cmath>

#include <sstream>
#include <stdexcept>

namespace self_collision_avoidance
{
CycleSourceConfig::Mode readCycleSourceMode(const ros::NodeHandle& pnh, const std::string& name,
                                            CycleSourceConfig::Mode fallback)
{
  XmlRpc::XmlRpcValue value;
  if (!pnh.getParam(name, value))
    return fallback;
  if (value.getType() == XmlRpc::XmlRpcValue::TypeBoolean)
    return static_cast<bool>(value) ? CycleSourceConfig::Mode::JointState : CycleSourceConfig::Mode::Timer;
  if (value.getType() != XmlRpc::XmlRpcValue::TypeString)
    throw ConfigError(pnh.resolveName(name) + ": must be true, false, 'auto', 'joint_state' or 'timer', got '" +
                      value.toXml() + "'");
  try
  {
    return parseCycleSourceMode(static_cast<std::string>(value), pnh.resolveName(name));
  }
  catch (const std::invalid_argument& e)
  {
    throw ConfigError(e.what());
  }
}

YAML::Node toYaml(const XmlRpc::XmlRpcValue& value)
{
  // XmlRpcValue's accessors are non-const.
  XmlRpc::XmlRpcValue& v = const_cast<XmlRpc::XmlRpcValue&>(value);
  YAML::Node node;
  switch (v.getType())
  {
    case XmlRpc::XmlRpcValue::TypeStruct:
      for (auto it = v.begin(); it != v.end(); ++it)
        node[it->first] = toYaml(it->second);
      return node;
    case XmlRpc::XmlRpcValue::TypeArray:
      node = YAML::Node(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i)
        node.push_back(toYaml(v[i]));
      return node;
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return YAML::Node(static_cast<bool>(v));
    case XmlRpc::XmlRpcValue::TypeInt:
      return YAML::Node(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble:
    {
      // Round-trip exactly: yaml-cpp's default double output keeps only 6 digits.
      std::ostringstream out;
      out.precision(17);
      out << static_cast<double>(v);
      return YAML::Node(out.str());
    }
    case XmlRpc::XmlRpcValue::TypeString:
      return YAML::Node(static_cast<std::string>(v));
    default:
      return YAML::Node();
  }
}

bool readRateOverride(const ros::NodeHandle& pnh, const std::string& name, double& rate)
{
  XmlRpc::XmlRpcValue value;
  if (!pnh.getParam(name, value))
    return false;
  double number = 0.0;
  if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    number = static_cast<double>(value);
  else if (value.getType() == XmlRpc::XmlRpcValue::TypeInt)
    number = static_cast<int>(value);
  else
    throw ConfigError(pnh.resolveName(name) + ": must be a number (Hz), got '" + value.toXml() + "'");
  if (!std::isfinite(number) || !(number > 0.0))
    throw ConfigError(pnh.resolveName(name) + ": must be > 0 (Hz), got " + std::to_string(number));
  rate = number;
  return true;
}

LoadedRobot loadRobot(const ros::NodeHandle& nh)
{
  std::string urdf_xml;
  if (!nh.getParam(names::kRobotDescriptionParam, urdf_xml))
    throw std::runtime_error("parameter '" + nh.resolveName(names::kRobotDescriptionParam) +
                             "' (the URDF) is not set");
  XmlRpc::XmlRpcValue config_value;
  if (!nh.getParam(names::kConfigParam, config_value))
    throw std::runtime_error("parameter '" + nh.resolveName(names::kConfigParam) +
                             "' (the robot YAML, config/<robot>.yaml) is not set");
  if (config_value.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    throw std::runtime_error("parameter '" + nh.resolveName(names::kConfigParam) +
                             "' must be a map (load the robot YAML with <rosparam ns=\"sca_config\">)");
  LoadedRobot robot;
  robot.yaml = toYaml(config_value);
  try
  {
    robot.model = std::make_shared<const KinematicModel>(modelFromUrdf(urdf_xml, robot.yaml));
  }
  catch (const ModelError& e)
  {
    throw std::runtime_error("parameter '" + nh.resolveName(names::kRobotDescriptionParam) + "': " + e.what());
  }
  catch (const ConfigError& e)
  {
    throw std::runtime_error("parameter '" + nh.resolveName(names::kConfigParam) + "': " + e.what());
  }
  try
  {
    robot.config = parseRobotConfig(robot.yaml, *robot.model);
  }
  catch (const ConfigError& e)
  {
    throw std::runtime_error("parameter '" + nh.resolveName(names::kConfigParam) + "': " + e.what());
  }
  return robot;
}

}  // namespace self_collision_avoidance
