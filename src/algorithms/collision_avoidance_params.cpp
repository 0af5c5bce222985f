// The collision avoidance's parameters (paper Section III.B-C, eqs. 5-10): the YAML section
// collision_avoidance, parsed and checked against the model, and the names of its enums.
#include <self_collision_avoidance/collision_avoidance.h>

#include <self_collision_avoidance/obstacles.h>
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/motion_control.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
namespace
{
[[noreturn]] void fail(const std::string& path, const std::string& what)
{
  throw ConfigError(path + ": " + what);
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
  return parseCollisionAvoidanceParams(root, model, robot,
                                       parseMotionControlConfig(root["motion_control"], model, "motion_control"));
}

CollisionAvoidanceParams parseCollisionAvoidanceParams(const YAML::Node& root,
                                                       const KinematicModel& model,
                                                       const RobotConfig& robot,
                                                       const MotionControlConfig& motion)
{
  const std::string path = "collision_avoidance";
  const YAML::Node section = requireNode(root, path, "");
  requireKnownKeys(section, path,
                   {"enabled", "pairs", "spring_constant", "compliance", "compliance_scale",
                    "step_width", "max_displacement",
                    "joint_center_time_constant", "interval_time_constant",
                    "recovery_tolerance", "approach_distance", "approach_limit", "activation_band", "marker_rate",
                    "red_zone_stop"});
  CollisionAvoidanceParams params;
  params.zones = robot.zones;
  params.obstacle_zones = parseObstacleConfig(root, robot.zones).zones;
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
  // Eq. 10 shifts the joint center only over DOFs the motion control commands.
  for (std::size_t i = 0; i < motion.commanded.size() && i < params.locked.size(); ++i)
    if (!motion.commanded[i])
      params.locked[i] = true;
  params.compliance_scale = requirePositive(section, "compliance_scale", path);
  params.step_width = requirePositive(section, "step_width", path);
  // H and J# of eq. 10 are the motion control's (see the header).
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
  params.activation_band = requireNonNegative(section, "activation_band", path);
  params.marker_rate = requireNonNegative(section, "marker_rate", path);
  validateCollisionAvoidanceParams(params, model, path);
  return params;
}

void validateCollisionAvoidanceParams(const CollisionAvoidanceParams& params,
                                      const KinematicModel& model, const std::string& path)
{
  const auto n = static_cast<Eigen::Index>(model.dofCount());
  validateZones(params.zones, joinPath(path, "zones"));
  validateZones(params.obstacle_zones, "obstacles.zones");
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
  non_negative(params.activation_band, "activation_band");
  if (!(params.activation_band < params.zones.yellow_zone - params.zones.red_zone))
    fail(joinPath(path, "activation_band"), "must be < yellow_zone - red_zone (" +
                                                formatNumber(params.zones.yellow_zone - params.zones.red_zone) +
                                                " m), got " + formatNumber(params.activation_band));
  if (!(params.activation_band < params.obstacle_zones.yellow_zone - params.obstacle_zones.red_zone))
    fail(joinPath(path, "activation_band"), "must be < the obstacle zones' yellow - red (" +
                                                formatNumber(params.obstacle_zones.yellow_zone -
                                                             params.obstacle_zones.red_zone) +
                                                " m), got " + formatNumber(params.activation_band));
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

}  // namespace self_collision_avoidance
