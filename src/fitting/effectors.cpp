// The trunk of a robot and its arm effectors (see capsule_fit.h, findTrunkLink and
// findArmEffectors).
#include <self_collision_avoidance/fitting/capsule_fit.h>

#include <algorithm>
#include <cctype>
#include <functional>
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

int findTrunkLink(const KinematicModel& model)
{
  const int n = model.linkCount();
  const std::vector<std::vector<int>> children = childLinks(model);
  // Does the subtree hanging from `l` (the joint to its parent included) hold a movable joint?
  std::function<bool(int)> hasMovable = [&](int l) {
    if (movableJointAbove(model, l))
      return true;
    for (int c : children[l])
      if (hasMovable(c))
        return true;
    return false;
  };
  std::function<int(int)> depth = [&](int l) { return model.parentLink(l) < 0 ? 0 : 1 + depth(model.parentLink(l)); };
  int best = -1, best_depth = -1;
  for (int l = 0; l < n; ++l)
  {
    int branches = 0;
    for (int c : children[l])
      if (hasMovable(c))
        ++branches;
    if (branches >= 3 && depth(l) > best_depth)
    {
      best = l;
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
  for (int c : chains.children(trunk))
  {
    const Chain sub = chains.branch(c);
    if (sub.dofs > 0)
      branches.push_back(sub);
  }
  std::stable_sort(branches.begin(), branches.end(), [](const Chain& a, const Chain& b) {
    return a.dofs != b.dofs ? a.dofs > b.dofs : a.links > b.links;
  });
  std::vector<int> frames;
  for (std::size_t i = 0; i < branches.size() && i < 2; ++i)
    frames.push_back(branches[i].leaf);
  return nameEffectors(model, frames, posture);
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

}  // namespace self_collision_avoidance
