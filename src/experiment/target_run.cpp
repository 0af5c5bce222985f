#include <self_collision_avoidance/experiment/target_run.h>

#include <self_collision_avoidance/config_util.h>

#include <algorithm>
#include <cmath>
#include <utility>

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

TargetOutcome targetOutcomeFromName(const std::string& name, const std::string& path)
{
  for (TargetOutcome o : kTargetOutcomes)
    if (name == targetOutcomeName(o))
      return o;
  throw ConfigError(path + ": unknown outcome '" + name + "'");
}

TargetRun::TargetRun(const TargetRunConfig& config, const Eigen::Vector3d& target,
                     NearestReachableDistance nearest_reachable)
  : config_(config), target_(target), nearest_reachable_(std::move(nearest_reachable))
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

double TargetRun::askNearestReachable()
{
  if (std::isnan(nearest_reachable_distance_) && nearest_reachable_)
    nearest_reachable_distance_ = nearest_reachable_();
  return nearest_reachable_distance_;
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
  min_obstacle_distance_ = std::min(min_obstacle_distance_, s.obstacle_distance);
  red_zone_entered_ = red_zone_entered_ || s.zone == Zone::Red;
  const bool in_yellow = s.zone == Zone::Yellow || s.zone == Zone::Red;
  yellow_entries_ += in_yellow && !in_yellow_ ? 1 : 0;
  in_yellow_ = in_yellow;
  if (s.emergency_stop)
  {
    settled_ = false;
    askNearestReachable();  // reported: was the target reachable at all?
    finish(TargetOutcome::Failed, "emergency stop");
    return;
  }
  if (settled_)
  {
    // Observed after settling. A robot that moves on (a walk that starts late, a slow glide)
    // had not settled: the run goes on and is classified when it settles again.
    const bool moved_on = (s.effector - settled_at_.effector).norm() > config_.settle_speed * config_.settle_window ||
                          (s.base - settled_at_.base).norm() > config_.settle_speed * config_.settle_window;
    if (!moved_on)
    {
      settled_joint_speed_ = std::max(settled_joint_speed_, s.joint_speed);
      if (s.time >= settled_at_.time + config_.observe_time)
        finished_ = true;
      return;
    }
    settled_ = false;
    settle_time_ = std::numeric_limits<double>::quiet_NaN();
    settled_joint_speed_ = std::numeric_limits<double>::quiet_NaN();
    nearest_reachable_distance_ = std::numeric_limits<double>::quiet_NaN();
    window_.clear();
  }
  error_ = (s.effector - target_).norm();
  walked_distance_ = std::max(walked_distance_, (s.base - start_base_).head<2>().norm());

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
      classify(s);
      settled_ = true;
      settled_at_ = s;
      settled_joint_speed_ = s.joint_speed;
      finished_ = config_.observe_time <= 0.0;
      return;
    }
  }
  if (s.time - start_time_ > config_.time_limit)
  {
    askNearestReachable();  // reported: was the target reachable at all?
    finish(TargetOutcome::Failed, "no settling within the time limit");
  }
}

void TargetRun::classify(const TargetRunSample& s)
{
  outcome_ = TargetOutcome::Failed;
  reason_.clear();
  if (error_ < config_.reach_tolerance)
  {
    outcome_ = walked_distance_ > config_.walk_distance ? TargetOutcome::Walked : TargetOutcome::Reached;
    return;
  }
  const double nearest = askNearestReachable();
  if (s.avoidance_active && s.interval_active && error_ <= config_.interval_distance)
    outcome_ = TargetOutcome::Interval;
  else if (error_ - nearest < config_.reach_tolerance && nearest >= config_.reach_tolerance)
    outcome_ = TargetOutcome::OutOfReach;
  else if (std::isnan(nearest))
    reason_ = "settled away from the target, no search for the nearest reachable point";
  else
    reason_ = std::string("settled ") + formatNumber(1e3 * error_) + " mm from the target (" +
              (s.avoidance_active ? "avoidance active" : "avoidance inactive") + "), " +
              formatNumber(1e3 * (error_ - nearest)) + " mm further than the whole-body search reaches (" +
              formatNumber(1e3 * nearest) + " mm from it)";
}

TargetRunConfig parseTargetRunConfig(const YAML::Node& node, const std::string& path)
{
  TargetRunConfig c;
  c.reach_tolerance = requirePositive(node, "reach_tolerance", path);
  c.settle_speed = requirePositive(node, "settle_speed", path);
  c.settle_window = requirePositive(node, "settle_window", path);
  c.walk_distance = requirePositive(node, "walk_distance", path);
  c.time_limit = requirePositive(node, "time_limit", path);
  c.observe_time = requireNonNegative(node, "observe_time", path);
  c.interval_distance = requirePositive(node, "interval_distance", path);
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

ReachSearchConfig parseReachSearchConfig(const YAML::Node& node, const std::string& path)
{
  ReachSearchConfig c;
  const double iterations = requirePositive(node, "iterations", path);
  if (iterations != std::floor(iterations) || iterations > std::numeric_limits<int>::max())
    throw ConfigError(joinPath(path, "iterations") + ": must be a whole number of at most " +
                      std::to_string(std::numeric_limits<int>::max()) + ", got " + formatNumber(iterations));
  c.iterations = static_cast<int>(iterations);
  c.damping = requirePositive(node, "damping", path);
  return c;
}

namespace
{
// Marquardt's rule: the damping shrinks by this after a step that lowered the error and grows
// by it after one that did not.
constexpr double kDampingFactor = 10.0;
// Beyond this damping (m^2) a step is 1e-12 rad or less per metre of gradient J^T e, against
// J^T J of order 0.1 m^2 for an arm: nothing measurable is left to gain.
constexpr double kMaxDamping = 1e12;
}  // namespace

ReachSearchResult nearestReachable(const KinematicModel& model, int link, const Eigen::Vector3d& target,
                                   const std::vector<int>& dofs, const std::vector<Eigen::VectorXd>& starts,
                                   const ReachSearchConfig& config)
{
  const Eigen::VectorXd lower = model.lowerLimits();
  const Eigen::VectorXd upper = model.upperLimits();
  const auto clamp = [&](Eigen::VectorXd& q) {
    for (int d : dofs)
      q[d] = std::min(std::max(q[d], lower[d]), upper[d]);
  };
  KinematicState state = model.makeState();
  Eigen::MatrixXd jacobian(3, model.dofCount());
  ReachSearchResult best{std::numeric_limits<double>::infinity(), Eigen::VectorXd()};
  for (const Eigen::VectorXd& start : starts)
  {
    Eigen::VectorXd q = start;
    clamp(q);
    model.forwardKinematics(q, state);
    Eigen::Vector3d error = state.link_poses[link].translation() - target;
    double damping = config.damping;
    for (int it = 0; it < config.iterations && damping < kMaxDamping; ++it)
    {
      model.pointJacobian(state, link, state.link_poses[link].translation(), jacobian);
      // The free DOFs: those whose descent direction -J^T e keeps them inside their range.
      std::vector<int> free;
      for (int d : dofs)
      {
        const double descent = -jacobian.col(d).dot(error);
        if (!((q[d] <= lower[d] && descent < 0.0) || (q[d] >= upper[d] && descent > 0.0)))
          free.push_back(d);
      }
      if (free.empty())
        break;
      const Eigen::Index n = static_cast<Eigen::Index>(free.size());
      Eigen::MatrixXd j(3, n);
      for (Eigen::Index k = 0; k < n; ++k)
        j.col(k) = jacobian.col(free[static_cast<std::size_t>(k)]);
      const Eigen::MatrixXd normal = j.transpose() * j + damping * Eigen::MatrixXd::Identity(n, n);
      const Eigen::VectorXd step = normal.ldlt().solve(-j.transpose() * error);
      Eigen::VectorXd candidate = q;
      for (Eigen::Index k = 0; k < n; ++k)
        candidate[free[static_cast<std::size_t>(k)]] += step[k];
      clamp(candidate);
      model.forwardKinematics(candidate, state);
      const Eigen::Vector3d candidate_error = state.link_poses[link].translation() - target;
      if (candidate_error.squaredNorm() < error.squaredNorm())
      {
        q = candidate;
        error = candidate_error;
        damping /= kDampingFactor;
      }
      else
      {
        model.forwardKinematics(q, state);  // back to q for the next Jacobian
        damping *= kDampingFactor;
      }
    }
    if (error.norm() < best.distance)
      best = {error.norm(), q};
  }
  return best;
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
