#include <self_collision_avoidance/experiment/experiment_setup.h>

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/motion_control.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace self_collision_avoidance
{
ExperimentConfig parseExperimentConfig(const YAML::Node& experiment, const std::string& path)
{
  ExperimentConfig c;
  c.target_run = parseTargetRunConfig(requireNode(experiment, "target_run", path), joinPath(path, "target_run"));
  const YAML::Node sampling = requireNode(experiment, "sampling", path);
  const std::string sampling_path = joinPath(path, "sampling");
  c.workspace_samples = static_cast<int>(requirePositive(sampling, "workspace_samples", sampling_path));
  c.workspace_margin = requireNonNegative(sampling, "workspace_margin", sampling_path);
  c.interval_epsilon = requirePositive(experiment, "interval_epsilon", path);
  c.rest_time_limit = requirePositive(experiment, "rest_time_limit", path);
  c.joint_limit_tolerance = requirePositive(experiment, "joint_limit_tolerance", path);
  c.stall_timeout = requirePositive(experiment, "stall_timeout", path);
  c.republish_period = requirePositive(experiment, "republish_period", path);
  c.trace_period = requirePositive(experiment, "trace_period", path);
  c.reach_search =
      parseReachSearchConfig(requireNode(experiment, "reach_search", path), joinPath(path, "reach_search"));
  return c;
}

ExperimentRobot::ExperimentRobot(std::shared_ptr<const KinematicModel> model, const RobotConfig& config,
                                 const YAML::Node& robot_yaml, const ReachSearchConfig& reach_search)
  : model_(std::move(model))
  , config_(config)
  , yaml_(robot_yaml)
  , reach_search_(reach_search)
{
  const KinematicModel& m = *model_;
  const MotionControlConfig control = parseMotionControlConfig(robot_yaml["motion_control"], m, "motion_control");
  for (int d : {control.walking.x_dof, control.walking.y_dof, control.walking.yaw_dof})
    if (d >= 0)
      walking_dofs_.push_back(d);
  base_link_ = m.rootLink();
  for (const Joint& j : m.joints())
    if (std::find(walking_dofs_.begin(), walking_dofs_.end(), j.dof) != walking_dofs_.end() &&
        isAncestor(base_link_, j.child_link))
      base_link_ = j.child_link;
  for (int d = 0; d < m.dofCount(); ++d)
    all_dofs_.push_back(d);
  // Per effector: the DOFs of its arm, i.e. those that move it and no other effector (the
  // body DOFs, shared by the arms, have small ranges and sit at a limit for reachable targets
  // too; the walking DOFs have no effective limit).
  for (const Effector& e : config_.effectors)
  {
    effector_dofs_.emplace_back();
    for (int d = 0; d < m.dofCount(); ++d)
    {
      bool own = m.dofMovesLink(d, e.link_index);
      for (const Effector& other : config_.effectors)
        if (other.link_index != e.link_index && m.dofMovesLink(d, other.link_index))
          own = false;
      if (own)
        effector_dofs_.back().push_back(d);
    }
    // The DOFs the proof of out_of_reach may move: all that move the effector, walking included.
    reach_dofs_.emplace_back();
    for (int d = 0; d < m.dofCount(); ++d)
      if (m.dofMovesLink(d, e.link_index))
        reach_dofs_.back().push_back(d);
  }
  KinematicState state = m.makeState();
  m.forwardKinematics(config_.rest_posture, state);
  base_at_rest_ = state.link_poses[base_link_];
}

bool ExperimentRobot::isAncestor(int ancestor, int link) const
{
  for (int l = link; l >= 0; l = model_->parentLink(l))
    if (l == ancestor)
      return true;
  return false;
}

Eigen::Vector3d ExperimentRobot::basePosition(const Eigen::VectorXd& q) const
{
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < walking_dofs_.size() && k < 3; ++k)
    base[k] = q[walking_dofs_[k]];
  return base;
}

Eigen::Vector3d ExperimentRobot::toRoot(const Eigen::Isometry3d& base_pose, const Eigen::Vector3d& base_target) const
{
  return base_pose * (base_at_rest_.inverse() * base_target);
}

Eigen::Isometry3d ExperimentRobot::toRoot(const Eigen::Isometry3d& base_pose,
                                          const Eigen::Isometry3d& base_frame_pose) const
{
  return base_pose * (base_at_rest_.inverse() * base_frame_pose);
}

int ExperimentRobot::effectorIndex(const std::string& name, const std::string& path) const
{
  for (std::size_t i = 0; i < config_.effectors.size(); ++i)
    if (config_.effectors[i].name == name)
      return static_cast<int>(i);
  throw ConfigError(path + ".effector: unknown effector '" + name + "'");
}

std::string ExperimentRobot::dofNames(const std::vector<int>& dofs) const
{
  std::string names;
  for (int d : dofs)
    names += (names.empty() ? "" : "+") + model_->dofs()[static_cast<std::size_t>(d)].name;
  return names;
}

ReachSearchResult ExperimentRobot::nearestReachable(int effector, const Eigen::VectorXd& q,
                                                    const Eigen::Vector3d& target) const
{
  const std::size_t e = static_cast<std::size_t>(effector);
  const int link = config_.effectors[e].link_index;
  std::vector<Eigen::VectorXd> starts{q, config_.rest_posture};
  for (int d : walking_dofs_)
    starts[1][d] = q[d];
  // The arm at rest with the base stepped so that the effector is above or below the target:
  // what is left is the arm's vertical reach (the walking x and y DOFs translate along the
  // root frame's x and y; where they do not, the search corrects it).
  if (walking_dofs_.size() >= 2)
  {
    Eigen::VectorXd stepped = starts[1];
    KinematicState state = model_->makeState();
    model_->forwardKinematics(stepped, state);
    const Eigen::Vector3d offset = target - state.link_poses[static_cast<std::size_t>(link)].translation();
    stepped[walking_dofs_[0]] += offset.x();
    stepped[walking_dofs_[1]] += offset.y();
    starts.push_back(stepped);
  }
  return self_collision_avoidance::nearestReachable(*model_, link, target, reach_dofs_[e], starts, reach_search_);
}

double ExperimentRobot::jointSpeed(const Eigen::VectorXd& q, const Eigen::VectorXd& previous, double dt) const
{
  double speed = 0.0;
  if (!(dt > 0.0) || q.size() != previous.size())
    return speed;
  for (Eigen::Index d = 0; d < q.size(); ++d)
    if (std::find(walking_dofs_.begin(), walking_dofs_.end(), static_cast<int>(d)) == walking_dofs_.end())
      speed = std::max(speed, std::abs(q[d] - previous[d]) / dt);
  return speed;
}

}  // namespace self_collision_avoidance
