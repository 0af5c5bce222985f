// The kinematic tree of a KinematicModel from URDF (urdfdom).
//
// The tree is rebuilt from the URDF's joint list rather than taken from urdfdom's link pointers:
// urdfdom accepts some graphs that are not trees (a link that is the child of two joints, a
// cycle disconnected from the root), and a hand-built urdf::ModelInterface may be anything.
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/config_util.h>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

namespace self_collision_avoidance
{
namespace
{
// Collects urdfdom's error messages while it parses (urdfdom reports failures only through
// console_bridge and returns a null model); everything else goes on to the handler that was
// installed before. console_bridge keeps one process-wide handler and calls it under its own
// lock, so: one handler object that is never destroyed (console_bridge may hold on to it), one
// capture at a time (capture_mutex), and log() takes no lock of ours (no lock-order inversion).
class CapturingOutputHandler : public console_bridge::OutputHandler
{
public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* filename,
           int line) override
  {
    if (capturing_ && level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
    {
      if (!errors_.empty())
        errors_ += "; ";
      errors_ += text;
    }
    else if (console_bridge::OutputHandler* previous = previous_)
    {
      previous->log(text, level, filename, line);
    }
  }

  // Runs parse() with the handler installed; returns urdfdom's error messages.
  template <typename Parse>
  std::string capture(Parse&& parse)
  {
    std::lock_guard<std::mutex> guard(capture_mutex_);
    console_bridge::OutputHandler* current = console_bridge::getOutputHandler();
    if (current != this)
      previous_ = current;
    errors_.clear();
    capturing_ = true;
    console_bridge::useOutputHandler(this);
    try
    {
      parse();
    }
    catch (...)
    {
      console_bridge::useOutputHandler(previous_);
      capturing_ = false;
      throw;
    }
    // Restored under console_bridge's lock: no log() of ours runs after this line.
    console_bridge::useOutputHandler(previous_);
    capturing_ = false;
    return errors_;
  }

  static CapturingOutputHandler& instance()
  {
    static CapturingOutputHandler* handler = new CapturingOutputHandler();  // never destroyed
    return *handler;
  }

private:
  CapturingOutputHandler() = default;

  std::mutex capture_mutex_;
  std::atomic<console_bridge::OutputHandler*> previous_{nullptr};
  std::atomic<bool> capturing_{false};
  std::string errors_;
};

std::string quoted(const std::string& name) { return "'" + name + "'"; }

const char* urdfTypeName(int type)
{
  switch (type)
  {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose)
{
  Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  const double norm = rotation.norm();
  if (!(norm > 0.0) || !std::isfinite(norm))
    rotation = Eigen::Quaterniond::Identity();
  else
    rotation.normalize();
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = rotation.toRotationMatrix();
  transform.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return transform;
}

void checkFinite(const Eigen::Isometry3d& origin, const std::string& joint)
{
  if (!origin.matrix().allFinite())
    throw ModelError("URDF joint " + quoted(joint) + ": <origin> is not finite");
}

// The URDF's joints by link: child link -> the joints that name it as child (a tree has at most
// one), parent link -> the joints that name it as parent.
struct JointsByLink
{
  std::map<std::string, std::vector<urdf::JointConstSharedPtr>> parent_joints_of;
  std::map<std::string, std::vector<urdf::JointConstSharedPtr>> child_joints_of;
};

// The kinematic tree in depth-first order from the root (KinematicModel's members of the same
// names), and the URDF joint of each joint.
struct DepthFirstTree
{
  std::vector<std::string> link_names;
  std::vector<int> parent_link;
  std::vector<int> parent_joint;
  std::vector<std::vector<int>> link_chain_joints;
  std::vector<Joint> joints;
  std::vector<urdf::JointConstSharedPtr> urdf_joints;  // parallel to joints
};

// Every joint names links of the model, and no link is the child of two joints.
JointsByLink jointsByLink(const urdf::ModelInterface& model)
{
  JointsByLink by_link;
  for (const auto& entry : model.joints_)
  {
    const urdf::JointConstSharedPtr& joint = entry.second;
    if (!joint)
      throw ModelError("URDF joint " + quoted(entry.first) + " is empty");
    if (model.links_.count(joint->parent_link_name) == 0)
      throw ModelError("URDF joint " + quoted(joint->name) + ": unknown parent link " +
                       quoted(joint->parent_link_name));
    if (model.links_.count(joint->child_link_name) == 0)
      throw ModelError("URDF joint " + quoted(joint->name) + ": unknown child link " +
                       quoted(joint->child_link_name));
    by_link.parent_joints_of[joint->child_link_name].push_back(joint);
    by_link.child_joints_of[joint->parent_link_name].push_back(joint);
  }
  for (const auto& entry : by_link.parent_joints_of)
  {
    if (entry.second.size() > 1)
      throw ModelError("URDF link " + quoted(entry.first) + " is the child of two joints, " +
                       quoted(entry.second[0]->name) + " and " + quoted(entry.second[1]->name) +
                       ": the joints form a loop (a tree link has one parent joint)");
  }
  return by_link;
}

// The one link that is no joint's child.
std::string rootLinkName(const urdf::ModelInterface& model, const JointsByLink& by_link)
{
  std::vector<std::string> roots;
  for (const auto& entry : model.links_)
    if (by_link.parent_joints_of.count(entry.first) == 0)
      roots.push_back(entry.first);
  if (roots.empty())
    throw ModelError("URDF has no root link: every link is the child of a joint, so the joints form a loop");
  if (roots.size() > 1)
  {
    std::string list;
    for (const std::string& root : roots)
      list += (list.empty() ? "" : ", ") + quoted(root);
    throw ModelError("URDF has several root links (" + list +
                     "): every link but one must be the child of a joint");
  }
  return roots.front();
}

// The joint between link indices parent and child, from its URDF joint (no DOF yet).
Joint makeJoint(const urdf::Joint& joint, int parent, int child)
{
  Joint j;
  j.name = joint.name;
  j.parent_link = parent;
  j.child_link = child;
  j.origin = toIsometry(joint.parent_to_joint_origin_transform);
  checkFinite(j.origin, joint.name);
  j.axis = Eigen::Vector3d(joint.axis.x, joint.axis.y, joint.axis.z);
  j.dof = -1;
  j.multiplier = 1.0;
  j.offset = 0.0;
  switch (joint.type)
  {
    case urdf::Joint::REVOLUTE:
      j.type = JointType::Revolute;
      break;
    case urdf::Joint::CONTINUOUS:
      j.type = JointType::Continuous;
      break;
    case urdf::Joint::PRISMATIC:
      j.type = JointType::Prismatic;
      break;
    case urdf::Joint::FIXED:
      j.type = JointType::Fixed;
      break;
    default:
      throw ModelError("URDF joint " + quoted(joint.name) + " is " + urdfTypeName(joint.type) +
                       ": only revolute, continuous, prismatic and fixed joints are supported");
  }
  if (j.type == JointType::Fixed)
  {
    // A fixed joint has no axis; keep a unit vector so that the contract "unit axis" holds.
    j.axis = Eigen::Vector3d::UnitX();
  }
  else
  {
    const double norm = j.axis.norm();
    if (!(norm > 1e-12) || !std::isfinite(norm))
      throw ModelError("URDF joint " + quoted(joint.name) + ": <axis> must be a non-zero finite vector");
    j.axis /= norm;
  }
  return j;
}

// Depth-first from the root: parents get lower indices than their children, and the joint
// list follows the same order.
DepthFirstTree depthFirstTree(const std::string& root, JointsByLink& by_link)
{
  DepthFirstTree tree;
  tree.link_names.push_back(root);
  tree.parent_link.push_back(-1);
  tree.parent_joint.push_back(-1);
  tree.link_chain_joints.emplace_back();
  std::vector<std::pair<int, std::vector<urdf::JointConstSharedPtr>>> stack;
  {
    auto children = by_link.child_joints_of[root];
    std::reverse(children.begin(), children.end());
    stack.emplace_back(0, children);
  }
  while (!stack.empty())
  {
    if (stack.back().second.empty())
    {
      stack.pop_back();
      continue;
    }
    const int parent = stack.back().first;
    const urdf::JointConstSharedPtr joint = stack.back().second.back();
    stack.back().second.pop_back();

    const int child = static_cast<int>(tree.link_names.size());
    const int joint_index = static_cast<int>(tree.joints.size());
    tree.link_names.push_back(joint->child_link_name);
    tree.parent_link.push_back(parent);
    tree.parent_joint.push_back(joint_index);
    tree.link_chain_joints.push_back(tree.link_chain_joints[parent]);
    tree.link_chain_joints.back().push_back(joint_index);

    tree.joints.push_back(makeJoint(*joint, parent, child));
    tree.urdf_joints.push_back(joint);

    auto children = by_link.child_joints_of[joint->child_link_name];
    std::reverse(children.begin(), children.end());
    stack.emplace_back(child, children);
  }
  return tree;
}

// A link the walk from the root did not reach hangs on a loop of joints.
void checkReachable(const urdf::ModelInterface& model, const std::vector<std::string>& link_names)
{
  if (link_names.size() == model.links_.size())
    return;
  std::string list;
  for (const auto& entry : model.links_)
    if (std::find(link_names.begin(), link_names.end(), entry.first) == link_names.end())
      list += (list.empty() ? "" : ", ") + quoted(entry.first);
  throw ModelError("URDF links " + list + " are not reachable from the root link " + quoted(link_names.front()) +
                   ": their joints form a loop");
}

// The DOF of a movable, non-mimic joint: its limits from the URDF.
Dof makeDof(const Joint& j, const urdf::Joint& joint)
{
  Dof dof;
  dof.name = j.name;
  dof.type = j.type;
  const urdf::JointLimitsSharedPtr& limits = joint.limits;
  if (j.type == JointType::Continuous)
  {
    dof.lower = -std::numeric_limits<double>::infinity();
    dof.upper = std::numeric_limits<double>::infinity();
    // <limit> is optional for a continuous joint; without it there is no velocity limit.
    dof.max_velocity = limits ? limits->velocity : std::numeric_limits<double>::infinity();
  }
  else
  {
    if (!limits)
      throw ModelError("URDF joint " + quoted(j.name) + " is " + urdfTypeName(joint.type) + " but has no <limit>");
    dof.lower = limits->lower;
    dof.upper = limits->upper;
    dof.max_velocity = limits->velocity;
    if (!std::isfinite(dof.lower) || !std::isfinite(dof.upper) || !(dof.lower < dof.upper))
      throw ModelError("URDF joint " + quoted(j.name) + ": <limit> needs lower < upper, got lower " +
                       formatNumber(dof.lower) + " upper " + formatNumber(dof.upper));
  }
  if (!(dof.max_velocity > 0.0))
    throw ModelError("URDF joint " + quoted(j.name) + ": <limit velocity> must be > 0, got " +
                     formatNumber(dof.max_velocity));
  return dof;
}

// The independent DOFs: movable joints that do not mimic another joint. Sets their joints' dof;
// drives_dof[i]: joint i drives its own DOF.
std::vector<Dof> independentDofs(std::vector<Joint>& joints, const std::vector<urdf::JointConstSharedPtr>& urdf_joints,
                                 std::vector<bool>& drives_dof)
{
  std::vector<Dof> dofs;
  drives_dof.assign(joints.size(), false);
  for (std::size_t i = 0; i < joints.size(); ++i)
  {
    Joint& j = joints[i];
    const urdf::JointConstSharedPtr& joint = urdf_joints[i];
    if (j.type == JointType::Fixed || (joint->mimic && !joint->mimic->joint_name.empty()))
      continue;
    const Dof dof = makeDof(j, *joint);
    j.dof = static_cast<int>(dofs.size());
    drives_dof[i] = true;
    dofs.push_back(dof);
  }
  return dofs;
}

// Mimic joints: follow the chain of mimics to the driving DOF, composing
// position = multiplier * q + offset at each step.
void resolveMimics(std::vector<Joint>& joints, const std::vector<urdf::JointConstSharedPtr>& urdf_joints,
                   const std::vector<bool>& drives_dof)
{
  for (std::size_t i = 0; i < joints.size(); ++i)
  {
    Joint& j = joints[i];
    if (j.type == JointType::Fixed || drives_dof[i])
      continue;
    double multiplier = 1.0;
    double offset = 0.0;
    std::string chain = quoted(j.name);
    std::size_t current = i;
    for (std::size_t steps = 0;; ++steps)
    {
      const urdf::JointMimicSharedPtr& mimic = urdf_joints[current]->mimic;
      if (!std::isfinite(mimic->multiplier) || !std::isfinite(mimic->offset))
        throw ModelError("URDF joint " + quoted(joints[current].name) +
                         ": <mimic> multiplier and offset must be finite");
      // joint(current) = m * joint(target) + o, and joint(i) = multiplier * joint(current) + offset
      offset += multiplier * mimic->offset;
      multiplier *= mimic->multiplier;
      std::size_t target = joints.size();
      for (std::size_t k = 0; k < joints.size(); ++k)
        if (joints[k].name == mimic->joint_name)
          target = k;
      if (target == joints.size())
        throw ModelError("URDF joint " + quoted(joints[current].name) + " mimics unknown joint " +
                         quoted(mimic->joint_name));
      chain += " -> " + quoted(joints[target].name);
      if (joints[target].type == JointType::Fixed)
        throw ModelError("URDF joint " + quoted(joints[current].name) + " mimics " + quoted(mimic->joint_name) +
                         ", which is fixed");
      if (drives_dof[target])
      {
        j.dof = joints[target].dof;
        break;
      }
      if (target == i || steps > joints.size())
        throw ModelError("URDF mimic joints form a cycle: " + chain);
      current = target;
    }
    j.multiplier = multiplier;
    j.offset = offset;
  }
}
// Adds the links and joints of the virtual planar base to a parsed URDF: frame -> x -> y -> yaw
// -> the URDF's root (DESIGN: the walking DOFs of Section IV act between odom and the body).
void addPlanarBase(urdf::ModelInterface& model, const PlanarBase& base)
{
  const JointsByLink by_link = jointsByLink(model);
  const std::string root = rootLinkName(model, by_link);
  if (!std::isfinite(base.height) || !(base.range > 0.0) || !(base.max_speed > 0.0) || !(base.max_yaw_rate > 0.0))
    throw ModelError("floating_base: height must be finite and range, max_speed, max_yaw_rate > 0");
  const std::string x_link = base.x + "_link";
  const std::string y_link = base.y + "_link";
  for (const std::string& link : {base.frame, x_link, y_link})
    if (model.links_.count(link) != 0)
      throw ModelError("floating_base: the URDF already has a link " + quoted(link) +
                       " (a URDF with a world-fixed root needs no floating_base)");
  for (const std::string& joint : {base.x, base.y, base.yaw})
    if (model.joints_.count(joint) != 0)
      throw ModelError("floating_base: the URDF already has a joint " + quoted(joint));
  for (const std::string& link : {base.frame, x_link, y_link})
  {
    auto l = std::make_shared<urdf::Link>();
    l->name = link;
    model.links_[link] = l;
  }
  auto add = [&](const std::string& name, decltype(urdf::Joint::type) type, const std::string& parent, const std::string& child,
                 const urdf::Vector3& axis, double limit, double velocity, double z) {
    auto j = std::make_shared<urdf::Joint>();
    j->name = name;
    j->type = type;
    j->parent_link_name = parent;
    j->child_link_name = child;
    j->axis = axis;
    j->parent_to_joint_origin_transform.position = urdf::Vector3(0.0, 0.0, z);
    j->limits = std::make_shared<urdf::JointLimits>();
    j->limits->lower = -limit;
    j->limits->upper = limit;
    j->limits->velocity = velocity;
    model.joints_[name] = j;
  };
  add(base.x, urdf::Joint::PRISMATIC, base.frame, x_link, urdf::Vector3(1, 0, 0), base.range, base.max_speed, 0.0);
  add(base.y, urdf::Joint::PRISMATIC, x_link, y_link, urdf::Vector3(0, 1, 0), base.range, base.max_speed, 0.0);
  add(base.yaw, urdf::Joint::REVOLUTE, y_link, root, urdf::Vector3(0, 0, 1), M_PI, base.max_yaw_rate, base.height);
}

void addPointFrame(urdf::ModelInterface& model, const PointFrame& frame)
{
  if (model.links_.count(frame.parent) == 0)
    throw ModelError("point frame " + quoted(frame.name) + ": unknown link " + quoted(frame.parent));
  if (model.links_.count(frame.name) != 0 || model.joints_.count(frame.name) != 0)
    throw ModelError("point frame " + quoted(frame.name) + ": the URDF already has a link or joint of that name");
  if (!frame.point.allFinite())
    throw ModelError("point frame " + quoted(frame.name) + ": the point must be finite");
  auto l = std::make_shared<urdf::Link>();
  l->name = frame.name;
  model.links_[frame.name] = l;
  auto j = std::make_shared<urdf::Joint>();
  j->name = frame.name;
  j->type = urdf::Joint::FIXED;
  j->parent_link_name = frame.parent;
  j->child_link_name = frame.name;
  j->parent_to_joint_origin_transform.position = urdf::Vector3(frame.point.x(), frame.point.y(), frame.point.z());
  model.joints_[frame.name] = j;
}
}  // namespace

KinematicModel KinematicModel::fromUrdfString(const std::string& urdf_xml, const ModelExtensions& extensions)
{
  urdf::ModelInterfaceSharedPtr model;
  std::string errors;
  try
  {
    errors = CapturingOutputHandler::instance().capture([&] { model = urdf::parseURDF(urdf_xml); });
  }
  catch (const std::exception& e)
  {
    model.reset();
    errors = e.what();
  }
  if (!model)
  {
    std::string message = "cannot parse the URDF: " + (errors.empty() ? std::string("urdfdom gave no reason") : errors);
    // urdfdom says "No root link found" when every link is the child of some joint, which
    // can only happen when the joints form a loop: say so.
    if (errors.find("No root link") != std::string::npos)
      message += " (every link is the child of a joint: the joints form a loop)";
    throw ModelError(message);
  }
  for (const PointFrame& frame : extensions.point_frames)
    addPointFrame(*model, frame);
  if (!extensions.planar_base)
    return KinematicModel(*model);
  const std::string urdf_root = rootLinkName(*model, jointsByLink(*model));
  addPlanarBase(*model, *extensions.planar_base);
  KinematicModel result(*model);
  result.planar_base_ = extensions.planar_base;
  result.urdf_root_link_ = result.linkIndex(urdf_root);
  return result;
}

KinematicModel KinematicModel::fromUrdfFile(const std::string& path, const ModelExtensions& extensions)
{
  std::ifstream file(path);
  if (!file)
    throw ModelError("cannot read the URDF file '" + path + "'");
  std::stringstream content;
  content << file.rdbuf();
  try
  {
    return fromUrdfString(content.str(), extensions);
  }
  catch (const ModelError& e)
  {
    throw ModelError(path + ": " + e.what());
  }
}

KinematicModel::KinematicModel(const urdf::ModelInterface& model)
{
  if (model.links_.empty())
    throw ModelError("URDF has no links");
  JointsByLink by_link = jointsByLink(model);
  DepthFirstTree tree = depthFirstTree(rootLinkName(model, by_link), by_link);
  checkReachable(model, tree.link_names);
  std::vector<bool> drives_dof;
  dofs_ = independentDofs(tree.joints, tree.urdf_joints, drives_dof);
  resolveMimics(tree.joints, tree.urdf_joints, drives_dof);
  link_names_ = std::move(tree.link_names);
  parent_link_ = std::move(tree.parent_link);
  parent_joint_ = std::move(tree.parent_joint);
  link_chain_joints_ = std::move(tree.link_chain_joints);
  joints_ = std::move(tree.joints);
}

}  // namespace self_collision_avoidance
