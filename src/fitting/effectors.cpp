// The trunk of a robot and its arm effectors (see capsule_fit.h, findTrunkLink and
// findArmEffectors).
#include <self_collision_avoidance/fitting/capsule_fit.h>

#include <limits>

#include <algorithm>
#include <cctype>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>

namespace self_collision_avoidance
{
namespace
{
std::vector<std::vector<int>> childLinks(const KinematicModel& model)
{
  std::vector<std::vector<int>> children(model.linkCount());
  for (int l = 0; l < model.linkCount(); ++l)
    if (model.parentLink(l) >= 0)
      children[model.parentLink(l)].push_back(l);
  return children;
}

// Does the joint from link l to its parent have a DOF?
bool movableJointAbove(const KinematicModel& model, int l)
{
  const int j = model.parentJoint(l);
  return j >= 0 && model.joints()[j].dof >= 0;
}

std::string sideName(const KinematicModel& model, int trunk, int frame, const Eigen::VectorXd& posture)
{
  KinematicState state = model.makeState();
  model.forwardKinematics(posture, state);
  const Eigen::Isometry3d& trunk_pose = state.link_poses[trunk >= 0 ? trunk : model.rootLink()];
  const double y = (trunk_pose.inverse() * state.link_poses[frame].translation()).y();
  if (y > 1e-6)
    return "left_arm";
  if (y < -1e-6)
    return "right_arm";
  return "";
}

std::string topicSafe(const std::string& link)
{
  std::string name;
  for (char c : link)
    name += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(static_cast<unsigned char>(c)))
                                                        : '_';
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0])))
    name = "effector_" + name;
  return name;
}

std::vector<Effector> nameEffectors(const KinematicModel& model, const std::vector<int>& frames,
                                    const Eigen::VectorXd& posture)
{
  const int trunk = findTrunkLink(model);
  std::vector<Effector> out;
  std::set<std::string> used;
  for (int f : frames)
  {
    Effector e;
    e.frame = model.linkName(f);
    e.link_index = f;
    e.name = sideName(model, trunk, f, posture);
    if (e.name.empty() || used.count(e.name))
      e.name = topicSafe(e.frame);
    used.insert(e.name);
    out.push_back(e);
  }
  // Left first, as the hand-written configs list them.
  std::stable_sort(out.begin(), out.end(),
                   [](const Effector& a, const Effector& b) { return a.name == "left_arm" && b.name != "left_arm"; });
  return out;
}

// The deepest chain from a link down: (DOFs, links) and its leaf; DOFs count first.
struct Chain
{
  int dofs = 0;
  int links = 0;
  int leaf = -1;
};

class Chains
{
public:
  explicit Chains(const KinematicModel& model) : model_(model), children_(childLinks(model)) {}

  // The deepest chain below link l (l itself not counted).
  Chain below(int l) const
  {
    Chain best{0, 0, l};
    for (int c : children_[l])
    {
      const Chain sub = branch(c);
      if (sub.dofs > best.dofs || (sub.dofs == best.dofs && sub.links > best.links))
        best = sub;
    }
    return best;
  }

  // The deepest chain through child link c, c and its joint counted.
  Chain branch(int c) const
  {
    Chain sub = below(c);
    sub.dofs += movableJointAbove(model_, c) ? 1 : 0;
    sub.links += 1;
    return sub;
  }

  const std::vector<int>& children(int l) const { return children_[l]; }

private:
  const KinematicModel& model_;
  const std::vector<std::vector<int>> children_;
};
}  // namespace

namespace
{
// Does the subtree hanging from `l` (the joint to its parent included) hold a movable joint?
bool hasMovable(const KinematicModel& model, const std::vector<std::vector<int>>& children, int l)
{
  if (movableJointAbove(model, l))
    return true;
  for (int c : children[static_cast<std::size_t>(l)])
    if (hasMovable(model, children, c))
      return true;
  return false;
}

int movableBranches(const KinematicModel& model, const std::vector<std::vector<int>>& children, int l)
{
  int branches = 0;
  for (int c : children[static_cast<std::size_t>(l)])
    if (hasMovable(model, children, c))
      ++branches;
  return branches;
}
}  // namespace

LegTest::LegTest(const KinematicModel& model, const Eigen::VectorXd& posture) : model_(model), children_(childLinks(model))
{
  KinematicState state = model.makeState();
  model.forwardKinematics(posture.size() == model.dofCount() ? posture : state.q, state);
  for (const Eigen::Isometry3d& pose : state.link_poses)
    z_.push_back(pose.translation().z());
  // The reference is the first branching of the movable tree from the root (a pelvis).
  int reference = model.urdfRootLink();
  for (int l = 0; l < model.linkCount(); ++l)
    if (movableBranches(model, children_, l) >= 2)
    {
      reference = l;
      break;
    }
  const double lowest = *std::min_element(z_.begin(), z_.end());
  level_ = 0.5 * (z_[static_cast<std::size_t>(reference)] + lowest);
}

bool LegTest::isLeg(int link) const { return lowestBelow(link) < level_; }

double LegTest::lowestBelow(int link) const
{
  double lowest = z_[static_cast<std::size_t>(link)];
  for (int c : children_[static_cast<std::size_t>(link)])
    lowest = std::min(lowest, lowestBelow(c));
  return lowest;
}

int findTrunkLink(const KinematicModel& model)
{
  const LegTest legs(model, Eigen::VectorXd());
  const std::vector<std::vector<int>> children = childLinks(model);
  const Chains chains(model);
  std::function<int(int)> depth = [&](int l) { return model.parentLink(l) < 0 ? 0 : 1 + depth(model.parentLink(l)); };
  // The link whose two largest branches that are not legs hold the most DOFs (the arms meet
  // there); deeper wins a tie.
  int best = -1, best_dofs = 0, best_depth = -1;
  for (int l = 0; l < model.linkCount(); ++l)
  {
    std::vector<int> dofs;
    for (int c : children[static_cast<std::size_t>(l)])
      if (!legs.isLeg(c) && hasMovable(model, children, c))
        dofs.push_back(chains.branch(c).dofs);
    if (dofs.size() < 2)
      continue;
    std::sort(dofs.rbegin(), dofs.rend());
    const int sum = dofs[0] + dofs[1];
    if (sum > best_dofs || (sum == best_dofs && depth(l) > best_depth))
    {
      best = l;
      best_dofs = sum;
      best_depth = depth(l);
    }
  }
  return best;
}

std::vector<int> trunkChain(const KinematicModel& model)
{
  std::vector<int> out;
  for (int l = findTrunkLink(model); l >= 0; l = model.parentLink(l))
    out.push_back(l);
  return out;
}

std::vector<Effector> findArmEffectors(const KinematicModel& model, const Eigen::VectorXd& posture)
{
  const int trunk = findTrunkLink(model);
  if (trunk < 0)
    return {};
  const Chains chains(model);
  std::vector<Chain> branches;
  const LegTest legs(model, Eigen::VectorXd());
  for (int c : chains.children(trunk))
  {
    if (legs.isLeg(c))
      continue;
    const Chain sub = chains.branch(c);
    if (sub.dofs > 0)
      branches.push_back(sub);
  }
  std::stable_sort(branches.begin(), branches.end(), [](const Chain& a, const Chain& b) {
    return a.dofs != b.dofs ? a.dofs > b.dofs : a.links > b.links;
  });
  std::vector<int> frames;
  const std::vector<std::vector<int>> children = childLinks(model);
  for (std::size_t i = 0; i < branches.size() && i < 2; ++i)
  {
    // Along the arm, the hand is where the chain splits into fingers.
    std::vector<int> path;
    for (int l = branches[i].leaf; l >= 0 && l != trunk; l = model.parentLink(l))
      path.insert(path.begin(), l);
    int frame = branches[i].leaf;
    for (int l : path)
      if (movableBranches(model, children, l) >= 2)
      {
        frame = l;
        break;
      }
    frames.push_back(frame);
  }
  return nameEffectors(model, frames, posture);
}

std::vector<int> fingerLinks(const KinematicModel& model, int hand)
{
  const std::vector<std::vector<int>> children = childLinks(model);
  std::vector<int> out;
  if (hand < 0 || movableBranches(model, children, hand) < 2)
    return out;
  std::vector<int> stack = children[static_cast<std::size_t>(hand)];
  while (!stack.empty())
  {
    const int l = stack.back();
    stack.pop_back();
    out.push_back(l);
    for (int c : children[static_cast<std::size_t>(l)])
      stack.push_back(c);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Effector> namedEffectors(const KinematicModel& model, const std::vector<std::string>& frames,
                                     const Eigen::VectorXd& posture)
{
  std::vector<int> links;
  for (const std::string& f : frames)
  {
    const int l = model.linkIndex(f);
    if (l < 0)
      throw std::invalid_argument("--effector " + f + ": no such link in the URDF");
    links.push_back(l);
  }
  return nameEffectors(model, links, posture);
}

std::vector<bool> commandedDofs(const KinematicModel& model, const std::vector<Effector>& effectors)
{
  const LegTest legs(model, Eigen::VectorXd());
  auto beyondEffector = [&](int link) {
    for (const Effector& e : effectors)
      for (int l = model.parentLink(link); l >= 0; l = model.parentLink(l))
        if (l == e.link_index)
          return true;
    return false;
  };
  std::vector<bool> commanded(static_cast<std::size_t>(model.dofCount()), false);
  for (const Joint& j : model.joints())
  {
    if (j.dof < 0 || commanded[static_cast<std::size_t>(j.dof)])
      continue;
    bool moves_effector = false;
    for (const Effector& e : effectors)
      moves_effector = moves_effector || model.dofMovesLink(j.dof, e.link_index);
    // Besides the arms and the trunk below them: the head and other branches that are neither
    // legs nor fingers.
    if (moves_effector || (!beyondEffector(j.child_link) && !legs.isLeg(j.child_link)))
      commanded[static_cast<std::size_t>(j.dof)] = true;
  }
  return commanded;
}

}  // namespace self_collision_avoidance
