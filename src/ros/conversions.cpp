#include <self_collision_avoidance/ros/conversions.h>

namespace self_collision_avoidance
{
namespace
{
void fillNames(const KinematicModel& model, sensor_msgs::JointState& msg)
{
  const auto& dofs = model.dofs();
  msg.name.resize(dofs.size());
  for (std::size_t i = 0; i < dofs.size(); ++i)
    msg.name[i] = dofs[i].name;
}
}  // namespace

void toJointStateMsg(const KinematicModel& model, const Eigen::VectorXd& q, sensor_msgs::JointState& msg)
{
  fillNames(model, msg);
  msg.position.assign(q.data(), q.data() + q.size());
  msg.velocity.clear();
  msg.effort.clear();
}

void toJointStateMsg(const KinematicModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                     sensor_msgs::JointState& msg)
{
  toJointStateMsg(model, q, msg);
  msg.velocity.assign(qdot.data(), qdot.data() + qdot.size());
}

void toJointCommandMsg(const KinematicModel& model, const std::vector<bool>& commanded, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& qdot, sensor_msgs::JointState& msg)
{
  msg.name.clear();
  msg.position.clear();
  msg.velocity.clear();
  msg.effort.clear();
  for (int i = 0; i < model.dofCount(); ++i)
  {
    if (!commanded[static_cast<std::size_t>(i)])
      continue;
    msg.name.push_back(model.dofs()[static_cast<std::size_t>(i)].name);
    msg.position.push_back(q[i]);
    msg.velocity.push_back(qdot[i]);
  }
}

geometry_msgs::Point toPointMsg(const Eigen::Vector3d& v)
{
  geometry_msgs::Point p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}

geometry_msgs::Vector3 toVector3Msg(const Eigen::Vector3d& v)
{
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

Eigen::Vector3d toEigen(const geometry_msgs::Point& p) { return {p.x, p.y, p.z}; }
Eigen::Vector3d toEigen(const geometry_msgs::Vector3& v) { return {v.x, v.y, v.z}; }

std_msgs::ColorRGBA zoneColor(Zone zone, float alpha)
{
  std_msgs::ColorRGBA c;
  c.a = alpha;
  switch (zone)
  {
    case Zone::Free:  // green
      c.r = 0.1f, c.g = 0.8f, c.b = 0.1f;
      break;
    case Zone::Warning:  // orange
      c.r = 1.0f, c.g = 0.55f, c.b = 0.0f;
      break;
    case Zone::Yellow:  // yellow
      c.r = 1.0f, c.g = 0.95f, c.b = 0.0f;
      break;
    case Zone::Red:  // red
      c.r = 0.9f, c.g = 0.0f, c.b = 0.0f;
      break;
  }
  return c;
}

}  // namespace self_collision_avoidance
