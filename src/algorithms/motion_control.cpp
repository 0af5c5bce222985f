// Whole-body motion control: paper Section III.A (eqs. 1-4) and Section IV. The design is
// described at the top of include/self_collision_avoidance/motion_control.h.
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/config_util.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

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

// The difference q - center, the short way round for continuous joints.
double jointDifference(double q, double center, bool continuous)
{
  double d = q - center;
  if (continuous)
    d = std::remainder(d, 2.0 * M_PI);
  return d;
}

bool allFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Moves `point` toward `goal` by the first-order low pass of time constant tau over dt, at
// most max_step; returns the step taken.
Eigen::Vector3d lowPassStep(Eigen::Vector3d& point, const Eigen::Vector3d& goal, double dt, double tau,
                            double max_step)
{
  Eigen::Vector3d step = (goal - point) * (1.0 - std::exp(-dt / tau));
  const double length = step.norm();
  if (length > max_step)
    step *= max_step / length;
  point += step;
  return step;
}
}  // namespace

// The joint limit avoidance term of H (motion_control.h, step 3).
double jointLimitAvoidanceGradient(double q, double center, double lower, double upper, double border, double weight)
{
  const double width = border * (upper - lower);
  const double edge_lo = std::min(lower + width, center);
  const double edge_hi = std::max(upper - width, center);
  return weight * (q - std::min(std::max(q, edge_lo), edge_hi));
}

// ---------------------------------------------------------------------------------------------
MotionControlConfig parseMotionControlConfig(const YAML::Node& node, const KinematicModel& model,
                                             const std::string& path)
{
  if (!node.IsDefined() || node.IsNull())
    throw ConfigError((path.empty() ? std::string("motion_control") : path) + ": missing");
  MotionControlConfig config;
  config.control_rate = requirePositive(node, "control_rate", path);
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
  WalkingConfig& w = config.walking;
  w.enabled = requireBool(walking, "enabled", walking_path);
  const YAML::Node dofs = requireNode(walking, "dofs", walking_path);
  const std::string dofs_path = joinPath(walking_path, "dofs");
  w.x_dof = parseDofName(dofs, "x", dofs_path, model, true);
  w.y_dof = parseDofName(dofs, "y", dofs_path, model, true);
  w.yaw_dof = parseDofName(dofs, "yaw", dofs_path, model, false);
  if (w.x_dof == w.y_dof)
    throw ConfigError(joinPath(dofs_path, "y") + ": must differ from x");
  w.threshold = requirePositive(walking, "threshold", walking_path);
  w.delay = requireNonNegative(walking, "delay", walking_path);
  w.gain = requireNonNegative(walking, "gain", walking_path);
  w.max_speed = requirePositive(walking, "max_speed", walking_path);
  w.max_yaw_rate = requireNonNegative(walking, "max_yaw_rate", walking_path);
  w.stop_speed = requirePositive(walking, "stop_speed", walking_path);
  w.stop_yaw_rate = requirePositive(walking, "stop_yaw_rate", walking_path);
  w.stall_threshold = requirePositive(walking, "stall_threshold", walking_path);
  w.stall_progress = requirePositive(walking, "stall_progress", walking_path);
  w.stall_time = requirePositive(walking, "stall_time", walking_path);
  if (w.stall_threshold >= w.threshold)
    throw ConfigError(joinPath(walking_path, "stall_threshold") + ": must be < threshold (" +
                      formatNumber(w.threshold) + " m), the dead band it closes");
  return config;
}

const char* statusName(MotionControlStatus status)
{
  switch (status)
  {
    case MotionControlStatus::Ok:
      return "ok";
    case MotionControlStatus::EmergencyStop:
      return "emergency stop";
    case MotionControlStatus::Holding:
      return "holding";
    case MotionControlStatus::NoState:
      return "no joint state";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
namespace
{
int checkedTaskDim(int task_dim)
{
  if (task_dim < 0 || task_dim > WeightedPseudoInverse::kMaxTaskDim)
    throw std::invalid_argument("WeightedPseudoInverse: task dimension " + std::to_string(task_dim) +
                                " outside [0, " + std::to_string(WeightedPseudoInverse::kMaxTaskDim) +
                                "] (at most four position tasks)");
  return task_dim;
}
}  // namespace

WeightedPseudoInverse::WeightedPseudoInverse(int task_dim, int dof_count)
  : JWi_(checkedTaskDim(task_dim), dof_count)
  , A_(task_dim, task_dim)
  , eigen_(task_dim)
  , B_(task_dim, dof_count)
  , BWi_(task_dim, dof_count)
  , scale_(task_dim)
  , scaled_Ut_(task_dim, task_dim)
  , scaled_B_(task_dim, dof_count)
  , pinv_(dof_count, task_dim)
  , nullspace_(dof_count, dof_count)
{
  JWi_.setZero();
  A_.setZero();
  B_.setZero();
  BWi_.setZero();
  scale_.setZero();
  scaled_Ut_.setZero();
  scaled_B_.setZero();
  pinv_.setZero();
  nullspace_.setIdentity();
}

void WeightedPseudoInverse::compute(const Eigen::MatrixXd& J, const Eigen::VectorXd& inverse_weights,
                                    double damping)
{
  if (J.rows() != A_.rows() || J.cols() != nullspace_.rows() || inverse_weights.size() != J.cols())
    throw std::invalid_argument("WeightedPseudoInverse::compute: sizes differ from the construction");
  const int m = static_cast<int>(J.rows());
  if (m == 0)
  {
    nullspace_.setIdentity();
    rank_ = 0;
    return;
  }
  JWi_.noalias() = J * inverse_weights.asDiagonal();
  A_.noalias() = JWi_ * J.transpose();
  eigen_.compute(A_, Eigen::ComputeEigenvectors);
  const auto& s = eigen_.eigenvalues();
  const TaskMatrix& U = eigen_.eigenvectors();
  B_.noalias() = U.transpose() * J;
  BWi_.noalias() = U.transpose() * JWi_;

  // Damped inverse: W^-1 J^T U (S + lambda^2)^-1 U^T = BWi^T (S + lambda^2)^-1 U^T.
  const double lambda2 = damping * damping;
  const double tolerance = kRankTolerance * std::max(s.maxCoeff(), 1.0);
  for (int i = 0; i < m; ++i)
  {
    const double si = std::max(s[i], 0.0);
    // A direction without any task content (zero rows) has b_i = 0: it adds nothing either way;
    // with no damping it must be skipped rather than divided by zero.
    scale_[i] = (si > tolerance || lambda2 > 0.0) ? 1.0 / (si + lambda2) : 0.0;
  }
  // Plain operands only: a product with an expression operand would evaluate it into a heap
  // temporary.
  scaled_Ut_ = scale_.asDiagonal() * U.transpose();
  pinv_.noalias() = BWi_.transpose() * scaled_Ut_;

  // Exact projector: each kept direction is removed W-orthogonally, normalised by its own
  // b_i W^-1 b_i^T (= s_i up to rounding) so the projector is idempotent even for small s_i.
  rank_ = 0;
  for (int i = 0; i < m; ++i)
  {
    const double norm = B_.row(i).dot(BWi_.row(i));
    if (s[i] > tolerance && norm > 0.0)
    {
      scale_[i] = 1.0 / norm;
      ++rank_;
    }
    else
      scale_[i] = 0.0;
  }
  scaled_B_ = scale_.asDiagonal() * B_;
  nullspace_.noalias() = -BWi_.transpose() * scaled_B_;
  nullspace_.diagonal().array() += 1.0;
}

void MotionController::slowNullspaceNearSingularities()
{
  // Per effector, the smallest eigenvalue of its own block of J W^-1 J^T (the columns in use):
  // below damping^2 the nullspace motion of the DOFs that move this effector fades out
  // (smoothstep), so that the exact projector's fast-turning weak direction cannot act as a
  // high-gain feedback (see the header).
  const double full = std::max(config_.damping * config_.damping, WeightedPseudoInverse::kRankTolerance);
  const auto& A = solver_.taskMetric();
  xi_gain_.setOnes();
  for (std::size_t e = 0; e < state_.size(); ++e)
  {
    if (!state_[e].has_target)
      continue;
    const int row = 3 * static_cast<int>(e);
    const Eigen::Matrix3d block = A.block<3, 3>(row, row);
    block_eigen_.computeDirect(block, Eigen::EigenvaluesOnly);
    const double r = std::min(std::max(block_eigen_.eigenvalues()[0], 0.0) / full, 1.0);
    const double gain = r * r * (3.0 - 2.0 * r);
    if (gain >= 1.0)
      continue;
    // By the tree, not by the numbers: a DOF whose column vanishes only in this configuration
    // (the shoulder yaw of a straight arm) belongs to the slowed set all the same.
    const std::vector<bool>& moves = moves_effector_[e];
    for (int i = 0; i < n_; ++i)
      if (moves[static_cast<std::size_t>(i)])
        xi_gain_[i] = std::min(xi_gain_[i], gain);
  }
  xi_masked_.array() *= xi_gain_.array();
}

// ---------------------------------------------------------------------------------------------
MotionController::MotionController(std::shared_ptr<const KinematicModel> model, const RobotConfig& robot,
                                   const MotionControlConfig& config)
  : model_(std::move(model))
  , config_(config)
  , effectors_(robot.effectors)
  , max_target_distance_(robot.input_checks.max_target_distance)
  , n_(model_ ? model_->dofCount() : 0)
  , m_(3 * static_cast<int>(robot.effectors.size()))
  , solver_(3 * static_cast<int>(robot.effectors.size()), model_ ? model_->dofCount() : 0)
{
  if (!model_)
    throw std::invalid_argument("MotionController: no kinematic model");
  if (config_.ik_weights.size() != n_ || config_.joint_center_weights.size() != n_ ||
      robot.rest_posture.size() != n_)
    throw std::invalid_argument("MotionController: ik_weights, joint_center_weights and rest_posture need one "
                                "entry per DOF");
  if (!(config_.ik_weights.array() > 0.0).all())
    throw std::invalid_argument("MotionController: ik_weights must be > 0");
  for (const Effector& e : effectors_)
    if (e.link_index < 0 || e.link_index >= model_->linkCount())
      throw std::invalid_argument("MotionController: effector '" + e.name + "' has no link");
  const WalkingConfig& w = config_.walking;
  for (int dof : {w.x_dof, w.y_dof, w.yaw_dof})
    if (dof < 0 || dof >= n_)
      throw std::invalid_argument("MotionController: walking DOFs not set");

  lower_ = model_->lowerLimits();
  upper_ = model_->upperLimits();
  velocity_limit_ = model_->velocityLimits();
  continuous_.assign(static_cast<std::size_t>(n_), false);
  walking_dof_.assign(static_cast<std::size_t>(n_), false);
  for (int i = 0; i < n_; ++i)
    continuous_[static_cast<std::size_t>(i)] = model_->dofs()[static_cast<std::size_t>(i)].type == JointType::Continuous;
  walking_dof_[static_cast<std::size_t>(w.x_dof)] = true;
  walking_dof_[static_cast<std::size_t>(w.y_dof)] = true;
  walking_dof_[static_cast<std::size_t>(w.yaw_dof)] = true;
  velocity_limit_[w.x_dof] = std::min(velocity_limit_[w.x_dof], w.max_speed);
  velocity_limit_[w.y_dof] = std::min(velocity_limit_[w.y_dof], w.max_speed);
  velocity_limit_[w.yaw_dof] = std::min(velocity_limit_[w.yaw_dof], w.max_yaw_rate);
  inverse_weights_ = config_.ik_weights.cwiseInverse();
  for (const Effector& e : effectors_)
  {
    std::vector<bool> moves(static_cast<std::size_t>(n_), false);
    for (int i = 0; i < n_; ++i)
      moves[static_cast<std::size_t>(i)] = model_->dofMovesLink(i, e.link_index);
    moves_effector_.push_back(moves);
  }

  state_.assign(effectors_.size(), EffectorState());
  joint_center_ = robot.rest_posture.cwiseMax(lower_).cwiseMin(upper_);
  hold_q_ = joint_center_;

  kin_ = model_->makeState();
  kin_pred_ = model_->makeState();
  q_ref_ = joint_center_;
  J_full_ = Eigen::MatrixXd::Zero(m_, n_);
  J_masked_ = Eigen::MatrixXd::Zero(m_, n_);
  xdot_ = Eigen::VectorXd::Zero(m_);
  xdot_reduced_ = Eigen::VectorXd::Zero(m_);
  residual_ = Eigen::VectorXd::Zero(m_);
  xi_ = Eigen::VectorXd::Zero(n_);
  xi_masked_ = Eigen::VectorXd::Zero(n_);
  xi_gain_ = Eigen::VectorXd::Ones(n_);
  qdot_ = Eigen::VectorXd::Zero(n_);
  qdot_locked_ = Eigen::VectorXd::Zero(n_);
  vel_lo_ = Eigen::VectorXd::Zero(n_);
  vel_hi_ = Eigen::VectorXd::Zero(n_);
  locked_.assign(static_cast<std::size_t>(n_), false);
  released_.assign(static_cast<std::size_t>(n_), false);
  q_pred_ = Eigen::VectorXd::Zero(n_);
  out_.q_cmd = joint_center_;
  out_.qdot_cmd = Eigen::VectorXd::Zero(n_);
  out_.effectors.assign(effectors_.size(), EffectorOutput());
}

MotionControlInput MotionController::makeInput() const
{
  MotionControlInput input;
  input.q = joint_center_;
  input.joint_center = joint_center_;
  input.effectors.assign(effectors_.size(), EffectorInput());
  input.dt = 1.0 / config_.control_rate;
  return input;
}

int MotionController::effectorIndex(const std::string& name) const
{
  for (std::size_t i = 0; i < effectors_.size(); ++i)
    if (effectors_[i].name == name)
      return static_cast<int>(i);
  return -1;
}

bool MotionController::isWalkingDof(int dof) const { return walking_dof_[static_cast<std::size_t>(dof)]; }

void MotionController::reset()
{
  for (EffectorState& s : state_)
    s = EffectorState();
  have_command_ = false;
  continue_from_command_ = false;
  stopped_ = false;
  walking_ = false;
  out_.status = MotionControlStatus::NoState;
  out_.walking = false;
  out_.walk_velocity.setZero();
  out_.qdot_cmd.setZero();
}

void MotionController::restartMotion()
{
  // Trajectories restart from wherever the effectors are when motion resumes; walking restarts
  // from scratch. Targets stay.
  for (EffectorState& s : state_)
  {
    s.trajectory_valid = false;
    s.resetWalkTriggers();
  }
  walking_ = false;
}

const MotionControlOutput& MotionController::hold()
{
  restartMotion();
  continue_from_command_ = false;
  out_.walking = false;
  out_.walk_velocity.setZero();
  out_.qdot_cmd.setZero();
  out_.limit_passes = 0;
  out_.velocity_scale = 1.0;
  out_.status = have_command_ ? MotionControlStatus::Holding : MotionControlStatus::NoState;
  return out_;
}

void MotionController::acceptInputs(const MotionControlInput& input, bool positions_known)
{
  if (input.effectors.size() != state_.size())
  {
    out_.refused |= kRefusedEffectors;
  }
  else
  {
    for (std::size_t e = 0; e < state_.size(); ++e)
    {
      const EffectorInput& in = input.effectors[e];
      EffectorState& s = state_[e];
      if (!in.has_target)
      {
        s.has_target = false;
        s.trajectory_valid = false;
        s.resetWalkTriggers();
      }
      else if (!allFinite(in.target))
      {
        out_.refused |= kRefusedTarget;
        if (out_.refused_effector < 0)
          out_.refused_effector = static_cast<int>(e);
      }
      else if (s.has_target && in.target == s.target)
      {
        // unchanged (already checked)
      }
      else if (!positions_known)
      {
        // a new target waits for a valid measurement (its distance cannot be checked yet)
      }
      else if ((in.target - kin_.link_poses[static_cast<std::size_t>(effectors_[e].link_index)].translation())
                   .norm() > max_target_distance_)
      {
        out_.refused |= kRefusedTargetDistance;
        if (out_.refused_effector < 0)
          out_.refused_effector = static_cast<int>(e);
      }
      else
      {
        s.has_target = true;
        s.target = in.target;
        s.resetWalkTriggers();  // a new target: its own stall history
      }
      if (isValidInterval(in.interval))
        s.interval = in.interval;
      else
      {
        out_.refused |= kRefusedInterval;
        if (out_.refused_effector < 0)
          out_.refused_effector = static_cast<int>(e);
      }
    }
  }
  if (input.joint_center.size() == n_ && input.joint_center.allFinite())
    joint_center_ = input.joint_center.cwiseMax(lower_).cwiseMin(upper_);
  else
    out_.refused |= kRefusedJointCenter;
}

const MotionControlOutput& MotionController::step(const MotionControlInput& input)
{
  out_.refused = 0;
  out_.refused_effector = -1;
  const bool q_ok = input.q.size() == n_ && input.q.allFinite();
  const bool dt_ok = std::isfinite(input.dt) && input.dt > 0.0;
  if (q_ok)
  {
    q_ref_ = input.q.cwiseMax(lower_).cwiseMin(upper_);
    // From the last command, within command_lead steps of the measurement (header, step 1).
    if (continue_from_command_ && dt_ok)
    {
      for (int i = 0; i < n_; ++i)
      {
        const double lead = config_.command_lead * velocity_limit_[i] * input.dt;
        const double ahead = jointDifference(out_.q_cmd[i], q_ref_[i], continuous_[static_cast<std::size_t>(i)]);
        q_ref_[i] = std::min(std::max(q_ref_[i] + std::min(std::max(ahead, -lead), lead), lower_[i]), upper_[i]);
      }
    }
    model_->forwardKinematics(q_ref_, kin_);
  }
  continue_from_command_ = false;  // set again by a step that commands motion
  acceptInputs(input, q_ok);

  if (!q_ok)
    out_.refused |= kRefusedJointState;
  if (!dt_ok)
    out_.refused |= kRefusedDt;
  if (!q_ok || !dt_ok)
  {
    const unsigned refused = out_.refused;
    const int refused_effector = out_.refused_effector;
    hold();
    out_.refused = refused;
    out_.refused_effector = refused_effector;
    return out_;
  }

  for (std::size_t e = 0; e < state_.size(); ++e)
  {
    EffectorOutput& o = out_.effectors[e];
    const EffectorState& s = state_[e];
    o.position = kin_.link_poses[static_cast<std::size_t>(effectors_[e].link_index)].translation();
    o.has_target = s.has_target;
    o.target = s.target;
    o.commanded_target = s.has_target ? commandedTarget(s.target, s.interval) : o.position;
    o.error = s.has_target ? Eigen::Vector3d(s.target - o.position) : Eigen::Vector3d::Zero();
  }

  out_.limit_passes = 0;
  out_.velocity_scale = 1.0;
  if (input.emergency_stop)
  {
    // Every DOF holds at the measured posture of the cycle the stop began in (inside the
    // limits): a posture the robot is in, not the reference, which may lead it by up to
    // command_lead steps.
    if (!stopped_)
      hold_q_ = input.q.cwiseMax(lower_).cwiseMin(upper_);
    stopped_ = true;
    restartMotion();
    for (std::size_t e = 0; e < state_.size(); ++e)
    {
      out_.effectors[e].trajectory = out_.effectors[e].position;
      out_.effectors[e].walk_deviation = 0.0;
      out_.effectors[e].walk_demand = false;
    }
    out_.q_cmd = hold_q_;
    out_.qdot_cmd.setZero();
    out_.walking = false;
    out_.walk_velocity.setZero();
    out_.status = MotionControlStatus::EmergencyStop;
    have_command_ = true;
    return out_;
  }
  stopped_ = false;

  solve(input.dt);
  have_command_ = true;
  continue_from_command_ = true;
  out_.status = MotionControlStatus::Ok;
  return out_;
}

void MotionController::solve(double dt)
{
  const WalkingConfig& w = config_.walking;
  const double tau = config_.trajectory_time_constant;
  const double vmax = config_.max_effector_speed;

  // --- Trajectories and task velocities (Section IV); walk deviations. -----------------------
  bool any_target = false;
  bool any_demand = false;
  xdot_.setZero();
  J_full_.setZero();
  for (std::size_t e = 0; e < state_.size(); ++e)
  {
    EffectorState& s = state_[e];
    EffectorOutput& o = out_.effectors[e];
    const int row = 3 * static_cast<int>(e);
    if (!s.has_target)
    {
      o.trajectory = o.position;
      o.walk_deviation = 0.0;
      o.walk_demand = false;
      continue;
    }
    any_target = true;
    if (!s.trajectory_valid)
    {
      s.trajectory = o.position;
      s.reference = o.position;
      s.trajectory_valid = true;
      s.resetWalkTriggers();
    }
    const Eigen::Vector3d step = lowPassStep(s.trajectory, o.commanded_target, dt, tau, vmax * dt);
    // The walking reference follows the commanded target (target + the task interval's
    // displacement, Section III.C), not the user's target: a hand the avoidance holds back is
    // not out of reach, and walking must not undo the avoidance (it would move the body under
    // the hand). Outside the yellow zone the two are the same.
    lowPassStep(s.reference, o.commanded_target, dt, tau, vmax * dt);
    Eigen::Vector3d xdot = step / dt + config_.tracking_gain * (s.trajectory - o.position);
    const double speed = xdot.norm();
    if (speed > vmax)
      xdot *= vmax / speed;
    xdot_.segment<3>(row) = xdot;
    o.trajectory = s.trajectory;

    // Walking moves the robot over the ground: only the horizontal part of the deviation is
    // something walking can remove (a target too high stays out of reach wherever it stands).
    o.walk_deviation = (s.reference - o.position).head<2>().norm();
    if (w.enabled && o.walk_deviation > w.threshold)
      s.deviation_time += dt;
    else
      s.deviation_time = 0.0;
    // The stall trigger (header comment): the hand has stopped short of its commanded target
    // by more than stall_threshold, and the avoidance does not hold it there.
    // Only where walking removes most of what is left: the horizontal part at least as large as
    // the vertical one (a target far above the hand stays out of reach wherever the robot stands).
    const Eigen::Vector3d short_of = o.commanded_target - o.position;
    const double stall_distance = short_of.head<2>().norm();
    const bool held_by_avoidance = (o.commanded_target - s.target).norm() > w.stall_threshold;
    const bool walking_helps = stall_distance >= std::abs(short_of.z());
    if (!w.enabled || held_by_avoidance || !walking_helps || stall_distance <= w.stall_threshold)
    {
      s.stall_best = stall_distance;
      s.stall_time = 0.0;
      s.stalled = false;
    }
    else if (stall_distance < s.stall_best - w.stall_progress)
    {
      s.stall_best = stall_distance;
      s.stall_time = 0.0;
    }
    else
    {
      s.stall_time += dt;
      s.stalled = s.stalled || s.stall_time >= w.stall_time;
    }
    o.walk_demand = w.enabled && ((s.deviation_time >= w.delay && o.walk_deviation > w.threshold) || s.stalled);
    any_demand = any_demand || o.walk_demand;

    model_->pointJacobian(kin_, effectors_[e].link_index, o.position, J_full_.block(row, 0, 3, n_));
  }
  if (!w.enabled || !any_target)
    walking_ = false;
  else if (any_demand)
    walking_ = true;

  // --- Nullspace criterion (eqs. 3, 4) and, while walking, the walking bias. -----------------
  // The joint limit term's share: it hands over to the collision avoidance as a task interval's
  // displacement (eq. 10) grows (why: header comment, step 3).
  double limit_term_share = 1.0;
  for (std::size_t e = 0; e < state_.size(); ++e)
    if (state_[e].has_target)
      limit_term_share = std::min(limit_term_share, std::max(0.0, 1.0 - state_[e].interval.displacement.norm() /
                                                                          config_.joint_limit_fade));
  for (int i = 0; i < n_; ++i)
  {
    if (isWalkingDof(i))
      xi_[i] = 0.0;
    else
    {
      xi_[i] = -config_.nullspace_gain * config_.joint_center_weights[i] *
               jointDifference(q_ref_[i], joint_center_[i], continuous_[static_cast<std::size_t>(i)]);
      // The joint limit avoidance term of H (header comment, step 3); a continuous joint has
      // no limit to avoid.
      if (!continuous_[static_cast<std::size_t>(i)] && config_.joint_limit_border > 0.0 && limit_term_share > 0.0)
        xi_[i] -= limit_term_share * config_.nullspace_gain *
                  jointLimitAvoidanceGradient(q_ref_[i], joint_center_[i], lower_[i], upper_[i],
                                              config_.joint_limit_border, config_.joint_limit_weight);
    }
  }
  if (walking_ && w.gain > 0.0)
  {
    // Mean horizontal deviation of the effectors above the threshold, as x/y DOF velocities
    // through the horizontal rows of their columns (identity for a base translating along the
    // root frame's x and y).
    Eigen::Vector2d deviation = Eigen::Vector2d::Zero();
    Eigen::Matrix2d base = Eigen::Matrix2d::Zero();
    int count = 0;
    for (std::size_t e = 0; e < state_.size(); ++e)
    {
      const EffectorOutput& o = out_.effectors[e];
      if (!state_[e].has_target || !(o.walk_deviation > w.threshold || state_[e].stalled))
        continue;
      const int row = 3 * static_cast<int>(e);
      deviation += (state_[e].reference - o.position).head<2>();
      base.col(0) += J_full_.block<2, 1>(row, w.x_dof);
      base.col(1) += J_full_.block<2, 1>(row, w.y_dof);
      ++count;
    }
    if (count > 0 && std::abs(base.determinant()) > 1e-6 * count * count)
    {
      const Eigen::Vector2d v = base.inverse() * (deviation * w.gain);
      xi_[w.x_dof] = v[0];
      xi_[w.y_dof] = v[1];
    }
  }

  // --- Admissible velocity interval per DOF (position and velocity limits). -------------------
  for (int i = 0; i < n_; ++i)
  {
    const bool excluded = isWalkingDof(i) && !walking_;
    if (excluded)
    {
      vel_lo_[i] = 0.0;
      vel_hi_[i] = 0.0;
      continue;
    }
    // A DOF approaches a position limit at most at joint_limit_gain times its distance to it:
    // it slows down smoothly instead of snapping onto the limit within one cycle. q_ref is
    // inside the limits, so 0 is always admissible.
    const double approach = std::min(config_.joint_limit_gain, 1.0 / dt);
    vel_lo_[i] = std::min(0.0, std::max(-velocity_limit_[i], approach * (lower_[i] - q_ref_[i])));
    vel_hi_[i] = std::max(0.0, std::min(velocity_limit_[i], approach * (upper_[i] - q_ref_[i])));
  }

  // --- Solve, scale for the velocity limits, lock DOFs at position bounds, solve again. --------
  for (int i = 0; i < n_; ++i)
  {
    const bool excluded = isWalkingDof(i) && !walking_;
    locked_[static_cast<std::size_t>(i)] = excluded;
    qdot_locked_[i] = 0.0;
  }
  std::fill(released_.begin(), released_.end(), false);
  double scale = 1.0;
  int passes = 0;
  // A pass locks at least one more DOF or releases one that was never released before; a DOF is
  // locked at most twice (before and after its release), so 3 n + 1 passes always end.
  while (passes <= 3 * n_)
  {
    ++passes;
    J_masked_ = J_full_;
    for (int i = 0; i < n_; ++i)
    {
      const bool lock = locked_[static_cast<std::size_t>(i)];
      if (lock)
        J_masked_.col(i).setZero();
      xi_masked_[i] = lock ? 0.0 : xi_[i];
    }
    solver_.compute(J_masked_, inverse_weights_, config_.damping);
    slowNullspaceNearSingularities();
    xdot_reduced_ = xdot_;
    xdot_reduced_.noalias() -= J_full_ * qdot_locked_;
    qdot_.noalias() = solver_.pinv() * xdot_reduced_;
    qdot_.noalias() += solver_.nullspace() * xi_masked_;
    qdot_ += qdot_locked_;

    // Uniform scaling keeps the direction of motion when a velocity limit binds.
    scale = 1.0;
    for (int i = 0; i < n_; ++i)
    {
      const double limit = velocity_limit_[i];
      if (std::abs(qdot_[i]) > limit)
        scale = std::min(scale, limit / std::abs(qdot_[i]));
    }
    if (scale < 1.0)
      qdot_ *= scale;

    bool violated = false;
    for (int i = 0; i < n_; ++i)
    {
      if (locked_[static_cast<std::size_t>(i)])
        continue;
      if (qdot_[i] > vel_hi_[i] || qdot_[i] < vel_lo_[i])
      {
        locked_[static_cast<std::size_t>(i)] = true;
        qdot_locked_[i] = qdot_[i] > vel_hi_[i] ? vel_hi_[i] : vel_lo_[i];
        violated = true;
      }
    }
    if (violated)
      continue;
    // Feasible. Release a DOF that was locked wrongly: locking every violator of a pass at once
    // also locks DOFs that would have fitted once the others were fixed. The task is the damped
    // least squares f = |J qdot - xdot|^2 + damping^2 qdot^T W qdot (the J# above), so a DOF
    // held at its upper bound belongs there only if df/dqdot_i <= 0 (at its lower bound >= 0);
    // else moving it back inside lowers f, and it is released (the one with the largest
    // gradient, once per cycle) and the rest solved again. Without this the locked set depended
    // on how many DOFs happened to violate together: an arm stretched toward a target out of
    // reach, shoulder and elbow both at a limit, switched every few cycles between two locked
    // sets and never settled (random target 4 of the experiment: +-0.004 rad for 30 s).
    residual_.noalias() = J_full_ * qdot_;
    residual_ -= xdot_;
    const double damping2 = config_.damping * config_.damping;
    int release = -1;
    double release_gradient = 0.0;
    for (int i = 0; i < n_; ++i)
    {
      const auto k = static_cast<std::size_t>(i);
      if (!locked_[k] || released_[k] || (isWalkingDof(i) && !walking_))
        continue;
      const double gradient = J_full_.col(i).dot(residual_) + damping2 * config_.ik_weights[i] * qdot_[i];
      const bool at_upper = qdot_locked_[i] >= vel_hi_[i];
      const double wrong = at_upper ? gradient : -gradient;  // > 0: inside would be better
      if (wrong > release_gradient)
      {
        release = i;
        release_gradient = wrong;
      }
    }
    if (release < 0)
      break;
    locked_[static_cast<std::size_t>(release)] = false;
    released_[static_cast<std::size_t>(release)] = true;
    qdot_locked_[release] = 0.0;
  }
  out_.limit_passes = passes;
  out_.velocity_scale = scale;

  // --- Second-order correction of the finite step (see header, step 5). -----------------------
  if (any_target)
  {
    q_pred_ = q_ref_ + qdot_ * dt;
    model_->forwardKinematics(q_pred_, kin_pred_);
    residual_.noalias() = J_full_ * qdot_;
    residual_ *= dt;
    for (std::size_t e = 0; e < state_.size(); ++e)
    {
      const int row = 3 * static_cast<int>(e);
      if (!state_[e].has_target)
      {
        residual_.segment<3>(row).setZero();
        continue;
      }
      const Eigen::Vector3d predicted =
          kin_pred_.link_poses[static_cast<std::size_t>(effectors_[e].link_index)].translation();
      residual_.segment<3>(row) += out_.effectors[e].position - predicted;
    }
    residual_ /= dt;
    qdot_.noalias() += solver_.pinv() * residual_;
  }

  // --- Final guarantee and the command. ---------------------------------------------------------
  for (int i = 0; i < n_; ++i)
  {
    double v = std::min(std::max(qdot_[i], vel_lo_[i]), vel_hi_[i]);
    if (!std::isfinite(v))
      v = 0.0;  // cannot happen with finite inputs; never let a NaN through
    double q = std::min(std::max(q_ref_[i] + v * dt, lower_[i]), upper_[i]);
    out_.q_cmd[i] = q;
    out_.qdot_cmd[i] = v;
  }

  out_.walk_velocity = Eigen::Vector3d(out_.qdot_cmd[w.x_dof], out_.qdot_cmd[w.y_dof], out_.qdot_cmd[w.yaw_dof]);
  out_.walking = walking_;
  if (walking_)
  {
    // Walking ends when every deviation is below the threshold and the base has settled.
    bool below = true;
    for (std::size_t e = 0; e < state_.size(); ++e)
      if (state_[e].has_target && (out_.effectors[e].walk_deviation > w.threshold || state_[e].stalled))
        below = false;
    if (below && out_.walk_velocity.head<2>().norm() < w.stop_speed &&
        std::abs(out_.walk_velocity[2]) < w.stop_yaw_rate)
    {
      walking_ = false;
      for (EffectorState& s : state_)
        s.resetWalkTriggers();
    }
  }
}

}  // namespace self_collision_avoidance
