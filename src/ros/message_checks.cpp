#include <self_collision_avoidance/ros/message_checks.h>

#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/task_interval.h>

#include <algorithm>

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

namespace
{
bool checkOutputStamp(const ros::Time& stamp, const InputChecks& checks, double now, std::string& error)
{
  if (stamp.isZero())
  {
    error = "header.stamp: zero (an avoidance output carries the stamp of its joint state)";
    return false;
  }
  return checkStamp(stamp.toSec(), now, checks.max_stamp_offset, error);
}
}  // namespace

bool checkTaskIntervalsMsg(const TaskIntervals& msg, const std::vector<std::string>& effectors,
                           const std::string& root_frame, const InputChecks& checks, double now, std::string& error)
{
  if (!msg.header.frame_id.empty() && msg.header.frame_id != root_frame)
  {
    error = "header.frame_id '" + msg.header.frame_id + "': expected the root frame '" + root_frame + "'";
    return false;
  }
  if (!checkOutputStamp(msg.header.stamp, checks, now, error))
    return false;
  if (msg.intervals.size() != effectors.size())
  {
    error = "intervals: " + std::to_string(msg.intervals.size()) + " entries, expected one per effector (" +
            std::to_string(effectors.size()) + ")";
    return false;
  }
  // Nothing is allocated unless refused: this runs on every message at the control rate.
  const auto field = [&](std::size_t k) { return "intervals[" + std::to_string(k) + "]"; };
  for (std::size_t k = 0; k < msg.intervals.size(); ++k)
  {
    const EffectorTaskInterval& m = msg.intervals[k];
    if (std::find(effectors.begin(), effectors.end(), m.effector) == effectors.end())
    {
      error = field(k) + ".effector: unknown effector '" + m.effector + "'";
      return false;
    }
    for (std::size_t j = 0; j < k; ++j)  // a handful of effectors: no set needed
      if (msg.intervals[j].effector == m.effector)
      {
        error = field(k) + ".effector: '" + m.effector + "' repeated";
        return false;
      }
    if (m.has_target && !toEigen(m.target).allFinite())
    {
      error = field(k) + ".target: not finite";
      return false;
    }
    TaskInterval interval;
    interval.lower = toEigen(m.lower);
    interval.upper = toEigen(m.upper);
    interval.displacement = toEigen(m.displacement);
    if (!isValidInterval(interval))
    {
      error = field(k) + ": lower, upper or displacement not finite, or not lower <= 0 <= upper";
      return false;
    }
  }
  return true;
}

bool checkJointCenterStamp(const sensor_msgs::JointState& msg, const InputChecks& checks, double now,
                           std::string& error)
{
  return checkOutputStamp(msg.header.stamp, checks, now, error);
}

}  // namespace self_collision_avoidance
