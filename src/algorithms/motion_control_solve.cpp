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
// A walk's base gets at most this many stall times to arrive (at the anchor, or where the hand
// stops closing in) before the walk is judged: walking and a release never go on unbounded.
constexpr double kArrivalStallTimes = 30.0;

// Scales `v` down to length max_length if it is longer; returns whether it did.
bool limitLength(Eigen::Vector3d& v, double max_length)
{
  const double length = v.norm();
  if (length > max_length)
  {
    v *= max_length / length;
    return true;
  }
  return false;
}

// Moves `point` toward `goal` by the first-order low pass of time constant tau over dt, at
// most max_step; returns the step taken.
Eigen::Vector3d lowPassStep(Eigen::Vector3d& point, const Eigen::Vector3d& goal, double dt, double tau,
                            double max_step)
{
  Eigen::Vector3d step = (goal - point) * (1.0 - std::exp(-dt / tau));
  limitLength(step, max_step);
  point += step;
  return step;
}

// Moves `point` onto the ball of radius max_lead around `anchor` when it lies outside it.
void limitLead(Eigen::Vector3d& point, const Eigen::Vector3d& anchor, double max_lead)
{
  Eigen::Vector3d lead = point - anchor;
  if (limitLength(lead, max_lead))
    point = anchor + lead;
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

bool MotionController::baseOnItsWay() const
{
  return walking_ && out_.walk_velocity.head<2>().norm() >= config_.walking.stop_speed;
}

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
    if (s.repositioning)
    {
      // Released (header comment, Walking): no task; the arm relaxes toward its joint center
      // while the base walks to the anchor, then the reach starts again from there.
      o.trajectory = o.position;
      o.walk_deviation = (s.target - o.position).norm();
      o.walk_demand = true;
      any_demand = true;
      s.stall_time += dt;
      const bool arrived = walking_ && !baseOnItsWay();
      if ((s.stall_time >= w.stall_time && arrived) || s.stall_time >= kArrivalStallTimes * w.stall_time)
        s.trajectory_valid = false;  // arrived: reach again (resetWalkTriggers below ends the release)
      else
        continue;
    }
    if (!s.trajectory_valid)
    {
      s.trajectory = o.position;
      s.trajectory_valid = true;
      s.resetWalkTriggers();
    }
    const Eigen::Vector3d step = lowPassStep(s.trajectory, o.commanded_target, dt, tau, vmax * dt);
    // Section IV filters the difference between the target and the actual position. Kept
    // within the lead at which the feedback alone asks for the full speed, the trajectory does
    // not run on ahead of a hand held back (a joint limit, the avoidance) and then pull the hand
    // on after the commanded target has turned back (docs/method.md, departure 13). The
    // feedforward stays the low pass's own step: the bound moves the point, not the target.
    limitLead(s.trajectory, o.position, vmax / config_.tracking_gain);
    Eigen::Vector3d xdot = step / dt + config_.tracking_gain * (s.trajectory - o.position);
    limitLength(xdot, vmax);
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

// The walk trigger of one effector with a target (header comment, Walking): Section IV's "the
// target cannot be reached and the position error exceeds a threshold", measured as a hand that
// has stopped short of the user's target, held back by the avoidance (Fig. 7) or at the end of
// its reach. Returns its walk demand.
bool MotionController::updateWalkTriggers(EffectorState& s, EffectorOutput& o, double dt) const
{
  const WalkingConfig& w = config_.walking;
  // The position error of Section IV. Walking moves the robot over the ground; whether that
  // removes the error is what the walk's progress tells (a walk that does not help ends).
  o.walk_deviation = (s.target - o.position).norm();
  // Progress: stall_progress, or a quarter of what is left for a hand close to its target (an
  // exponential approach, of the arm or of the walk, removes more than that per stall_time).
  const double progress = std::min(w.stall_progress, 0.25 * s.stall_best);
  if (!w.enabled || o.walk_deviation <= w.threshold)
  {
    s.stall_best = o.walk_deviation;
    s.stall_time = 0.0;
    s.stalled = false;
  }
  else if (o.walk_deviation < s.stall_best - progress)
  {
    // Still closing in (a crossing of the yellow zone, Fig. 6; a loop that lags; a walk that
    // helps): no new walk, and a walk goes on.
    s.stall_best = o.walk_deviation;
    s.stall_time = 0.0;
    s.arrival_time = 0.0;
  }
  else if (s.stalled && baseOnItsWay() && s.arrival_time < kArrivalStallTimes * w.stall_time)
  {
    // The base is still on its way: the walk's progress is judged once it has arrived.
    s.stall_time = 0.0;
    s.arrival_time += dt;
  }
  else if ((s.stall_time += dt) >= w.stall_time)
  {
    if (!s.stalled && !s.walk_failed)
    {
      s.stalled = true;  // walks; the clock now times the walk's progress
      s.stall_time = 0.0;
    }
    else if (s.stalled)
    {
      // The base has arrived and the hand has come no closer for stall_time: walking cannot
      // help (the hand is held at a fixed offset, or the rest of the error is vertical). This
      // target walks no more.
      s.stalled = false;
      s.stall_time = 0.0;
      if (s.repositioned || !w.re_reach)
        s.walk_failed = true;
      else
      {
        // Once per target: walking from where the arm is held has not helped (a local
        // optimum: e.g. reaching behind the body by twisting it). Release the hand, let the
        // base walk to where the target lies above or below the arm's rest position, and
        // reach again from there.
        s.repositioning = true;
        s.repositioned = true;
        return true;
      }
    }
  }
  return s.stalled;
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
  // Mean horizontal offset of the stalled (or released) effectors' targets from their anchors,
  // as x/y DOF velocities through the horizontal rows of the walking DOFs' columns at the
  // anchor (identity for a base translating along the root frame's x and y).
  Eigen::Vector2d deviation = Eigen::Vector2d::Zero();
  Eigen::Matrix2d base = Eigen::Matrix2d::Zero();
  int count = 0;
  for (std::size_t e = 0; e < state_.size(); ++e)
  {
    if (!state_[e].has_target || !state_[e].walks())
      continue;
    // Toward the base position from which the effector's rest position lies below or above the
    // target: the arm ends near its joint center, reaching from where it reaches best (a target
    // behind the body or low beside it is reached from in front of the body, not by twisting).
    const Eigen::Vector3d anchor =
        kin_.link_poses[static_cast<std::size_t>(walking_base_)] * rest_in_base_[e];
    deviation += (state_[e].target - anchor).head<2>();
    model_->pointJacobian(kin_, walking_base_, anchor, J_anchor_);
    base.col(0) += J_anchor_.block<2, 1>(0, w.x_dof);
    base.col(1) += J_anchor_.block<2, 1>(0, w.y_dof);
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
  // No effector walks any more (each within the threshold, or its walk has ended): the base
  // decelerates to a stand within stall_time from its top speed instead of tracking the task
  // on. A hand the avoidance holds in the yellow zone of a body part that walks with it (a leg
  // the controller does not command) keeps a task velocity, since eq. 10's displacement moves
  // with the body, which walking never removes: the base would run away.
  const bool stopping = walking_ && !anyEffectorWalks();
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
    double limit = velocity_limit_[i];
    if (stopping && isWalkingDof(i))
    {
      const double top = i == config_.walking.yaw_dof ? config_.walking.max_yaw_rate : config_.walking.max_speed;
      limit = std::min(limit, std::max(0.0, std::abs(out_.qdot_cmd[i]) - top / config_.walking.stall_time * dt));
    }
    vel_lo_[i] = std::min(0.0, std::max(-limit, approach * (lower_[i] - q_ref_[i])));
    vel_hi_[i] = std::max(0.0, std::min(limit, approach * (upper_[i] - q_ref_[i])));
  }
}

bool MotionController::anyEffectorWalks() const
{
  for (const EffectorState& s : state_)
    if (s.has_target && s.walks())
      return true;
  return false;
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
    if (!state_[e].has_target || state_[e].repositioning)  // (released: its rows are zero)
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

// Walking ends when no effector is stalled (each within the threshold) and the base has settled.
void MotionController::stopWalkingWhenSettled()
{
  if (!walking_)
    return;
  const WalkingConfig& w = config_.walking;
  if (!anyEffectorWalks() && out_.walk_velocity.head<2>().norm() < w.stop_speed &&
      std::abs(out_.walk_velocity[2]) < w.stop_yaw_rate)
    walking_ = false;  // (a failed walk stays failed: the target walks no more)
}

}  // namespace self_collision_avoidance
