// Kinematic tree from URDF (urdfdom) and its forward kinematics and Jacobians (root frame).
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

bool isRotational(JointType type) { return type == JointType::Revolute || type == JointType::Continuous; }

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
}  // namespace

KinematicModel KinematicModel::fromUrdfString(const std::string& urdf_xml)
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
  return KinematicModel(*model);
}

KinematicModel KinematicModel::fromUrdfFile(const std::string& path)
{
  std::ifstream file(path);
  if (!file)
    throw ModelError("cannot read the URDF file '" + path + "'");
  std::stringstream content;
  content << file.rdbuf();
  try
  {
    return fromUrdfString(content.str());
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

  // Child link -> the joints that name it as child; a tree has at most one.
  std::map<std::string, std::vector<urdf::JointConstSharedPtr>> parent_joints_of;
  std::map<std::string, std::vector<urdf::JointConstSharedPtr>> child_joints_of;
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
    parent_joints_of[joint->child_link_name].push_back(joint);
    child_joints_of[joint->parent_link_name].push_back(joint);
  }
  for (const auto& entry : parent_joints_of)
  {
    if (entry.second.size() > 1)
      throw ModelError("URDF link " + quoted(entry.first) + " is the child of two joints, " +
                       quoted(entry.second[0]->name) + " and " + quoted(entry.second[1]->name) +
                       ": the joints form a loop (a tree link has one parent joint)");
  }

  std::vector<std::string> roots;
  for (const auto& entry : model.links_)
    if (parent_joints_of.count(entry.first) == 0)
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

  // Depth-first from the root: parents get lower indices than their children, and the joint
  // list follows the same order.
  link_names_.push_back(roots.front());
  parent_link_.push_back(-1);
  parent_joint_.push_back(-1);
  link_chain_joints_.emplace_back();
  std::vector<std::pair<int, std::vector<urdf::JointConstSharedPtr>>> stack;
  {
    auto children = child_joints_of[roots.front()];
    std::reverse(children.begin(), children.end());
    stack.emplace_back(0, children);
  }
  std::vector<urdf::JointConstSharedPtr> urdf_joints;  // parallel to joints_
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

    const int child = static_cast<int>(link_names_.size());
    const int joint_index = static_cast<int>(joints_.size());
    link_names_.push_back(joint->child_link_name);
    parent_link_.push_back(parent);
    parent_joint_.push_back(joint_index);
    link_chain_joints_.push_back(link_chain_joints_[parent]);
    link_chain_joints_.back().push_back(joint_index);

    Joint j;
    j.name = joint->name;
    j.parent_link = parent;
    j.child_link = child;
    j.origin = toIsometry(joint->parent_to_joint_origin_transform);
    checkFinite(j.origin, joint->name);
    j.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
    j.dof = -1;
    j.multiplier = 1.0;
    j.offset = 0.0;
    switch (joint->type)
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
        throw ModelError("URDF joint " + quoted(joint->name) + " is " + urdfTypeName(joint->type) +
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
        throw ModelError("URDF joint " + quoted(joint->name) + ": <axis> must be a non-zero finite vector");
      j.axis /= norm;
    }
    joints_.push_back(j);
    urdf_joints.push_back(joint);

    auto children = child_joints_of[joint->child_link_name];
    std::reverse(children.begin(), children.end());
    stack.emplace_back(child, children);
  }

  if (link_names_.size() != model.links_.size())
  {
    std::string list;
    for (const auto& entry : model.links_)
      if (std::find(link_names_.begin(), link_names_.end(), entry.first) == link_names_.end())
        list += (list.empty() ? "" : ", ") + quoted(entry.first);
    throw ModelError("URDF links " + list + " are not reachable from the root link " +
                     quoted(link_names_.front()) + ": their joints form a loop");
  }

  // The independent DOFs: movable joints that do not mimic another joint.
  std::vector<bool> drives_dof(joints_.size(), false);
  for (std::size_t i = 0; i < joints_.size(); ++i)
  {
    Joint& j = joints_[i];
    const urdf::JointConstSharedPtr& joint = urdf_joints[i];
    if (j.type == JointType::Fixed || (joint->mimic && !joint->mimic->joint_name.empty()))
      continue;
    Dof dof;
    dof.name = j.name;
    dof.type = j.type;
    const urdf::JointLimitsSharedPtr& limits = joint->limits;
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
        throw ModelError("URDF joint " + quoted(j.name) + " is " + urdfTypeName(joint->type) +
                         " but has no <limit>");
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
    j.dof = static_cast<int>(dofs_.size());
    drives_dof[i] = true;
    dofs_.push_back(dof);
  }

  // Mimic joints: follow the chain of mimics to the driving DOF, composing
  // position = multiplier * q + offset at each step.
  for (std::size_t i = 0; i < joints_.size(); ++i)
  {
    Joint& j = joints_[i];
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
        throw ModelError("URDF joint " + quoted(joints_[current].name) + ": <mimic> multiplier and offset must be finite");
      // joint(current) = m * joint(target) + o, and joint(i) = multiplier * joint(current) + offset
      offset += multiplier * mimic->offset;
      multiplier *= mimic->multiplier;
      std::size_t target = joints_.size();
      for (std::size_t k = 0; k < joints_.size(); ++k)
        if (joints_[k].name == mimic->joint_name)
          target = k;
      if (target == joints_.size())
        throw ModelError("URDF joint " + quoted(joints_[current].name) + " mimics unknown joint " +
                         quoted(mimic->joint_name));
      chain += " -> " + quoted(joints_[target].name);
      if (joints_[target].type == JointType::Fixed)
        throw ModelError("URDF joint " + quoted(joints_[current].name) + " mimics " +
                         quoted(mimic->joint_name) + ", which is fixed");
      if (drives_dof[target])
      {
        j.dof = joints_[target].dof;
        break;
      }
      if (target == i || steps > joints_.size())
        throw ModelError("URDF mimic joints form a cycle: " + chain);
      current = target;
    }
    j.multiplier = multiplier;
    j.offset = offset;
  }
}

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
