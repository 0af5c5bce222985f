// Collision avoidance: virtual force, joint center, task interval, red-zone stop (paper Section
// III.B-C, eqs. 5-10). See the header for the equations and the equilibrium analysis.
#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/motion_control.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>

namespace self_collision_avoidance
{
namespace
{
constexpr std::size_t kReasonCapacity = 512;  // reserved so step() never allocates
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kUnitTolerance = 1e-6;  // |normal| - 1 of a self-distance normal
constexpr double kMaxPointNorm = 1e6;    // m from the root: no closest point of a robot is further

[[noreturn]] void fail(const std::string& path, const std::string& what)
{
  throw ConfigError(path + ": " + what);
}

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
// reach (zero if it is no longer). Returned by value, fixed size: no allocation in step().
Eigen::Vector3d beyondReach(const Eigen::Vector3d& pull, double reach)
{
  const double length = pull.norm();
  return length > reach ? Eigen::Vector3d(pull * (1.0 - reach / length)) : Eigen::Vector3d::Zero();
}

// Refuses keys the section does not know: a misspelt key would otherwise be ignored silently.
void requireKnownKeys(const YAML::Node& node, const std::string& path,
                      const std::vector<std::string>& known)
{
  for (const std::string& key : mapKeys(node, path))
  {
    if (std::find(known.begin(), known.end(), key) != known.end())
      continue;
    std::string list;
    for (const std::string& name : known)
      list += (list.empty() ? "" : ", ") + name;
    fail(joinPath(path, key), "unknown key (expected one of " + list + ")");
  }
}

// A per-DOF vector from {default: v, joints: {name: v, ...}}; every value > 0 (or >= 0).
Eigen::VectorXd perJointVector(const YAML::Node& section, const std::string& key,
                               const std::string& path, const KinematicModel& model,
                               bool allow_zero)
{
  const std::string here = joinPath(path, key);
  const YAML::Node node = requireNode(section, key, path);
  if (key == "compliance")
    requireKnownKeys(node, here, {"default", "joints", "locked"});
  else
    requireKnownKeys(node, here, {"default", "joints"});
  const double fallback = allow_zero ? requireNonNegative(node, "default", here)
                                     : requirePositive(node, "default", here);
  Eigen::VectorXd values = Eigen::VectorXd::Constant(model.dofCount(), fallback);
  const YAML::Node joints = node["joints"];
  if (joints.IsDefined() && !joints.IsNull())
  {
    const std::string joints_path = joinPath(here, "joints");
    for (const std::string& name : mapKeys(joints, joints_path))
    {
      const int dof = model.dofIndex(name);
      if (dof < 0)
        fail(joinPath(joints_path, name), "no such joint (DOF) in the URDF");
      values[dof] = allow_zero ? requireNonNegative(joints, name, joints_path)
                               : requirePositive(joints, name, joints_path);
    }
  }
  return values;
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

namespace
{
// Every value of the enums, in the order the error texts list them.
constexpr PairSelection kPairSelections[] = {PairSelection::Smallest, PairSelection::All};
constexpr ApproachLimit kApproachLimits[] = {ApproachLimit::All, ApproachLimit::Against, ApproachLimit::Separate};

// "'a', 'b' or 'c'" from the names of `values`.
template <typename Enum, std::size_t N>
std::string quotedChoices(const Enum (&values)[N], const char* (*name)(Enum))
{
  std::string text;
  for (std::size_t i = 0; i < N; ++i)
  {
    if (i > 0)
      text += i + 1 == N ? " or " : ", ";
    text += std::string("'") + name(values[i]) + "'";
  }
  return text;
}
}  // namespace

const char* pairSelectionName(PairSelection pairs)
{
  return pairs == PairSelection::All ? "all" : "smallest";
}

std::string pairSelectionChoices()
{
  return quotedChoices(kPairSelections, pairSelectionName);
}

std::string approachLimitChoices()
{
  return quotedChoices(kApproachLimits, approachLimitName);
}

bool parsePairSelection(const std::string& name, PairSelection& pairs)
{
  for (const PairSelection value : kPairSelections)
    if (name == pairSelectionName(value))
    {
      pairs = value;
      return true;
    }
  return false;
}

const char* approachLimitName(ApproachLimit limit)
{
  switch (limit)
  {
    case ApproachLimit::All:
      return "all";
    case ApproachLimit::Against:
      return "against";
    case ApproachLimit::Separate:
      return "separate";
  }
  return "unknown";
}

bool parseApproachLimit(const std::string& name, ApproachLimit& limit)
{
  for (const ApproachLimit value : kApproachLimits)
    if (name == approachLimitName(value))
    {
      limit = value;
      return true;
    }
  return false;
}

CollisionAvoidanceParams parseCollisionAvoidanceParams(const YAML::Node& root,
                                                       const KinematicModel& model,
                                                       const RobotConfig& robot)
{
  const std::string path = "collision_avoidance";
  const YAML::Node section = requireNode(root, path, "");
  requireKnownKeys(section, path,
                   {"enabled", "pairs", "spring_constant", "compliance", "compliance_scale",
                    "step_width", "max_displacement",
                    "joint_center_time_constant", "interval_time_constant",
                    "recovery_tolerance", "approach_distance", "approach_limit", "marker_rate",
                    "red_zone_stop"});
  CollisionAvoidanceParams params;
  params.zones = robot.zones;
  params.rest_posture = robot.rest_posture;
  params.enabled = requireBool(section, "enabled", path);
  // Optional, true when absent: only a start-up entry can switch the stop off, never `enabled`.
  params.red_zone_stop = section["red_zone_stop"].IsDefined() ? requireBool(section, "red_zone_stop", path) : true;

  const std::string pairs = requireString(section, "pairs", path);
  if (!parsePairSelection(pairs, params.pairs))
    fail(joinPath(path, "pairs"), "must be " + pairSelectionChoices() + ", got '" + pairs + "'");

  params.spring_constant = requirePositive(section, "spring_constant", path);
  params.compliance = perJointVector(section, "compliance", path, model, false);
  params.locked.assign(model.dofCount(), false);
  const YAML::Node compliance = section["compliance"];
  const YAML::Node locked = compliance["locked"];
  const std::string locked_path = joinPath(joinPath(path, "compliance"), "locked");
  if (locked.IsDefined() && !locked.IsNull())
  {
    if (!locked.IsSequence())
      fail(locked_path, "must be a list of joint names");
    for (std::size_t i = 0; i < locked.size(); ++i)
    {
      const std::string entry = locked_path + "[" + std::to_string(i) + "]";
      if (!locked[i].IsScalar())
        fail(entry, "must be a joint name");
      const int dof = model.dofIndex(locked[i].Scalar());
      if (dof < 0)
        fail(entry, "no such joint (DOF) in the URDF: '" + locked[i].Scalar() + "'");
      params.locked[dof] = true;
    }
  }
  params.compliance_scale = requirePositive(section, "compliance_scale", path);
  params.step_width = requirePositive(section, "step_width", path);
  // H and J# of eq. 10 are the motion control's (see the header).
  const MotionControlConfig motion =
      parseMotionControlConfig(root["motion_control"], model, "motion_control");
  params.cost_weights = motion.joint_center_weights;
  params.ik_weights = motion.ik_weights;
  params.damping = motion.damping;
  params.max_displacement = requirePositive(section, "max_displacement", path);
  params.joint_center_time_constant =
      requireNonNegative(section, "joint_center_time_constant", path);
  params.interval_time_constant = requireNonNegative(section, "interval_time_constant", path);
  params.recovery_tolerance = requireNonNegative(section, "recovery_tolerance", path);
  params.approach_distance = requireNonNegative(section, "approach_distance", path);
  const std::string limit = requireString(section, "approach_limit", path);
  if (!parseApproachLimit(limit, params.approach_limit))
    fail(joinPath(path, "approach_limit"), "must be " + approachLimitChoices() + ", got '" + limit + "'");
  params.marker_rate = requireNonNegative(section, "marker_rate", path);
  validateCollisionAvoidanceParams(params, model, path);
  return params;
}

void validateCollisionAvoidanceParams(const CollisionAvoidanceParams& params,
                                      const KinematicModel& model, const std::string& path)
{
  const auto n = static_cast<Eigen::Index>(model.dofCount());
  validateZones(params.zones, joinPath(path, "zones"));
  auto positive = [&](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value))
      fail(joinPath(path, name), "must be > 0, got " + formatNumber(value));
  };
  auto non_negative = [&](double value, const char* name) {
    if (!(value >= 0.0) || !std::isfinite(value))
      fail(joinPath(path, name), "must be >= 0, got " + formatNumber(value));
  };
  positive(params.spring_constant, "spring_constant");
  positive(params.compliance_scale, "compliance_scale");
  positive(params.step_width, "step_width");
  non_negative(params.damping, "damping");
  positive(params.max_displacement, "max_displacement");
  non_negative(params.joint_center_time_constant, "joint_center_time_constant");
  non_negative(params.interval_time_constant, "interval_time_constant");
  non_negative(params.recovery_tolerance, "recovery_tolerance");
  non_negative(params.approach_distance, "approach_distance");
  non_negative(params.marker_rate, "marker_rate");
  auto per_dof = [&](const Eigen::VectorXd& v, const std::string& name, bool allow_zero) {
    if (v.size() != n)
      fail(name, "must have " + std::to_string(n) + " entries (one per DOF), got " +
                     std::to_string(v.size()));
    for (Eigen::Index i = 0; i < n; ++i)
      if (!(allow_zero ? v[i] >= 0.0 : v[i] > 0.0) || !std::isfinite(v[i]))
        fail(name + "." + model.dofs()[i].name,
             std::string(allow_zero ? "must be >= 0" : "must be > 0") + ", got " +
                 formatNumber(v[i]));
  };
  per_dof(params.compliance, joinPath(path, "compliance"), false);
  per_dof(params.cost_weights, "motion_control.joint_center_weights", true);
  per_dof(params.ik_weights, "motion_control.ik_weights", false);
  if (static_cast<Eigen::Index>(params.locked.size()) != n)
    fail(joinPath(path, "compliance.locked"), "must have one flag per DOF");
  if (params.rest_posture.size() != n)
    fail("rest_posture", "must have " + std::to_string(n) + " entries");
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
  center_ = params_.rest_posture.cwiseMax(lower_).cwiseMin(upper_);
  intervals_.assign(effectors_.size(), TaskInterval());
  stop_reason_.reserve(kReasonCapacity);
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
  return out;
}

void CollisionAvoidance::addPair(const KinematicState& state, const PairDistance& pair)
{
  const double d_yz = params_.zones.yellow_zone;
  // Eq. 5 as (d_yz - |p|) n: equal to (d_yz / |p| - 1) p for |p| > 0, and finite (|dx| = d_yz)
  // at contact or penetration, where the red zone has stopped the robot anyway.
  const double length = std::max(pair.distance, 0.0);
  const Eigen::Vector3d dx = (d_yz - length) * pair.normal;
  const Eigen::Vector3d f = params_.spring_constant * dx;  // eq. 6
  // J_p: d p / d q, p = point_b - point_a, both points fixed on their links.
  model_.pointJacobian(state, pair.link_b, pair.point_b, jacobian_b_);
  model_.pointJacobian(state, pair.link_a, pair.point_a, jacobian_a_);
  jacobian_p_ = jacobian_b_ - jacobian_a_;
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
           pair.link_a >= 0 && pair.link_b >= 0 && pair.link_a < links && pair.link_b < links;
  };
  if (state.q.size() != model_.dofCount() || !state.q.allFinite())
    return refuse("joint_state.position", -1);
  if (static_cast<int>(state.link_poses.size()) != model_.linkCount())
    return refuse("joint_state (forward kinematics)", -1);
  const PairDistance& minimum = distances.minimum;
  // No checked pair at all (+inf, no links) is valid only for a model without pairs.
  const bool no_pair =
      pair_count_ == 0 && minimum.link_a < 0 && minimum.link_b < 0 && minimum.distance == kInfinity;
  if (!no_pair && !pair_ok(minimum))
    return refuse("self_distance.min_distance", -1);
  for (std::size_t k = 0; k < distances.pairs.size(); ++k)
    if (!pair_ok(distances.pairs[k]) || distances.pairs[k].distance < minimum.distance)
      return refuse("self_distance.pairs", static_cast<long>(k));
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
  const Eigen::VectorXd& q = state.q;
  const PairDistance& minimum = distances.minimum;
  const double d = minimum.distance;
  const Zones& zones = params_.zones;

  if (!checkInput(state, distances, targets, out))
  {
    refuseCycle(nullptr, out);  // out.reason: set by checkInput
    return;
  }
  out.input_valid = true;
  out.hold = false;

  out.min_distance = d;
  out.zone = zones.classify(d);
  out.link_a = minimum.link_a;
  out.link_b = minimum.link_b;
  out.point_b = minimum.point_b;
  out.min_vector = minimum.p();
  last_min_distance_ = d;
  last_zone_ = out.zone;

  // Red zone: stop in this very cycle, latched until resetEmergencyStop(). In force also with
  // the avoidance disabled (`enabled: false`); only the start-up entry red_zone_stop removes it.
  if (params_.red_zone_stop && !stopped_)
  {
    bool red = out.zone == Zone::Red;
    if (recovery_)  // pushing out after a reset inside the red zone: only a worsening stops
      red = red && d < std::min(zones.red_zone, recovery_reference_ - params_.recovery_tolerance);
    if (red)
    {
      stopped_ = true;
      recovery_ = false;
      char buffer[kReasonCapacity];
      std::snprintf(buffer, sizeof buffer,
                    "emergency stop: red zone entered, %s - %s at %.4f m < red zone %.4f m",
                    minimum.link_a >= 0 ? model_.linkName(minimum.link_a).c_str() : "?",
                    minimum.link_b >= 0 ? model_.linkName(minimum.link_b).c_str() : "?", d,
                    zones.red_zone);
      stop_reason_.assign(buffer);
    }
  }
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

  // Virtual force (eqs. 5-9) of the smallest pair, or of every pair inside the yellow zone.
  if (params_.enabled)
  {
    if (params_.pairs == PairSelection::Smallest)
    {
      if (d < zones.yellow_zone && minimum.link_a >= 0 && minimum.link_b >= 0)
      {
        addPair(state, minimum);
        ++out.pushing_pairs;
      }
    }
    else
    {
      // (checkInput has refused any pair with an unknown link or a value that is not finite.)
      for (const PairDistance& pair : distances.pairs)
        if (pair.distance < zones.yellow_zone)
        {
          addPair(state, pair);
          ++out.pushing_pairs;
        }
    }
  }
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

  // Joint center: q + dq inside the yellow zone, the rest posture outside; inside the joint
  // limits; low-pass filtered so that zone changes and pair switches (Fig. 6, t3) do not jump.
  if (pushing)
    raw_center_ = (q + dq_).cwiseMax(lower_).cwiseMin(upper_);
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

  // Task intervals (eq. 10), one per effector with a target.
  const double interval_gain = filterGain(dt, params_.interval_time_constant);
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
      // grad H of eq. 4 around the center q + dq: W (q - (q + dq)) = -W dq.
      gradient_ = -params_.cost_weights.cwiseProduct(dq_);
      model_.pointJacobian(state, effectors_[e].link_index,
                           state.link_poses[effectors_[e].link_index].translation(), jacobian_e_);
      // J# = M J^T (J M J^T + lambda^2 I)^-1, so J#^T grad = (J M J^T + lambda^2 I)^-1 J M grad.
      Eigen::Matrix3d a = Eigen::Matrix3d::Identity() * (params_.damping * params_.damping);
      for (Eigen::Index i = 0; i < jacobian_e_.cols(); ++i)
        a.noalias() += metric_[i] * jacobian_e_.col(i) * jacobian_e_.col(i).transpose();
      tau_ = metric_.cwiseProduct(gradient_);
      const Eigen::Vector3d jm_gradient = jacobian_e_ * tau_;
      // Eq. 10 with the sign that lowers H: x_disp = -alpha J#^T grad H.
      displacement = -params_.step_width * a.ldlt().solve(jm_gradient);
      displacement = displacement.cwiseMax(-params_.max_displacement)
                         .cwiseMin(params_.max_displacement);
      // Inside the yellow zone the target may pull the effector by at most approach_distance
      // (`approach_limit: all`; `against`: only its pull against this displacement is limited,
      // across it the target pulls freely; `separate`: against it and across it, each on its
      // own); in recovery not at all (the target is ignored).
      // Without this a target deep inside the body would pull the arm through it whatever
      // eq. 10 says, since eq. 10's displacement is bounded by g d_yz.
      const Eigen::Vector3d offset =
          targets[e].position - state.link_poses[effectors_[e].link_index].translation();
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
    if (!displacement.allFinite())
    {
      // (The joint center and the intervals of the effectors before this one have taken this
      // cycle's finite values; they are held as they are.)
      refuseCycle("task interval: displacement not finite", out);
      return;
    }
    // The box spans from the target to the displacement (Fig. 3); all three filtered.
    const Eigen::Vector3d lower = displacement.cwiseMin(0.0);
    const Eigen::Vector3d upper = displacement.cwiseMax(0.0);
    interval.displacement += interval_gain * (displacement - interval.displacement);
    interval.lower += interval_gain * (lower - interval.lower);
    interval.upper += interval_gain * (upper - interval.upper);
    out.intervals[e] = interval;
    out.commanded_targets[e] = commandedTarget(targets[e].position, interval);
  }

  out.joint_center = center_;
  out.delta_q = dq_;
  out.delta_q_norm = dq_.norm();
  out.delta_x = dx_sum_;
  out.virtual_force = f_sum_;
  out.mode = mode();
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
  const Zones& zones = params_.zones;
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
  const std::string was = stop_reason_;
  stop_reason_.clear();
  message = std::string(force ? "forced reset" : "reset") + " of [" + was + "] (" + why + ")" +
            (recovery_ ? "; recovery: targets ignored until the yellow zone is left" : "");
  return true;
}

}  // namespace self_collision_avoidance
