// Whole-body motion control: paper Section III.A (eqs. 1-4) and Section IV. The design is
// described at the top of include/self_collision_avoidance/motion_control.h. This file holds the
// controller's state and its cycle around the solve (step 1, holds, the emergency stop);
// motion_control_solve.cpp the solve (steps 2-6), motion_control_config.cpp the configuration,
// weighted_pseudo_inverse.cpp J# and N.
#include <self_collision_avoidance/motion_control.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace self_collision_avoidance
{
namespace
{
bool allFinite(const Eigen::Vector3d& v) { return v.allFinite(); }
}  // namespace

// The difference q - center, the short way round for continuous joints.
double MotionController::jointDifference(double q, double center, bool continuous)
{
  double d = q - center;
  if (continuous)
    d = std::remainder(d, 2.0 * M_PI);
  return d;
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
  const bool has_walking_dofs = w.x_dof >= 0 || w.y_dof >= 0 || w.yaw_dof >= 0;
  if (w.enabled || has_walking_dofs)
    for (int dof : {w.x_dof, w.y_dof, w.yaw_dof})
      if (dof < 0 || dof >= n_)
        throw std::invalid_argument("MotionController: walking DOFs not set");
  if (config_.commanded.empty())
    config_.commanded.assign(static_cast<std::size_t>(n_), true);
  if (static_cast<int>(config_.commanded.size()) != n_)
    throw std::invalid_argument("MotionController: commanded needs one entry per DOF");

  lower_ = model_->lowerLimits();
  upper_ = model_->upperLimits();
  velocity_limit_ = model_->velocityLimits();
  continuous_.assign(static_cast<std::size_t>(n_), false);
  walking_dof_.assign(static_cast<std::size_t>(n_), false);
  for (int i = 0; i < n_; ++i)
    continuous_[static_cast<std::size_t>(i)] = model_->dofs()[static_cast<std::size_t>(i)].type == JointType::Continuous;
  if (has_walking_dofs)
  {
    walking_dof_[static_cast<std::size_t>(w.x_dof)] = true;
    walking_dof_[static_cast<std::size_t>(w.y_dof)] = true;
    walking_dof_[static_cast<std::size_t>(w.yaw_dof)] = true;
    velocity_limit_[w.x_dof] = std::min(velocity_limit_[w.x_dof], w.max_speed);
    velocity_limit_[w.y_dof] = std::min(velocity_limit_[w.y_dof], w.max_speed);
    velocity_limit_[w.yaw_dof] = std::min(velocity_limit_[w.yaw_dof], w.max_yaw_rate);
  }
  inverse_weights_ = config_.ik_weights.cwiseInverse();
  for (const Effector& e : effectors_)
  {
    std::vector<bool> moves(static_cast<std::size_t>(n_), false);
    bool commanded = false;
    for (int i = 0; i < n_; ++i)
    {
      moves[static_cast<std::size_t>(i)] = model_->dofMovesLink(i, e.link_index);
      commanded = commanded || (moves[static_cast<std::size_t>(i)] && config_.commanded[static_cast<std::size_t>(i)]);
    }
    if (!commanded)
      throw std::invalid_argument("MotionController: no commanded DOF moves effector '" + e.name + "'");
    moves_effector_.push_back(moves);
  }

  state_.assign(effectors_.size(), EffectorState());
  joint_center_ = robot.rest_posture.cwiseMax(lower_).cwiseMin(upper_);
  if (has_walking_dofs)
  {
    // The link the walking joints carry: the child of the one of them that all three move.
    for (const Joint& j : model_->joints())
      if ((j.dof == w.x_dof || j.dof == w.y_dof || j.dof == w.yaw_dof) && model_->dofMovesLink(w.x_dof, j.child_link) &&
          model_->dofMovesLink(w.y_dof, j.child_link) && model_->dofMovesLink(w.yaw_dof, j.child_link))
        walking_base_ = j.child_link;
    if (walking_base_ < 0)
      throw std::invalid_argument("MotionController: the walking DOFs do not carry one base link");
    KinematicState rest = model_->makeState();
    model_->forwardKinematics(joint_center_, rest);
    const Eigen::Isometry3d base_inverse = rest.link_poses[static_cast<std::size_t>(walking_base_)].inverse();
    for (const Effector& e : effectors_)
      rest_in_base_.push_back(base_inverse * rest.link_poses[static_cast<std::size_t>(e.link_index)].translation());
  }
  hold_q_ = joint_center_;

  kin_ = model_->makeState();
  kin_pred_ = model_->makeState();
  q_ref_ = joint_center_;
  J_full_ = Eigen::MatrixXd::Zero(m_, n_);
  J_masked_ = Eigen::MatrixXd::Zero(m_, n_);
  J_anchor_ = Eigen::MatrixXd::Zero(3, n_);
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
        s.newTarget();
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
        s.newTarget();  // its own walk history
      }
      // A valid box, and a commanded target (target + displacement) no further from the effector
      // than a target may be: a displacement that would send the hand elsewhere is refused.
      const bool interval_near =
          !positions_known || !s.has_target ||
          (commandedTarget(s.target, in.interval) -
           kin_.link_poses[static_cast<std::size_t>(effectors_[e].link_index)].translation())
                  .norm() <= max_target_distance_;
      if (isValidInterval(in.interval) && interval_near)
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
        // A DOF that is only measured starts from its measurement.
        if (config_.commanded[static_cast<std::size_t>(i)])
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

}  // namespace self_collision_avoidance
