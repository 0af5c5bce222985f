// Forward kinematics and Jacobians of a KinematicModel (root frame), and its queries; the model
// itself is built from URDF in kinematics_urdf.cpp.
#include <self_collision_avoidance/kinematics.h>

#include <algorithm>
#include <stdexcept>

namespace self_collision_avoidance
{
namespace
{
bool isRotational(JointType type) { return type == JointType::Revolute || type == JointType::Continuous; }
}  // namespace

int KinematicModel::dofIndex(const std::string& name) const
{
  for (std::size_t i = 0; i < dofs_.size(); ++i)
    if (dofs_[i].name == name)
      return static_cast<int>(i);
  return -1;
}

Eigen::VectorXd KinematicModel::lowerLimits() const
{
  Eigen::VectorXd limits(dofCount());
  for (int i = 0; i < dofCount(); ++i)
    limits[i] = dofs_[i].lower;
  return limits;
}

Eigen::VectorXd KinematicModel::upperLimits() const
{
  Eigen::VectorXd limits(dofCount());
  for (int i = 0; i < dofCount(); ++i)
    limits[i] = dofs_[i].upper;
  return limits;
}

Eigen::VectorXd KinematicModel::velocityLimits() const
{
  Eigen::VectorXd limits(dofCount());
  for (int i = 0; i < dofCount(); ++i)
    limits[i] = dofs_[i].max_velocity;
  return limits;
}

int KinematicModel::linkIndex(const std::string& name) const
{
  for (std::size_t i = 0; i < link_names_.size(); ++i)
    if (link_names_[i] == name)
      return static_cast<int>(i);
  return -1;
}

bool KinematicModel::dofMovesLink(int dof, int link) const
{
  if (link < 0 || link >= linkCount() || dof < 0 || dof >= dofCount())
    return false;
  for (int joint : link_chain_joints_[link])
    if (joints_[joint].dof == dof)
      return true;
  return false;
}

std::vector<int> KinematicModel::linksBetween(int a, int b) const
{
  if (a < 0 || a >= linkCount() || b < 0 || b >= linkCount())
    throw std::out_of_range("KinematicModel::linksBetween: link index out of range");
  // The chains of joints from the root hold one joint per level, so their lengths are depths.
  std::vector<int> from_a;  // a's side, a excluded, up to the common ancestor
  std::vector<int> from_b;
  int x = a;
  int y = b;
  while (link_chain_joints_[x].size() > link_chain_joints_[y].size())
  {
    x = parent_link_[x];
    from_a.push_back(x);
  }
  while (link_chain_joints_[y].size() > link_chain_joints_[x].size())
  {
    y = parent_link_[y];
    from_b.push_back(y);
  }
  while (x != y)
  {
    x = parent_link_[x];
    y = parent_link_[y];
    from_a.push_back(x);
    from_b.push_back(y);
  }
  // Now x == y is the common ancestor and sits at the end of one or both lists; keep it once,
  // and drop it where it is an end point (a or b itself).
  if (!from_b.empty() && !from_a.empty())
    from_b.pop_back();
  std::vector<int> path = from_a;
  path.insert(path.end(), from_b.rbegin(), from_b.rend());
  path.erase(std::remove_if(path.begin(), path.end(), [&](int link) { return link == a || link == b; }),
             path.end());
  return path;
}

KinematicState KinematicModel::makeState() const
{
  KinematicState state;
  state.q = Eigen::VectorXd::Zero(dofCount());
  for (int i = 0; i < dofCount(); ++i)
    state.q[i] = std::min(std::max(0.0, dofs_[i].lower), dofs_[i].upper);
  state.link_poses.assign(link_names_.size(), Eigen::Isometry3d::Identity());
  state.joint_axes.assign(joints_.size(), Eigen::Vector3d::Zero());
  state.joint_positions.assign(joints_.size(), Eigen::Vector3d::Zero());
  const Eigen::VectorXd q = state.q;
  forwardKinematics(q, state);
  return state;
}

void KinematicModel::forwardKinematics(const Eigen::VectorXd& q, KinematicState& state) const
{
  if (q.size() != dofCount())
    throw std::invalid_argument("KinematicModel::forwardKinematics: q has the wrong size");
  if (state.link_poses.size() != link_names_.size() || state.joint_axes.size() != joints_.size() ||
      state.joint_positions.size() != joints_.size() || state.q.size() != dofCount())
    throw std::invalid_argument("KinematicModel::forwardKinematics: state not made by makeState() of this model");
  state.q = q;  // same size: no allocation
  state.link_poses[0].setIdentity();
  for (std::size_t i = 0; i < joints_.size(); ++i)
  {
    const Joint& joint = joints_[i];
    // The joint frame in the root frame; the joint's motion acts in it.
    const Eigen::Isometry3d joint_frame = state.link_poses[joint.parent_link] * joint.origin;
    state.joint_positions[i] = joint_frame.translation();
    state.joint_axes[i] = joint_frame.linear() * joint.axis;
    Eigen::Isometry3d& child = state.link_poses[joint.child_link];
    if (joint.dof < 0)
    {
      child = joint_frame;
      continue;
    }
    const double position = joint.multiplier * q[joint.dof] + joint.offset;
    if (joint.type == JointType::Prismatic)
    {
      child = joint_frame;
      child.translation() += state.joint_axes[i] * position;
    }
    else
    {
      child.linear() = joint_frame.linear() * Eigen::AngleAxisd(position, joint.axis).toRotationMatrix();
      child.translation() = joint_frame.translation();
    }
  }
}

void KinematicModel::pointJacobian(const KinematicState& state, int link, const Eigen::Vector3d& point,
                                   Eigen::Ref<Eigen::MatrixXd> J) const
{
  if (link < 0 || link >= linkCount())
    throw std::out_of_range("KinematicModel::pointJacobian: link index out of range");
  if (J.rows() != 3 || J.cols() != dofCount())
    throw std::invalid_argument("KinematicModel::pointJacobian: J must be 3 x dofCount()");
  J.setZero();
  for (int index : link_chain_joints_[link])
  {
    const Joint& joint = joints_[index];
    if (joint.dof < 0)
      continue;
    const Eigen::Vector3d& axis = state.joint_axes[index];
    // Several joints may be driven by one DOF (mimic): their contributions add up.
    if (isRotational(joint.type))
      J.col(joint.dof) += joint.multiplier * axis.cross(point - state.joint_positions[index]);
    else
      J.col(joint.dof) += joint.multiplier * axis;
  }
}

void KinematicModel::spatialJacobian(const KinematicState& state, int link, const Eigen::Vector3d& point,
                                     Eigen::Ref<Eigen::MatrixXd> J) const
{
  if (link < 0 || link >= linkCount())
    throw std::out_of_range("KinematicModel::spatialJacobian: link index out of range");
  if (J.rows() != 6 || J.cols() != dofCount())
    throw std::invalid_argument("KinematicModel::spatialJacobian: J must be 6 x dofCount()");
  // Linear rows: the point Jacobian; angular rows: the axes of the rotational joints.
  pointJacobian(state, link, point, J.topRows(3));
  J.bottomRows(3).setZero();
  for (int index : link_chain_joints_[link])
  {
    const Joint& joint = joints_[index];
    if (joint.dof >= 0 && isRotational(joint.type))
      J.block<3, 1>(3, joint.dof) += joint.multiplier * state.joint_axes[index];
  }
}

}  // namespace self_collision_avoidance
