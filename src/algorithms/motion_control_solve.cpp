// One solve of the whole-body motion control (MotionController::solve): steps 2-6 and the
// walking of the header include/self_collision_avoidance/motion_control.h, paper Section III.A
// (eqs. 1-4) and Section IV. No allocation: every step works in the controller's storage.
#include <self_collision_avoidance/motion_control.h>

#include <algorithm>
#include <cmath>

namespace self_collision_avoidance
{
namespace
{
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

bool MotionController::isWalkingDof(int dof) const { return walking_dof_[static_cast<std::size_t>(dof)]; }

bool MotionController::excludedFromIk(int dof) const
{
  return !config_.commanded[static_cast<std::size_t>(dof)] || (isWalkingDof(dof) && !walking_);
}

void MotionController::solve(double dt)
{
  const bool any_target = trackTrajectories(dt);  // x_task and J of eq. 1
  computeNullspaceMotion();                       // xi of eq. 3
  computeVelocityBounds(dt);
  solveWithinLimits();  // eq. 3 within the joint limits
  if (any_target)
    correctFiniteStep(dt);
  writeCommand(dt);
  stopWalkingWhenSettled();
}

// Step 2 (Section IV): per effector with a target, the trajectory point, the task velocity
// xdot_task of eq. 1 and the walk triggers; the rows of J (eq. 1) at the actual positions.
// Starts walking on a demand; returns whether any effector has a target.
bool MotionController::trackTrajectories(double dt)
{
  const WalkingConfig& w = config_.walking;
  const double tau = config_.trajectory_time_constant;
  const double vmax = config_.max_effector_speed;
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

    o.walk_demand = updateWalkTriggers(s, o, dt);
    any_demand = any_demand || o.walk_demand;

    model_->pointJacobian(kin_, effectors_[e].link_index, o.position, J_full_.block(row, 0, 3, n_));
  }
  if (!w.enabled || !any_target)
    walking_ = false;
  else if (any_demand)
    walking_ = true;
  return any_target;
}

// The walk deviation (Section IV: the position error that starts walking) and the stall trigger
// of one effector with a target; returns its walk demand.
bool MotionController::updateWalkTriggers(EffectorState& s, EffectorOutput& o, double dt) const
{
  const WalkingConfig& w = config_.walking;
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
  return w.enabled && ((s.deviation_time >= w.delay && o.walk_deviation > w.threshold) || s.stalled);
}

// The joint limit term's share: it hands over to the collision avoidance as a task interval's
// displacement (eq. 10) grows (why: header comment, step 3).
double MotionController::jointLimitTermShare() const
{
  double limit_term_share = 1.0;
  for (std::size_t e = 0; e < state_.size(); ++e)
    if (state_[e].has_target)
      limit_term_share = std::min(limit_term_share, std::max(0.0, 1.0 - state_[e].interval.displacement.norm() /
                                                                          config_.joint_limit_fade));
  return limit_term_share;
}

// xi of eq. 3, -nullspace_gain (dH/dq)^T: H the joint center cost of eq. 4 plus the joint limit
// avoidance term (header comment, step 3); while walking, the walking bias.
void MotionController::computeNullspaceMotion()
{
  const double limit_term_share = jointLimitTermShare();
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
  if (walking_ && config_.walking.gain > 0.0)
    addWalkingBias();
}

// The walking DOFs' share of xi (Section IV): the base moves toward the targets, so that the
// arms can relax toward their joint center while the base carries the effectors.
void MotionController::addWalkingBias()
{
  const WalkingConfig& w = config_.walking;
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

// Step 4: the admissible velocity interval of each DOF (position and velocity limits).
void MotionController::computeVelocityBounds(double dt)
{
  for (int i = 0; i < n_; ++i)
  {
    if (excludedFromIk(i))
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
}

// Step 4: eq. 3 solved, scaled for the velocity limits, DOFs locked at the bounds they leave
// and solved again, wrongly locked DOFs released, until feasible.
void MotionController::solveWithinLimits()
{
  for (int i = 0; i < n_; ++i)
  {
    locked_[static_cast<std::size_t>(i)] = excludedFromIk(i);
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
    solveFreeDofs();
    scale = scaleToVelocityLimits();
    if (lockViolators())
      continue;
    if (!releaseWronglyLocked())
      break;
  }
  out_.limit_passes = passes;
  out_.velocity_scale = scale;
}

// Eq. 3, qdot = J# xdot + N xi, over the DOFs that are not locked (their columns of J zero); the
// locked DOFs move at their bounds, and the task is what is left of xdot after them.
void MotionController::solveFreeDofs()
{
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

// Uniform scaling keeps the direction of motion when a velocity limit binds; returns the scale.
double MotionController::scaleToVelocityLimits()
{
  double scale = 1.0;
  for (int i = 0; i < n_; ++i)
  {
    const double limit = velocity_limit_[i];
    if (std::abs(qdot_[i]) > limit)
      scale = std::min(scale, limit / std::abs(qdot_[i]));
  }
  if (scale < 1.0)
    qdot_ *= scale;
  return scale;
}

// Locks every free DOF outside its admissible interval at the bound it left; returns whether
// any did.
bool MotionController::lockViolators()
{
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
  return violated;
}

// On a feasible solution: releases a DOF that was locked wrongly; returns whether one was.
// Locking every violator of a pass at once also locks DOFs that would have fitted once the others
// were fixed. The task is the damped least squares f = |J qdot - xdot|^2 + damping^2 qdot^T W qdot
// (the J# of eq. 1), so a DOF held at its upper bound belongs there only if df/dqdot_i <= 0 (at
// its lower bound >= 0); else moving it back inside lowers f, and it is released (the one with
// the largest gradient, once per cycle) and the rest solved again. Without this the locked set
// depended on how many DOFs happened to violate together: an arm stretched toward a target out of
// reach, shoulder and elbow both at a limit, switched every few cycles between two locked sets
// and never settled.
bool MotionController::releaseWronglyLocked()
{
  residual_.noalias() = J_full_ * qdot_;
  residual_ -= xdot_;
  const double damping2 = config_.damping * config_.damping;
  int release = -1;
  double release_gradient = 0.0;
  for (int i = 0; i < n_; ++i)
  {
    const auto k = static_cast<std::size_t>(i);
    if (!locked_[k] || released_[k] || excludedFromIk(i))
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
    return false;
  locked_[static_cast<std::size_t>(release)] = false;
  released_[static_cast<std::size_t>(release)] = true;
  qdot_locked_[release] = 0.0;
  return true;
}

// Step 5: eq. 3 is a velocity law; the effector positions the finite step reaches (forward
// kinematics at q_ref + qdot dt) less the linear prediction x + J qdot dt are removed with J#.
void MotionController::correctFiniteStep(double dt)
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

// Step 6: the final guarantee (the admissible interval, the position limits) and the command.
void MotionController::writeCommand(double dt)
{
  const WalkingConfig& w = config_.walking;
  for (int i = 0; i < n_; ++i)
  {
    double v = std::min(std::max(qdot_[i], vel_lo_[i]), vel_hi_[i]);
    if (!std::isfinite(v))
      v = 0.0;  // cannot happen with finite inputs; never let a NaN through
    double q = std::min(std::max(q_ref_[i] + v * dt, lower_[i]), upper_[i]);
    out_.q_cmd[i] = q;
    out_.qdot_cmd[i] = v;
  }

  out_.walk_velocity = w.x_dof < 0 ? Eigen::Vector3d::Zero()
                                   : Eigen::Vector3d(out_.qdot_cmd[w.x_dof], out_.qdot_cmd[w.y_dof],
                                                     out_.qdot_cmd[w.yaw_dof]);
  out_.walking = walking_;
}

// Walking ends when every deviation is below the threshold and the base has settled.
void MotionController::stopWalkingWhenSettled()
{
  if (!walking_)
    return;
  const WalkingConfig& w = config_.walking;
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

}  // namespace self_collision_avoidance
