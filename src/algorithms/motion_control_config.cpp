// The motion control's configuration: the YAML section motion_control (paper Section III.A,
// eqs. 1-4, and Section IV), parsed and checked against the model.
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/config_util.h>

#include <string>

namespace self_collision_avoidance
{
namespace
{
// A per-DOF map {default: w, <dof>: w, ...}: every DOF gets the default unless named.
Eigen::VectorXd parseDofMap(const YAML::Node& parent, const std::string& key, const std::string& path,
                            const KinematicModel& model, bool allow_zero)
{
  const YAML::Node node = requireNode(parent, key, path);
  const std::string map_path = joinPath(path, key);
  const double fallback = allow_zero ? requireNonNegative(node, "default", map_path)
                                     : requirePositive(node, "default", map_path);
  Eigen::VectorXd values = Eigen::VectorXd::Constant(model.dofCount(), fallback);
  for (const std::string& name : mapKeys(node, map_path))
  {
    if (name == "default")
      continue;
    const int dof = model.dofIndex(name);
    if (dof < 0)
      throw ConfigError(joinPath(map_path, name) + ": unknown DOF (not a movable, non-mimic joint of the URDF)");
    values[dof] = allow_zero ? requireNonNegative(node, name, map_path) : requirePositive(node, name, map_path);
  }
  return values;
}

int parseDofName(const YAML::Node& node, const std::string& key, const std::string& path,
                 const KinematicModel& model, bool prismatic)
{
  const std::string name = requireString(node, key, path);
  const int dof = model.dofIndex(name);
  const std::string entry = joinPath(path, key);
  if (dof < 0)
    throw ConfigError(entry + ": '" + name + "' is not a DOF of the URDF");
  const JointType type = model.dofs()[dof].type;
  if (prismatic && type != JointType::Prismatic)
    throw ConfigError(entry + ": '" + name + "' must be a prismatic joint");
  if (!prismatic && type != JointType::Revolute && type != JointType::Continuous)
    throw ConfigError(entry + ": '" + name + "' must be a revolute or continuous joint");
  return dof;
}
}  // namespace

std::vector<bool> parseCommandedJoints(const YAML::Node& node, const std::string& path, const KinematicModel& model)
{
  const std::string list_path = joinPath(path, "commanded_joints");
  const YAML::Node list = node["commanded_joints"];
  if (!list.IsDefined() || list.IsNull())
    return std::vector<bool>(static_cast<std::size_t>(model.dofCount()), true);
  if (!list.IsSequence() || list.size() == 0)
    throw ConfigError(list_path + ": must be a non-empty list of joint (DOF) names");
  std::vector<bool> commanded(static_cast<std::size_t>(model.dofCount()), false);
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    const std::string entry = list_path + "[" + std::to_string(i) + "]";
    const std::string name = list[i].IsScalar() ? list[i].Scalar() : std::string();
    const int dof = model.dofIndex(name);
    if (dof < 0)
      throw ConfigError(entry + ": no such joint (DOF) in the URDF: '" + name + "'");
    if (commanded[static_cast<std::size_t>(dof)])
      throw ConfigError(entry + ": '" + name + "' is listed twice");
    commanded[static_cast<std::size_t>(dof)] = true;
  }
  return commanded;
}

MotionControlConfig parseMotionControlConfig(const YAML::Node& node, const KinematicModel& model,
                                             const std::string& path, double control_rate_override)
{
  if (!node.IsDefined() || node.IsNull())
    throw ConfigError((path.empty() ? std::string("motion_control") : path) + ": missing");
  MotionControlConfig config;
  config.control_rate = requirePositive(node, "control_rate", path);
  if (control_rate_override > 0.0)
    config.control_rate = control_rate_override;
  config.joint_state_timeout = requirePositive(node, "joint_state_timeout", path);
  config.guard_timeout = requirePositive(node, "guard_timeout", path);
  config.tf_timeout = requireNonNegative(node, "tf_timeout", path);
  config.marker_rate = requirePositive(node, "marker_rate", path);
  config.marker_scale = requirePositive(node, "marker_scale", path);

  const YAML::Node trajectory = requireNode(node, "trajectory", path);
  const std::string trajectory_path = joinPath(path, "trajectory");
  config.trajectory_time_constant = requirePositive(trajectory, "time_constant", trajectory_path);
  config.max_effector_speed = requirePositive(trajectory, "max_effector_speed", trajectory_path);
  config.tracking_gain = requirePositive(trajectory, "tracking_gain", trajectory_path);
  // The feedback of a discrete cycle is stable only for gain * dt < 1 (1 at the limit: dead-beat).
  if (config.tracking_gain >= config.control_rate)
    throw ConfigError(joinPath(trajectory_path, "tracking_gain") + ": must be < control_rate (" +
                      formatNumber(config.control_rate) + ") for a stable discrete feedback, got " +
                      formatNumber(config.tracking_gain));

  config.joint_limit_gain = requirePositive(node, "joint_limit_gain", path);
  config.command_lead = requireNonNegative(node, "command_lead", path);
  config.damping = requireNonNegative(node, "damping", path);
  config.ik_weights = parseDofMap(node, "ik_weights", path, model, false);
  config.nullspace_gain = requireNonNegative(node, "nullspace_gain", path);
  config.joint_center_weights = parseDofMap(node, "joint_center_weights", path, model, true);
  const double max_center_rate = (config.nullspace_gain * config.joint_center_weights).maxCoeff();
  if (max_center_rate >= config.control_rate)
    throw ConfigError(joinPath(path, "nullspace_gain") + ": nullspace_gain * joint_center_weights (max " +
                      formatNumber(max_center_rate) + ") must be < control_rate (" +
                      formatNumber(config.control_rate) + ") for a stable discrete nullspace motion");
  const YAML::Node limit_avoidance = requireNode(node, "joint_limit_avoidance", path);
  const std::string limit_avoidance_path = joinPath(path, "joint_limit_avoidance");
  config.joint_limit_border = requireNonNegative(limit_avoidance, "border", limit_avoidance_path);
  // The borders of a DOF's two limits must not overlap: the middle of its range stays free.
  if (config.joint_limit_border >= 0.5)
    throw ConfigError(joinPath(limit_avoidance_path, "border") + ": must be < 0.5 (a fraction of each DOF's range " +
                      "next to either limit), got " + formatNumber(config.joint_limit_border));
  config.joint_limit_weight = requireNonNegative(limit_avoidance, "weight", limit_avoidance_path);
  config.joint_limit_fade = requirePositive(limit_avoidance, "fade_displacement", limit_avoidance_path);
  // In the border both terms pull: the rate of the discrete nullspace motion is their sum.
  const double max_limit_rate =
      config.nullspace_gain * (config.joint_center_weights.maxCoeff() + config.joint_limit_weight);
  if (config.joint_limit_border > 0.0 && max_limit_rate >= config.control_rate)
    throw ConfigError(limit_avoidance_path + ": nullspace_gain * (max joint_center_weights + weight) (" +
                      formatNumber(max_limit_rate) + ") must be < control_rate (" +
                      formatNumber(config.control_rate) + ") for a stable discrete nullspace motion");

  const YAML::Node walking = requireNode(node, "walking", path);
  const std::string walking_path = joinPath(path, "walking");
  // Every entry named: a misspelt one, or one an older release had, is refused, not ignored.
  requireKnownKeys(walking, walking_path,
                   {"enabled", "dofs", "threshold", "gain", "max_speed", "max_yaw_rate", "stop_speed", "stop_yaw_rate",
                    "stall_progress", "stall_time", "re_reach"});
  WalkingConfig& w = config.walking;
  w.enabled = requireBool(walking, "enabled", walking_path);
  // A fixed-base robot has no walking DOFs: dofs may be absent when walking is off.
  if (w.enabled || walking["dofs"].IsDefined())
  {
    const YAML::Node dofs = requireNode(walking, "dofs", walking_path);
    const std::string dofs_path = joinPath(walking_path, "dofs");
    w.x_dof = parseDofName(dofs, "x", dofs_path, model, true);
    w.y_dof = parseDofName(dofs, "y", dofs_path, model, true);
    w.yaw_dof = parseDofName(dofs, "yaw", dofs_path, model, false);
    if (w.x_dof == w.y_dof)
      throw ConfigError(joinPath(dofs_path, "y") + ": must differ from x");
  }
  w.threshold = requirePositive(walking, "threshold", walking_path);
  w.gain = requireNonNegative(walking, "gain", walking_path);
  w.max_speed = requirePositive(walking, "max_speed", walking_path);
  w.max_yaw_rate = requireNonNegative(walking, "max_yaw_rate", walking_path);
  w.stop_speed = requirePositive(walking, "stop_speed", walking_path);
  w.stop_yaw_rate = requirePositive(walking, "stop_yaw_rate", walking_path);
  w.stall_progress = requirePositive(walking, "stall_progress", walking_path);
  w.stall_time = requirePositive(walking, "stall_time", walking_path);
  w.re_reach = requireBool(walking, "re_reach", walking_path);
  config.commanded = parseCommandedJoints(node, path, model);
  // The walk request is the walking DOFs' velocity: they are commanded while walking is on.
  if (w.enabled)
    for (const int dof : {w.x_dof, w.y_dof, w.yaw_dof})
      if (!config.commanded[static_cast<std::size_t>(dof)])
        throw ConfigError(joinPath(path, "commanded_joints") + ": must list the walking DOF '" +
                          model.dofs()[static_cast<std::size_t>(dof)].name + "' (walking.enabled is true)");
  return config;
}

}  // namespace self_collision_avoidance
