// Kinematic simulation: an exact, limit-respecting position servo per DOF (see kinematic_sim.h).
#include <self_collision_avoidance/simulation/kinematic_sim.h>
#include <self_collision_avoidance/config_util.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace self_collision_avoidance
{
KinematicSimConfig parseKinematicSimConfig(const YAML::Node& node, const std::string& path)
{
  if (!node.IsDefined() || node.IsNull())
    throw ConfigError((path.empty() ? std::string("simulation") : path) + ": missing");
  KinematicSimConfig config;
  config.rate = requirePositive(node, "rate", path);
  config.command_timeout = requirePositive(node, "command_timeout", path);
  config.lockstep_grace = requirePositive(node, "lockstep_grace", path);
  return config;
}

Eigen::VectorXd parsePosture(const YAML::Node& node, const KinematicModel& model,
                             const Eigen::VectorXd& defaults, const std::string& path)
{
  if (defaults.size() != model.dofCount())
    throw std::invalid_argument("parsePosture: defaults need one entry per DOF");
  Eigen::VectorXd posture = defaults;
  if (!node.IsDefined() || node.IsNull())
    return posture;
  for (const std::string& name : mapKeys(node, path))
  {
    const int dof = model.dofIndex(name);
    if (dof < 0)
      throw ConfigError(joinPath(path, name) + ": unknown DOF (not a movable, non-mimic joint of the URDF)");
    const double value = requireDouble(node, name, path);
    const Dof& d = model.dofs()[static_cast<std::size_t>(dof)];
    if (value < d.lower || value > d.upper)
      throw ConfigError(joinPath(path, name) + ": " + formatNumber(value) + " is outside the joint limits [" +
                        formatNumber(d.lower) + ", " + formatNumber(d.upper) + "]");
    posture[dof] = value;
  }
  return posture;
}

const char* simStatusName(SimStatus status)
{
  switch (status)
  {
    case SimStatus::NoCommand:
      return "no command";
    case SimStatus::Following:
      return "following";
    case SimStatus::CommandTimedOut:
      return "command timed out";
    case SimStatus::EmergencyStop:
      return "emergency stop";
  }
  return "unknown";
}

KinematicSim::KinematicSim(std::shared_ptr<const KinematicModel> model, const KinematicSimConfig& config,
                           const Eigen::VectorXd& initial)
  : model_(std::move(model)), config_(config)
{
  if (!model_)
    throw std::invalid_argument("KinematicSim: no kinematic model");
  lower_ = model_->lowerLimits();
  upper_ = model_->upperLimits();
  velocity_limit_ = model_->velocityLimits();
  if (initial.size() != model_->dofCount() || !initial.allFinite() || (initial.array() < lower_.array()).any() ||
      (initial.array() > upper_.array()).any())
    throw std::invalid_argument("KinematicSim: the initial posture must have one finite entry per DOF inside the "
                                "joint limits");
  q_ = initial;
  qdot_ = Eigen::VectorXd::Zero(q_.size());
  command_ = q_;
}

bool KinematicSim::setCommand(const Eigen::VectorXd& position, double time, std::string& error)
{
  if (position.size() != q_.size())
  {
    error = "command has " + std::to_string(position.size()) + " positions, the model " +
            std::to_string(q_.size()) + " DOFs";
    return false;
  }
  if (!position.allFinite() || !std::isfinite(time))
  {
    error = "command has a non-finite position or time";
    return false;
  }
  command_ = position.cwiseMax(lower_).cwiseMin(upper_);
  command_time_ = time;
  have_command_ = true;
  return true;
}

void KinematicSim::step(double time)
{
  if (!std::isfinite(time))
    return;
  if (!clock_started_)
  {
    clock_started_ = true;
    time_ = time;
    qdot_.setZero();
    return;
  }
  const double dt = time - time_;
  if (!(dt > 0.0))
  {
    qdot_.setZero();
    return;
  }
  time_ = time;

  if (emergency_stop_)
    status_ = SimStatus::EmergencyStop;
  else if (!have_command_)
    status_ = SimStatus::NoCommand;
  else if (time - command_time_ > config_.command_timeout)
    status_ = SimStatus::CommandTimedOut;
  else
    status_ = SimStatus::Following;

  if (status_ != SimStatus::Following)
  {
    qdot_.setZero();
    return;
  }
  for (Eigen::Index i = 0; i < q_.size(); ++i)
  {
    const double max_step = velocity_limit_[i] * dt;
    const double delta = std::min(std::max(command_[i] - q_[i], -max_step), max_step);
    const double next = std::min(std::max(q_[i] + delta, lower_[i]), upper_[i]);
    qdot_[i] = (next - q_[i]) / dt;
    q_[i] = next;
  }
}

}  // namespace self_collision_avoidance
