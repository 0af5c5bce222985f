// Input checks shared by the nodelets (include/self_collision_avoidance/input_checks.h).
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/input_checks.h>

#include <cmath>
#include <sstream>

namespace self_collision_avoidance
{
InputChecks parseInputChecks(const YAML::Node& node, const std::string& path)
{
  InputChecks checks;
  if (!node.IsDefined() || node.IsNull())
    return checks;
  for (const std::string& key : mapKeys(node, path))
    if (key != "joint_limit_tolerance" && key != "max_target_distance" && key != "max_stamp_offset")
      throw ConfigError(joinPath(path, key) +
                        ": unknown key (expected joint_limit_tolerance, max_target_distance, max_stamp_offset)");
  auto positive = [&](const char* key, double fallback) {
    const double value = optionalDouble(node, key, path, fallback);
    if (!(value > 0.0))
      throw ConfigError(joinPath(path, key) + ": must be > 0, got " + std::to_string(value));
    return value;
  };
  checks.joint_limit_tolerance = positive("joint_limit_tolerance", checks.joint_limit_tolerance);
  checks.max_target_distance = positive("max_target_distance", checks.max_target_distance);
  checks.max_stamp_offset = positive("max_stamp_offset", checks.max_stamp_offset);
  return checks;
}

bool checkFinitePoint(const Eigen::Vector3d& point, std::string& error)
{
  if (point.allFinite())
    return true;
  std::ostringstream out;
  out << "point is not finite (" << point.x() << ", " << point.y() << ", " << point.z() << ")";
  error = out.str();
  return false;
}

bool checkTargetDistance(const Eigen::Vector3d& target, const Eigen::Vector3d& effector, double max_distance,
                         std::string& error)
{
  const double distance = (target - effector).norm();
  if (distance <= max_distance)
    return true;
  std::ostringstream out;
  out << "point is " << distance << " m from the effector (input_checks.max_target_distance " << max_distance
      << " m)";
  error = out.str();
  return false;
}

bool checkStamp(double stamp, double now, double max_offset, std::string& error)
{
  if (stamp == 0.0 || std::abs(stamp - now) <= max_offset)
    return true;
  std::ostringstream out;
  out.precision(12);
  out << "header.stamp " << stamp << " is " << std::abs(stamp - now) << " s " << (stamp < now ? "before" : "after")
      << " now (" << now << "; input_checks.max_stamp_offset " << max_offset << " s)";
  error = out.str();
  return false;
}

}  // namespace self_collision_avoidance
