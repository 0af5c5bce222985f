#include <self_collision_avoidance/lockstep.h>

#include <stdexcept>

namespace self_collision_avoidance
{
LockstepClock::LockstepClock(std::int64_t start_ns, std::int64_t period_ns) : now_(start_ns), period_(period_ns)
{
  if (start_ns <= 0)
    throw std::invalid_argument("LockstepClock: the start time must be > 0 ns");
  if (period_ns <= 0)
    throw std::invalid_argument("LockstepClock: the period must be > 0 ns");
}

bool LockstepClock::offer(std::int64_t stamp_ns)
{
  if (arrived_ || stamp_ns != now_)
    return false;
  arrived_ = true;
  return true;
}

void LockstepClock::advance()
{
  now_ += period_;
  ++steps_;
  arrived_ = false;
}

LockstepTrigger::Action LockstepTrigger::jointState(std::int64_t stamp_ns)
{
  if (stamp_ns == stepped_)
    return Action::Resend;
  if (stamp_ns > stepped_)
    joint_state_ = stamp_ns;
  return check();
}

LockstepTrigger::Action LockstepTrigger::jointCenter(std::int64_t stamp_ns)
{
  joint_center_ = stamp_ns;
  return check();
}

LockstepTrigger::Action LockstepTrigger::taskIntervals(std::int64_t stamp_ns)
{
  task_intervals_ = stamp_ns;
  return check();
}

LockstepTrigger::Action LockstepTrigger::check()
{
  if (joint_state_ > stepped_ && joint_center_ == joint_state_ && task_intervals_ == joint_state_)
  {
    stepped_ = joint_state_;
    return Action::Step;
  }
  return Action::Wait;
}

}  // namespace self_collision_avoidance
