#include <self_collision_avoidance/hold_monitor.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace self_collision_avoidance
{
const char* holdCauseName(HoldCause cause)
{
  switch (cause)
  {
    case HoldCause::None:
      return "none";
    case HoldCause::JointStates:
      return "joint states stale";
    case HoldCause::Guard:
      return "guard stale";
    case HoldCause::ClockSkew:
      return "clock skew";
  }
  return "?";
}

HoldMonitor::HoldMonitor(double joint_state_timeout, double guard_timeout, bool require_guard)
  : joint_state_timeout_(joint_state_timeout), guard_timeout_(guard_timeout), require_guard_(require_guard)
{
}

void HoldMonitor::jointStateArrived(double time, double stamp)
{
  have_joint_state_ = true;
  joint_state_time_ = time;
  joint_state_offset_ = stamp == 0.0 ? 0.0 : stamp - time;
}

bool HoldMonitor::guardOutputArrived(GuardOutput output, double stamp, double time)
{
  const auto i = static_cast<std::size_t>(output);
  if (stamp - time > guard_timeout_)
  {
    // From the future: no latency explains it, and accepted it would keep the guard "fresh"
    // until this clock caught up with it.
    have_future_[i] = true;
    future_time_[i] = time;
    future_skew_[i] = stamp - time;
    return false;
  }
  if (have_output_[i] && stamp < output_stamp_[i])
    return false;
  output_stamp_[i] = stamp;
  output_time_[i] = time;
  have_output_[i] = true;
  return true;
}

void HoldMonitor::reset()
{
  have_joint_state_ = false;
  have_output_[0] = have_output_[1] = false;
  have_future_[0] = have_future_[1] = false;
}

double HoldMonitor::guardAge(double now) const
{
  if (!have_output_[0] || !have_output_[1])
    return std::numeric_limits<double>::infinity();
  return now - std::min(output_stamp_[0], output_stamp_[1]);
}

HoldState HoldMonitor::evaluate(double now) const
{
  HoldState s;
  s.previous = state_.cause;
  const double joint_state_age =
      have_joint_state_ ? now - joint_state_time_ : std::numeric_limits<double>::infinity();
  if (joint_state_age > joint_state_timeout_)
  {
    s.cause = HoldCause::JointStates;
    s.age = joint_state_age;
    s.timeout = joint_state_timeout_;
    return s;
  }
  if (!require_guard_)
    return s;
  const double guard_age = guardAge(now);
  const double arrival_age = have_output_[0] && have_output_[1]
                                 ? now - std::min(output_time_[0], output_time_[1])
                                 : std::numeric_limits<double>::infinity();
  s.timeout = guard_timeout_;
  for (std::size_t i = 0; i < 2; ++i)
    if (have_future_[i] && now - future_time_[i] <= guard_timeout_ &&
        (!have_output_[i] || future_time_[i] >= output_time_[i]))
    {
      // The newest arrival of this output was stamped in the future.
      s.cause = HoldCause::ClockSkew;
      s.skew = future_skew_[i];
      s.age = -future_skew_[i];
      return s;
    }
  if (arrival_age > guard_timeout_)
  {
    // Nothing arrived for too long (or never): stale, whatever the stamps say.
    s.cause = HoldCause::Guard;
    s.age = std::isinf(guard_age) ? guard_age : std::max(arrival_age, guard_age);
  }
  else if (guard_age > guard_timeout_)
  {
    // Old stamps that arrive in time: the joint states' own offset tells a slow pipeline (the
    // guard is stale) from a clock that differs (the joint states arrive as old as the outputs).
    const bool skewed = std::abs(joint_state_offset_) > guard_timeout_;
    s.cause = skewed ? HoldCause::ClockSkew : HoldCause::Guard;
    s.skew = skewed ? joint_state_offset_ : 0.0;
    s.age = guard_age;
  }
  else
  {
    s.timeout = 0.0;
  }
  return s;
}

const HoldState& HoldMonitor::update(double now)
{
  state_ = evaluate(now);
  return state_;
}

}  // namespace self_collision_avoidance
