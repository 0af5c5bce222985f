#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/input_checks.h>

namespace self_collision_avoidance
{
std::unique_ptr<JointNameMap> makeJointStateMap(const KinematicModel& model, const InputChecks& checks)
{
  auto map = std::make_unique<JointNameMap>(model);
  map->setLimitTolerance(checks.joint_limit_tolerance);
  return map;
}

bool readJointState(JointNameMap& map, const sensor_msgs::JointState& msg, const InputChecks& checks, double now,
                    Eigen::VectorXd& q, std::string& error)
{
  const double stamp = msg.header.stamp.toSec();
  if (!checkStamp(stamp, now, checks.max_stamp_offset, error))
    return false;
  return map.read(msg.name, msg.position, stamp, q, error);
}

bool checkTargetMsg(const geometry_msgs::PointStamped& msg, const InputChecks& checks, double now,
                    std::string& error)
{
  if (!checkFinitePoint(toEigen(msg.point), error))
    return false;
  if (msg.header.frame_id.empty())
  {
    error = "header.frame_id is empty (give the frame of the point)";
    return false;
  }
  return checkStamp(msg.header.stamp.toSec(), now, checks.max_stamp_offset, error);
}

}  // namespace self_collision_avoidance
