#include <self_collision_avoidance/hold_monitor.h>

#include <algorithm>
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
  }
  return "?";
}

HoldMonitor::HoldMonitor(double joint_state_timeout, double guard_timeout, bool require_guard)
  : joint_state_timeout_(joint_state_timeout), guard_timeout_(guard_timeout), require_guard_(require_guard)
{
}

void HoldMonitor::jointStateArrived(double time)
{
  have_joint_state_ = true;
  joint_state_time_ = time;
}

void HoldMonitor::guardOutputArrived(GuardOutput output, double stamp)
{
  const auto i = static_cast<std::size_t>(output);
  if (!have_output_[i] || stamp > output_stamp_[i])
    output_stamp_[i] = stamp;
  have_output_[i] = true;
}

void HoldMonitor::reset()
{
  have_joint_state_ = false;
  have_output_[0] = have_output_[1] = false;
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
  if (guard_age > guard_timeout_)
  {
    s.cause = HoldCause::Guard;
    s.age = guard_age;
    s.timeout = guard_timeout_;
  }
  return s;
}

const HoldState& HoldMonitor::update(double now)
{
  state_ = evaluate(now);
  return state_;
}

}  // namespace self_collision_avoidance
