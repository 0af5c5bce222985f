// Collision avoidance: virtual force, joint center, task interval, red-zone stop (paper Section
// III.B-C, eqs. 5-10). See the header for the equations and the equilibrium analysis. The
// parameters and their parsing: collision_avoidance_params.cpp.
#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/config_util.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

namespace self_collision_avoidance
{
namespace
{
constexpr std::size_t kReasonCapacity = 512;  // reserved so step() never allocates
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kAtLimit = 1e-3;  // rad or m from a joint limit: at it (eq. 10's J#)
constexpr double kUnitTolerance = 1e-6;  // |normal| - 1 of a self-distance normal
constexpr double kMaxPointNorm = 1e6;    // m from the root: no closest point of a robot is further

// Weight of the new sample in a first-order low-pass filter of time constant tau (exact
// discretization of  tau y' = u - y  with u held over dt): the per-cycle change of y is at most
// this fraction of |u - y|.
double filterGain(double dt, double tau)
{
  if (!(dt > 0.0) || !std::isfinite(dt))
    return 0.0;
  if (tau <= 0.0)
    return 1.0;
  return -std::expm1(-dt / tau);
}

// The part of `pull` beyond `reach`: what is taken off a pull of length |pull| to shorten it to
// reach (zero if it is not longer). Returned by value, fixed size: no allocation in step().
Eigen::Vector3d beyondReach(const Eigen::Vector3d& pull, double reach)
{
  const double length = pull.norm();
  return length > reach ? Eigen::Vector3d(pull * (1.0 - reach / length)) : Eigen::Vector3d::Zero();
}
}  // namespace

const char* avoidanceModeName(AvoidanceMode mode)
{
  switch (mode)
  {
    case AvoidanceMode::Normal:
      return "normal";
    case AvoidanceMode::Stopped:
      return "stopped";
    case AvoidanceMode::Recovery:
      return "recovery";
    case AvoidanceMode::Disabled:
      return "disabled";
  }
  return "unknown";
}

CollisionAvoidance::CollisionAvoidance(const KinematicModel& model, const RobotConfig& robot,
                                       const CollisionAvoidanceParams& params)
  : model_(model), effectors_(robot.effectors), pair_count_(robot.capsules.pairs.size())
{
  validateCollisionAvoidanceParams(params, model, "collision_avoidance");
  params_ = params;
  const Eigen::Index n = model.dofCount();
  lower_ = model.lowerLimits();
  upper_ = model.upperLimits();
  computeInverseCompliance();
  jacobian_a_ = Eigen::MatrixXd::Zero(3, n);
  jacobian_b_ = Eigen::MatrixXd::Zero(3, n);
  jacobian_p_ = Eigen::MatrixXd::Zero(3, n);
  jacobian_e_ = Eigen::MatrixXd::Zero(3, n);
  dq_ = Eigen::VectorXd::Zero(n);
  raw_center_ = Eigen::VectorXd::Zero(n);
  gradient_ = Eigen::VectorXd::Zero(n);
  tau_ = Eigen::VectorXd::Zero(n);
  metric_now_ = Eigen::VectorXd::Zero(n);
  center_ = params_.rest_posture.cwiseMax(lower_).cwiseMin(upper_);
  intervals_.assign(effectors_.size(), TaskInterval());
  stop_reason_.reserve(kReasonCapacity);
  last_obstacle_.reserve(kReasonCapacity);  // step() assigns it: no allocation there
}

void CollisionAvoidance::computeInverseCompliance()
{
  const Eigen::Index n = model_.dofCount();
  inverse_compliance_.resize(n);
  metric_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const bool locked = params_.locked[i];
    inverse_compliance_[i] = locked ? 0.0 : 1.0 / (params_.compliance[i] * params_.compliance_scale);
    metric_[i] = locked ? 0.0 : 1.0 / params_.ik_weights[i];
  }
}

void CollisionAvoidance::setParams(const CollisionAvoidanceParams& params)
{
  validateCollisionAvoidanceParams(params, model_, "collision_avoidance");
  params_ = params;
  computeInverseCompliance();
}

AvoidanceMode CollisionAvoidance::mode() const
{
  if (stopped_)
    return AvoidanceMode::Stopped;
  if (!params_.enabled)
    return AvoidanceMode::Disabled;
  if (recovery_)
    return AvoidanceMode::Recovery;
  return AvoidanceMode::Normal;
}

AvoidanceOutput CollisionAvoidance::makeOutput() const
{
  AvoidanceOutput out;
  out.joint_center = center_;
  out.intervals.assign(effectors_.size(), TaskInterval());
  out.interval_active.assign(effectors_.size(), false);
  out.commanded_targets.assign(effectors_.size(), Eigen::Vector3d::Zero());
  out.delta_q = Eigen::VectorXd::Zero(model_.dofCount());
  out.reason.reserve(kReasonCapacity);
  out.obstacle_b.reserve(kReasonCapacity);
  return out;
}

void CollisionAvoidance::addPair(const KinematicState& state, const PairDistance& pair, double d_yz)
{
  // Eq. 5 as (d_yz - |p|) n: equal to (d_yz / |p| - 1) p for |p| > 0, and finite (|dx| = d_yz)
  // at contact or penetration, where the red zone has stopped the robot anyway.
  const double length = std::max(pair.distance, 0.0);
  const Eigen::Vector3d dx = (d_yz - length) * pair.normal;
  const Eigen::Vector3d f = params_.spring_constant * dx;  // eq. 6
  // J_p: d p / d q, p = point_b - point_a, both points fixed on their links.
  // An obstacle (B) does not move: J_p = -J_a, the force pushes the segment away from it.
  model_.pointJacobian(state, pair.link_a, pair.point_a, jacobian_a_);
  if (pair.isObstaclePair())
  {
    jacobian_p_ = -jacobian_a_;
  }
  else
  {
    model_.pointJacobian(state, pair.link_b, pair.point_b, jacobian_b_);
    jacobian_p_ = jacobian_b_ - jacobian_a_;
  }
  // Eqs. 7-9: tau = J_p^T f, dq = C^-1 tau. The force acts on B along +n and on A along -n
  // (J_p^T f = J_b^T f + J_a^T (-f)), which opens the gap.
  tau_.noalias() = jacobian_p_.transpose() * f;
  dq_ += inverse_compliance_.cwiseProduct(tau_);
  dx_sum_ += dx;
  f_sum_ += f;
}

void CollisionAvoidance::holdOutputs(AvoidanceOutput& out) const
{
  // The joint center and the intervals as they were (nothing jumps when motion resumes); no
  // force this cycle, and no interval for the motion control to track.
  out.joint_center = center_;
  for (std::size_t e = 0; e < effectors_.size(); ++e)
  {
    out.intervals[e] = intervals_[e];
    out.interval_active[e] = false;
  }
  out.pushing_pairs = 0;
  out.delta_x.setZero();
  out.virtual_force.setZero();
  out.delta_q.setZero();
  out.delta_q_norm = 0.0;
}

bool CollisionAvoidance::checkInput(const KinematicState& state, const SelfDistanceResult& distances,
                                    const std::vector<EffectorTarget>& targets, AvoidanceOutput& out) const
{
  // Every value a cycle uses must be finite, else the cycle is refused with the field named: a
  // NaN compares false with every zone, so a cycle computed from it would see no red zone.
  const auto refuse = [&](const char* field, long index) {
    char buffer[kReasonCapacity];
    if (index >= 0)
      std::snprintf(buffer, sizeof buffer, "%s[%ld]: not finite, not a unit normal, an unknown link, or nearer than min_distance", field, index);
    else
      std::snprintf(buffer, sizeof buffer, "%s: not finite, not a unit normal, or an unknown link", field);
    out.reason.assign(buffer);
    return false;
  };
  // A normal is a unit vector, and a closest point lies on the robot: anything else is not a
  // self-distance result (and a huge value would overflow the force of eqs. 6-9).
  const auto pair_ok = [&](const PairDistance& pair) {
    const int links = model_.linkCount();
    return std::isfinite(pair.distance) && pair.normal.allFinite() &&
           std::abs(pair.normal.norm() - 1.0) <= kUnitTolerance && pair.point_a.allFinite() &&
           pair.point_b.allFinite() && pair.point_a.norm() <= kMaxPointNorm && pair.point_b.norm() <= kMaxPointNorm &&
           pair.link_a >= 0 && pair.link_a < links &&
           (pair.isObstaclePair() ? pair.link_b == -1 : pair.link_b >= 0 && pair.link_b < links);
  };
  if (state.q.size() != model_.dofCount() || !state.q.allFinite())
    return refuse("joint_state.position", -1);
  if (static_cast<int>(state.link_poses.size()) != model_.linkCount())
    return refuse("joint_state (forward kinematics)", -1);
  const PairDistance& minimum = distances.minimum;
  // No checked pair at all (+inf, no links) is valid only for a model without pairs.
  const bool no_pair =
      pair_count_ == 0 && minimum.link_a < 0 && minimum.link_b < 0 && minimum.distance == kInfinity;
  if (!no_pair && (!pair_ok(minimum) || minimum.isObstaclePair()))
    return refuse("self_distance.min_distance", -1);
  const PairDistance& obstacle_minimum = distances.obstacle_minimum;
  const bool has_obstacle = obstacle_minimum.isObstaclePair();
  if (has_obstacle && !pair_ok(obstacle_minimum))
    return refuse("self_distance.obstacle_minimum", -1);
  for (std::size_t k = 0; k < distances.pairs.size(); ++k)
  {
    const PairDistance& pair = distances.pairs[k];
    const double nearest = pair.isObstaclePair() ? (has_obstacle ? obstacle_minimum.distance : kInfinity)
                                                 : minimum.distance;
    if (!pair_ok(pair) || pair.distance < nearest)
      return refuse("self_distance.pairs", static_cast<long>(k));
  }
  if (targets.size() != effectors_.size())
    return refuse("targets (one per effector)", -1);
  for (std::size_t e = 0; e < targets.size(); ++e)
    if (targets[e].active && !targets[e].position.allFinite())
      return refuse("target", static_cast<long>(e));
  return true;
}

void CollisionAvoidance::refuseCycle(const char* reason, AvoidanceOutput& out) const
{
  // Nothing to compute from: hold the last outputs (never propagate a NaN), and tell the motion
  // control to hold (out.hold: no motion until a valid cycle). A latched stop stays latched.
  if (reason != nullptr)
    out.reason.assign(reason, std::min(std::strlen(reason), kReasonCapacity - 1));  // never grows
  out.input_valid = false;
  out.hold = true;
  holdOutputs(out);
  out.mode = mode();
  out.emergency_stop = stopped_;
  out.zone = Zone::Red;  // an unknown distance: the worst zone, never free
}

void CollisionAvoidance::step(const KinematicState& state, const SelfDistanceResult& distances,
                              const std::vector<EffectorTarget>& targets, double dt,
                              AvoidanceOutput& out)
{
  if (!checkInput(state, distances, targets, out))
  {
    refuseCycle(nullptr, out);  // out.reason: set by checkInput
    return;
  }
  out.input_valid = true;
  out.hold = false;

  // The pair in the worse zone (self or obstacle, each under its own zones) is the one reported
  // and the one the stop and the recovery are judged by.
  const PairDistance& pair = zonePair(distances, params_.zones, params_.obstacle_zones);
  const Zones& zones = pair.isObstaclePair() ? params_.obstacle_zones : params_.zones;
  const double d = pair.distance;
  out.min_distance = d;
  out.zone = zones.classify(d);
  out.link_a = pair.link_a;
  out.link_b = pair.link_b;
  out.obstacle_b.assign(pair.isObstaclePair() ? pairNameB(model_, distances, pair) : std::string());
  out.point_b = pair.point_b;
  out.min_vector = pair.p();
  last_min_distance_ = d;
  last_zone_ = out.zone;
  last_zones_ = zones;
  last_link_a_ = pair.link_a;
  last_link_b_ = pair.link_b;
  last_obstacle_.assign(out.obstacle_b);

  latchRedZoneStop(pair, distances, zones);
  out.emergency_stop = stopped_;
  out.reason.assign(stopped_ ? stop_reason_.c_str() : "");
  dq_.setZero();
  dx_sum_.setZero();
  f_sum_.setZero();
  out.pushing_pairs = 0;

  if (stopped_)
  {
    // Frozen: the motion control holds every arm and upper-body DOF; keep the outputs as they
    // were so that nothing jumps at the reset.
    holdOutputs(out);
    out.mode = AvoidanceMode::Stopped;
    for (std::size_t e = 0; e < effectors_.size(); ++e)
      out.commanded_targets[e] = targets[e].position;
    return;
  }

  if (params_.enabled)
    addVirtualForces(state, distances, out);
  const bool pushing = out.pushing_pairs > 0;
  if (!dq_.allFinite())
  {
    // Finite inputs can still overflow (checkInput bounds them, this is the last line): never
    // let a NaN into the filter state.
    refuseCycle("virtual force: joint center shift not finite", out);
    return;
  }
  if (recovery_ && d >= zones.yellow_zone)
    recovery_ = false;  // out of the yellow zone: targets count again

  const double share =
      std::max(activation(distances.minimum.distance, params_.zones),
               distances.obstacle_minimum.isObstaclePair()
                   ? activation(distances.obstacle_minimum.distance, params_.obstacle_zones)
                   : 0.0);
  updateJointCenter(state.q, pushing, share, dt);
  if (!updateTaskIntervals(state, targets, pushing, share, dt, out))
    return;

  out.joint_center = center_;
  out.delta_q = dq_;
  out.delta_q_norm = dq_.norm();
  out.delta_x = dx_sum_;
  out.virtual_force = f_sum_;
  out.mode = mode();
}

// Red zone (Section III: the robot freezes): stop in this very cycle, latched until
// resetEmergencyStop(). In force also with the avoidance disabled (`enabled: false`); only the
// start-up entry red_zone_stop removes it.
void CollisionAvoidance::latchRedZoneStop(const PairDistance& minimum, const SelfDistanceResult& distances,
                                          const Zones& zones)
{
  if (!params_.red_zone_stop || stopped_)
    return;
  const double d = minimum.distance;
  bool red = zones.classify(d) == Zone::Red;
  // Pushing out after a reset inside the red zone: only a worsening of that pair stops; any other
  // pair entering the red zone stops at once.
  const bool same_pair = minimum.link_a == recovery_link_a_ && minimum.link_b == recovery_link_b_ &&
                         (minimum.isObstaclePair() ? pairNameB(model_, distances, minimum) == recovery_obstacle_
                                                   : recovery_obstacle_.empty());
  if (recovery_ && same_pair)
    red = red && d < std::min(zones.red_zone, recovery_reference_ - params_.recovery_tolerance);
  if (!red)
    return;
  stopped_ = true;
  recovery_ = false;
  char buffer[kReasonCapacity];
  std::snprintf(buffer, sizeof buffer, "emergency stop: red zone entered, %s - %s at %.4f m < red zone %.4f m",
                minimum.link_a >= 0 ? model_.linkName(minimum.link_a).c_str() : "?",
                minimum.link_b >= 0 || minimum.isObstaclePair() ? pairNameB(model_, distances, minimum).c_str() : "?", d,
                zones.red_zone);
  stop_reason_.assign(buffer);
}

// Virtual force (eqs. 5-9) of the smallest pair, or of every pair inside the yellow zone.
void CollisionAvoidance::addVirtualForces(const KinematicState& state, const SelfDistanceResult& distances,
                                          AvoidanceOutput& out)
{
  const double d_yz = params_.zones.yellow_zone;
  const double obstacle_d_yz = params_.obstacle_zones.yellow_zone;
  if (params_.pairs == PairSelection::Smallest)
  {
    // The smallest self pair and the smallest robot-obstacle pair, each in its own yellow zone.
    const PairDistance& minimum = distances.minimum;
    if (minimum.distance < d_yz && minimum.link_a >= 0 && minimum.link_b >= 0)
    {
      addPair(state, minimum, d_yz);
      ++out.pushing_pairs;
    }
    const PairDistance& obstacle = distances.obstacle_minimum;
    if (obstacle.isObstaclePair() && obstacle.distance < obstacle_d_yz)
    {
      addPair(state, obstacle, obstacle_d_yz);
      ++out.pushing_pairs;
    }
    return;
  }
  // (checkInput has refused any pair with an unknown link or a value that is not finite.)
  for (const PairDistance& pair : distances.pairs)
  {
    const double yellow = pair.isObstaclePair() ? obstacle_d_yz : d_yz;
    if (pair.distance < yellow)
    {
      addPair(state, pair, yellow);
      ++out.pushing_pairs;
    }
  }
}

// Joint center q~ of eq. 4: q + dq (eq. 9) inside the yellow zone, the rest posture outside;
// inside the joint limits; low-pass filtered so that zone changes and pair switches (Fig. 6, t3)
// do not jump.
double CollisionAvoidance::activation(double d, const Zones& zones) const
{
  const double band = params_.activation_band;
  if (!(band > 0.0))
    return d < zones.yellow_zone ? 1.0 : 0.0;
  const double r = std::min(std::max((zones.yellow_zone - d) / band, 0.0), 1.0);
  return r * r * (3.0 - 2.0 * r);
}

void CollisionAvoidance::updateJointCenter(const Eigen::VectorXd& q, bool pushing, double activation, double dt)
{
  // With an activation band the center moves from the rest posture (outside) to q + dq (deeper
  // than the band) continuously: the nullspace's pull does not switch at the zone boundary.
  if (pushing)
    raw_center_ = (params_.rest_posture + activation * (q + dq_ - params_.rest_posture))
                      .cwiseMax(lower_)
                      .cwiseMin(upper_);
  else
    raw_center_ = params_.rest_posture.cwiseMax(lower_).cwiseMin(upper_);
  if (!initialized_)
  {
    center_ = raw_center_;
    initialized_ = true;
  }
  else
  {
    center_ += filterGain(dt, params_.joint_center_time_constant) * (raw_center_ - center_);
  }
}

// Task intervals (eq. 10, Fig. 3), one per effector with a target, low-pass filtered (Section
// IV). False if a displacement is not finite: the cycle is refused.
bool CollisionAvoidance::updateTaskIntervals(const KinematicState& state, const std::vector<EffectorTarget>& targets,
                                             bool pushing, double activation, double dt, AvoidanceOutput& out)
{
  const double interval_gain = filterGain(dt, params_.interval_time_constant);
  // Eq. 10's J# (jointCenterDisplacement) leaves out a DOF at a joint limit: the motion control
  // locks it there and moves the effector with the others, so a displacement computed with it
  // would be realized by a different motion of the arm, one that can close the pair it was meant
  // to open. The same for every effector of this cycle.
  if (pushing)
    for (Eigen::Index i = 0; i < metric_now_.size(); ++i)
      metric_now_[i] = state.q[i] <= lower_[i] + kAtLimit || state.q[i] >= upper_[i] - kAtLimit ? 0.0 : metric_[i];
  for (std::size_t e = 0; e < effectors_.size(); ++e)
  {
    TaskInterval& interval = intervals_[e];
    // In recovery the target is ignored: the interval holds the effector where it is plus the
    // displacement (approach distance 0), so the robot follows the joint center alone.
    out.interval_active[e] = targets[e].active && !recovery_;
    if (!targets[e].active)
    {
      // No task: nothing to deviate from; a new target starts with a zero interval.
      interval = TaskInterval();
      out.intervals[e] = interval;
      out.commanded_targets[e] = targets[e].position;
      continue;
    }
    Eigen::Vector3d displacement = Eigen::Vector3d::Zero();
    if (pushing)
    {
      displacement = jointCenterDisplacement(state, e);
      const Eigen::Vector3d offset =
          targets[e].position - state.link_poses[effectors_[e].link_index].translation();
      // The limit comes in over the activation band (in recovery it is whole: the target is
      // ignored), so the commanded target does not jump at the zone boundary.
      const Eigen::Vector3d unlimited = displacement;
      limitTargetPull(offset, displacement);
      if (!recovery_)
        displacement = unlimited + activation * (displacement - unlimited);
    }
    if (!displacement.allFinite())
    {
      // (The joint center and the intervals of the effectors before this one have taken this
      // cycle's finite values; they are held as they are.)
      refuseCycle("task interval: displacement not finite", out);
      return false;
    }
    // The displacement low-pass filtered (Section IV), the box spanned by it (Fig. 3).
    interval = spannedBox(interval.displacement + interval_gain * (displacement - interval.displacement));
    out.intervals[e] = interval;
    out.commanded_targets[e] = commandedTarget(targets[e].position, interval);
  }
  return true;
}

// Eq. 10 for effector e: where the joint center wants it, x_disp = -alpha J#^T grad H, clamped
// to max_displacement per axis.
Eigen::Vector3d CollisionAvoidance::jointCenterDisplacement(const KinematicState& state, std::size_t e)
{
  // grad H of eq. 4 around the center q + dq: W (q - (q + dq)) = -W dq.
  gradient_ = -params_.cost_weights.cwiseProduct(dq_);
  model_.pointJacobian(state, effectors_[e].link_index, state.link_poses[effectors_[e].link_index].translation(),
                       jacobian_e_);
  // J# = M J^T (J M J^T + lambda^2 I)^-1, so J#^T grad = (J M J^T + lambda^2 I)^-1 J M grad.
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity() * (params_.damping * params_.damping);
  for (Eigen::Index i = 0; i < jacobian_e_.cols(); ++i)
    a.noalias() += metric_now_[i] * jacobian_e_.col(i) * jacobian_e_.col(i).transpose();
  tau_ = metric_now_.cwiseProduct(gradient_);
  const Eigen::Vector3d jm_gradient = jacobian_e_ * tau_;
  // Eq. 10 with the sign that lowers H: x_disp = -alpha J#^T grad H.
  Eigen::Vector3d displacement = -params_.step_width * a.ldlt().solve(jm_gradient);
  displacement = displacement.cwiseMax(-params_.max_displacement).cwiseMin(params_.max_displacement);
  return displacement;
}

// Inside the yellow zone the target may pull the effector by at most approach_distance
// (`approach_limit: all`; `against`: only its pull against this displacement is limited, across
// it the target pulls freely; `separate`: against it and across it, each on its own); in
// recovery not at all (the target is ignored). Without this a target deep inside the body would
// pull the arm through it whatever eq. 10 says, since eq. 10's displacement is bounded by g d_yz.
// `offset`: target - effector.
void CollisionAvoidance::limitTargetPull(const Eigen::Vector3d& offset, Eigen::Vector3d& displacement) const
{
  const double reach = params_.approach_distance;
  if (recovery_)
  {
    displacement -= offset;
  }
  else if (params_.approach_limit == ApproachLimit::All)
  {
    displacement -= beyondReach(offset, reach);
  }
  else
  {
    const double length = displacement.norm();
    if (length > 0.0)
    {
      const Eigen::Vector3d away = displacement / length;
      const double along = away.dot(offset);
      if (-along > reach)  // the target lies further than reach against the displacement
        displacement += (-along - reach) * away;
      if (params_.approach_limit == ApproachLimit::Separate)
      {
        // Across the displacement, i.e. along the body: its own limit, so that a hand
        // held off a deep target can still glide toward it at approach_distance per
        // trajectory time constant (with `all` the pull into the body uses it up).
        displacement -= beyondReach(offset - along * away, reach);
      }
    }
    else if (params_.approach_limit == ApproachLimit::Separate)
    {
      displacement -= beyondReach(offset, reach);  // no direction to split along: as `all`
    }
  }
}

namespace
{
constexpr const char* kRestoredPrefix = "restored after a restart: ";
}  // namespace

void CollisionAvoidance::restoreEmergencyStop(const std::string& reason)
{
  stopped_ = true;
  recovery_ = false;
  stop_reason_ = kRestoredPrefix + (reason.empty() ? std::string("emergency stop (no reason recorded)") : reason);
  if (stop_reason_.size() >= kReasonCapacity)
    stop_reason_.resize(kReasonCapacity - 1);  // step() copies it without allocating
}

std::string CollisionAvoidance::persistentStopReason() const
{
  if (!stopped_)
    return std::string();
  const std::string prefix = kRestoredPrefix;
  return stop_reason_.compare(0, prefix.size(), prefix) == 0 ? stop_reason_.substr(prefix.size()) : stop_reason_;
}

bool CollisionAvoidance::resetEmergencyStop(bool force, const std::string& reason,
                                            std::string& message)
{
  const Zones& zones = last_zones_;
  const std::string why = reason.empty() ? std::string("(no reason given)") : reason;
  if (!stopped_)
  {
    message = "not stopped; nothing to reset (" + why + ")";
    return true;
  }
  const bool in_red = last_zone_ == Zone::Red;
  if (in_red && !force)
  {
    message = "refused: still inside the red zone (min distance " +
              formatNumber(last_min_distance_) + " m < " + formatNumber(zones.red_zone) +
              " m); call with force=true to recover (" + why + ")";
    return false;
  }
  stopped_ = false;
  recovery_ = last_min_distance_ < zones.yellow_zone;
  recovery_reference_ = last_min_distance_;
  recovery_link_a_ = last_link_a_;
  recovery_link_b_ = last_link_b_;
  recovery_obstacle_ = last_obstacle_;
  const std::string was = stop_reason_;
  stop_reason_.clear();
  message = std::string(force ? "forced reset" : "reset") + " of [" + was + "] (" + why + ")" +
            (recovery_ ? "; recovery: targets ignored until the yellow zone is left" : "");
  return true;
}

}  // namespace self_collision_avoidance
