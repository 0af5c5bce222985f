// Joint groups and the neighbour rule of the pair exclusions (see capsule_fit.h, jointGroups,
// neighbourJoints): a 2- or 3-axis joint (a shoulder, a wrist, a hip) built from revolute joints
// whose axes meet in one point acts as one joint, and the links between its axes are no bodies of
// their own but parts of that joint.
#include <self_collision_avoidance/fitting/capsule_fit.h>
#include <self_collision_avoidance/fitting/detail.h>

#include <Eigen/Dense>

#include <algorithm>

namespace self_collision_avoidance
{
using namespace fitting_detail;

namespace
{
// A revolute joint of the robot: the virtual planar base's yaw (the walking DOF about the vertical)
// turns the whole robot and is part of no joint of its body.
bool rotary(const KinematicModel& model, const Joint& j)
{
  if (model.planarBase() && j.name == model.planarBase()->yaw)
    return false;
  return j.dof >= 0 && (j.type == JointType::Revolute || j.type == JointType::Continuous);
}

// The point nearest to every line (least squares: sum over the lines of (I - d d^T)(p - a) = 0,
// the minimum-norm solution where the lines are parallel) and the largest distance of a line
// from it.
double lineSpread(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& axes,
                  Eigen::Vector3d& centre)
{
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - axes[i] * axes[i].transpose();
    A += P;
    b += P * points[i];
  }
  centre = A.completeOrthogonalDecomposition().solve(b);
  double spread = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const Eigen::Vector3d r = centre - points[i];
    spread = std::max(spread, (r - axes[i] * axes[i].dot(r)).norm());
  }
  return spread;
}

}  // namespace

std::vector<int> rigidBodies(const KinematicModel& model)
{
  std::vector<int> body(model.linkCount());
  for (int l = 0; l < model.linkCount(); ++l)
  {
    int b = l;
    while (model.parentJoint(b) >= 0 && model.joints()[model.parentJoint(b)].dof < 0)
      b = model.parentLink(b);
    body[l] = b;
  }
  return body;
}

namespace
{
// The movable joint nearest the root above the body of `link` (-1: none).
int movableParentJoint(const KinematicModel& model, const std::vector<int>& body, int link)
{
  return model.parentJoint(body[link]);
}
}  // namespace

std::vector<JointGroup> jointGroups(const KinematicModel& model, double tolerance)
{
  KinematicState state = model.makeState();
  model.forwardKinematics(middlePosture(model, 2.0 * kPi), state);
  const std::vector<int> body = rigidBodies(model);
  // Movable joints leaving each rigid body: a group runs on through a body with one of them only
  // (a branching body, the trunk, is a body of its own).
  std::vector<int> movable_children(model.linkCount(), 0);
  for (const Joint& j : model.joints())
    if (j.dof >= 0)
      ++movable_children[body[j.parent_link]];
  std::vector<JointGroup> groups;
  std::vector<int> group_of(model.joints().size(), -1);
  for (std::size_t ji = 0; ji < model.joints().size(); ++ji)
  {
    const Joint& j = model.joints()[ji];
    if (j.dof < 0)
      continue;
    const int prev = movableParentJoint(model, body, j.parent_link);
    const bool chained = prev >= 0 && movable_children[body[j.parent_link]] == 1 && group_of[prev] >= 0;
    if (chained && rotary(model, j) && rotary(model, model.joints()[prev]))
    {
      JointGroup& g = groups[group_of[prev]];
      std::vector<Eigen::Vector3d> points, axes;
      for (int k : g.joints)
      {
        points.push_back(state.joint_positions[k]);
        axes.push_back(state.joint_axes[k]);
      }
      points.push_back(state.joint_positions[ji]);
      axes.push_back(state.joint_axes[ji]);
      Eigen::Vector3d centre;
      const double spread = lineSpread(points, axes, centre);
      if (spread <= tolerance)
      {
        g.joints.push_back(static_cast<int>(ji));
        g.spread = spread;
        g.centre = centre;
        group_of[ji] = group_of[prev];
        continue;
      }
    }
    group_of[ji] = static_cast<int>(groups.size());
    groups.push_back(JointGroup{{static_cast<int>(ji)}, 0.0, state.joint_positions[ji]});
  }
  return groups;
}

std::vector<int> pathJoints(const KinematicModel& model, int link_a, int link_b)
{
  std::vector<int> ancestors_a;
  for (int l = link_a; l >= 0; l = model.parentLink(l))
    ancestors_a.push_back(l);
  std::vector<int> joints;
  int common = link_b;
  for (; std::find(ancestors_a.begin(), ancestors_a.end(), common) == ancestors_a.end();
       common = model.parentLink(common))
    if (model.joints()[model.parentJoint(common)].dof >= 0)
      joints.push_back(model.parentJoint(common));
  for (int l = link_a; l != common; l = model.parentLink(l))
    if (model.joints()[model.parentJoint(l)].dof >= 0)
      joints.push_back(model.parentJoint(l));
  std::sort(joints.begin(), joints.end());
  return joints;
}

int neighbourGroup(const std::vector<JointGroup>& groups, const std::vector<int>& path_joints)
{
  if (path_joints.empty())
    return -1;
  for (std::size_t g = 0; g < groups.size(); ++g)
  {
    const std::vector<int>& in = groups[g].joints;
    // A single joint has no links between axes: its neighbours are the adjacent pairs, and
    // links it turns about a rigid body's other links are left to the separation search.
    if (in.size() < 2)
      continue;
    if (std::all_of(path_joints.begin(), path_joints.end(),
                    [&](int j) { return std::find(in.begin(), in.end(), j) != in.end(); }))
      return static_cast<int>(g);
  }
  return -1;
}

}  // namespace self_collision_avoidance
