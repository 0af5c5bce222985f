#include <self_collision_avoidance/target_run.h>

#include <self_collision_avoidance/config_util.h>

#include <algorithm>
#include <cmath>

namespace self_collision_avoidance
{
const char* targetOutcomeName(TargetOutcome outcome)
{
  switch (outcome)
  {
    case TargetOutcome::Reached:
      return "reached";
    case TargetOutcome::Walked:
      return "walked";
    case TargetOutcome::Interval:
      return "interval";
    case TargetOutcome::OutOfReach:
      return "out_of_reach";
    case TargetOutcome::Failed:
      return "failed";
  }
  return "?";
}

TargetRun::TargetRun(const TargetRunConfig& config, const Eigen::Vector3d& target) : config_(config), target_(target)
{
}

void TargetRun::finish(TargetOutcome outcome, const std::string& reason)
{
  finished_ = true;
  outcome_ = outcome;
  reason_ = reason;
}

void TargetRun::abort(const std::string& reason)
{
  if (!finished_)
    finish(TargetOutcome::Failed, reason);
}

void TargetRun::add(const TargetRunSample& s)
{
  if (finished_)
    return;
  if (!started_)
  {
    started_ = true;
    start_time_ = s.time;
    start_base_ = s.base;
  }
  if (!s.effector.allFinite() || !s.base.allFinite() || std::isnan(s.min_distance))
  {
    finish(TargetOutcome::Failed, "non-finite value");
    return;
  }
  min_distance_ = std::min(min_distance_, s.min_distance);
  red_zone_entered_ = red_zone_entered_ || s.zone == Zone::Red;
  error_ = (s.effector - target_).norm();
  walked_distance_ = std::max(walked_distance_, (s.base - start_base_).head<2>().norm());
  if (s.emergency_stop)
  {
    finish(TargetOutcome::Failed, "emergency stop");
    return;
  }

  window_.push_back(s);
  while (window_.size() > 2 && window_.back().time - window_[1].time >= config_.settle_window)
    window_.pop_front();
  const double span = window_.back().time - window_.front().time;
  if (span >= config_.settle_window)
  {
    // Settled: over the whole window the effector and the base moved slower than settle_speed.
    const double effector_speed = (window_.back().effector - window_.front().effector).norm() / span;
    const double base_speed = (window_.back().base - window_.front().base).norm() / span;
    double max_step = 0.0;  // rules out an oscillation that returns to where it was
    for (std::size_t i = 1; i < window_.size(); ++i)
      max_step = std::max(max_step, (window_[i].effector - window_[0].effector).norm());
    if (effector_speed < config_.settle_speed && base_speed < config_.settle_speed &&
        max_step < config_.settle_speed * config_.settle_window)
    {
      settle_time_ = s.time - start_time_;
      const bool walked = walked_distance_ > config_.walk_distance;
      if (error_ < config_.reach_tolerance)
        finish(walked ? TargetOutcome::Walked : TargetOutcome::Reached, "");
      else if (s.avoidance_active && s.interval_active)
        finish(TargetOutcome::Interval, "");
      else if (!s.avoidance_active && (s.at_joint_limit || !config_.can_walk))
        finish(TargetOutcome::OutOfReach, "");
      else if (!s.avoidance_active)
        finish(TargetOutcome::Failed, "settled away from the target with the avoidance inactive, no joint at its "
                                      "limit and walking possible");
      else
        finish(TargetOutcome::Failed, "settled away from the target with the avoidance active but no task interval");
      return;
    }
  }
  if (s.time - start_time_ > config_.time_limit)
    finish(TargetOutcome::Failed, "no settling within the time limit");
}

TargetRunConfig parseTargetRunConfig(const YAML::Node& node, const std::string& path)
{
  TargetRunConfig c;
  c.reach_tolerance = requirePositive(node, "reach_tolerance", path);
  c.settle_speed = requirePositive(node, "settle_speed", path);
  c.settle_window = requirePositive(node, "settle_window", path);
  c.walk_distance = requirePositive(node, "walk_distance", path);
  c.time_limit = requirePositive(node, "time_limit", path);
  if (c.time_limit <= c.settle_window)
    throw ConfigError(joinPath(path, "time_limit") + ": must be longer than settle_window");
  return c;
}

std::vector<int> dofsAtLimit(const KinematicModel& model, const Eigen::VectorXd& q, const std::vector<int>& dofs,
                             double tolerance)
{
  const Eigen::VectorXd lower = model.lowerLimits();
  const Eigen::VectorXd upper = model.upperLimits();
  std::vector<int> at;
  for (int d : dofs)
    if (q[d] - lower[d] <= tolerance || upper[d] - q[d] <= tolerance)
      at.push_back(d);
  return at;
}

Eigen::AlignedBox3d effectorWorkspaceBox(const KinematicModel& model, int effector_link, const Eigen::VectorXd& rest,
                                         const std::vector<int>& fixed_dofs, int samples, double margin,
                                         std::mt19937& rng)
{
  KinematicState state = model.makeState();
  Eigen::VectorXd q = rest;
  const Eigen::VectorXd lower = model.lowerLimits();
  const Eigen::VectorXd upper = model.upperLimits();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<int> varied;
  for (int d = 0; d < model.dofCount(); ++d)
    if (model.dofMovesLink(d, effector_link) && std::isfinite(lower[d]) && std::isfinite(upper[d]) &&
        std::find(fixed_dofs.begin(), fixed_dofs.end(), d) == fixed_dofs.end())
      varied.push_back(d);
  Eigen::AlignedBox3d box;
  for (int i = 0; i < samples; ++i)
  {
    for (int d : varied)
      q[d] = lower[d] + unit(rng) * (upper[d] - lower[d]);
    model.forwardKinematics(q, state);
    box.extend(state.link_poses[effector_link].translation());
  }
  box.min().array() -= margin;
  box.max().array() += margin;
  return box;
}

}  // namespace self_collision_avoidance
