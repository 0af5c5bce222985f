// What starts the motion control's cycle (see cycle_source.h).
#include <self_collision_avoidance/cycle_source.h>

#include <cmath>
#include <stdexcept>

namespace self_collision_avoidance
{
namespace
{
constexpr double kFasterEnter = 0.02;  // relative: joint states at most this much faster to cycle on them
constexpr double kFasterLeave = 0.05;  // relative: back to the timer when they come this much faster
}  // namespace

const char* cycleSourceName(CycleSource source)
{
  return source == CycleSource::JointState ? "each joint state" : "the control timer";
}

CycleSourceConfig::Mode parseCycleSourceMode(const std::string& value, const std::string& name)
{
  if (value == "auto")
    return CycleSourceConfig::Mode::Auto;
  if (value == "joint_state")
    return CycleSourceConfig::Mode::JointState;
  if (value == "timer")
    return CycleSourceConfig::Mode::Timer;
  throw std::invalid_argument(name + ": '" + value + "' is not one of auto, joint_state, timer");
}

CycleSourceSelector::CycleSourceSelector(const CycleSourceConfig& config) : config_(config)
{
  if (!std::isfinite(config.control_period) || config.control_period <= 0.0)
    throw std::invalid_argument("cycle source: control period must be finite and > 0");
  if (config.window == 0)
    throw std::invalid_argument("cycle source: window must be > 0");
  if (!(config.rate_tolerance > 0.0 && config.rate_tolerance < 1.0))
    throw std::invalid_argument("cycle source: rate_tolerance must be in (0, 1)");
  if (!(config.on_time_fraction > 0.05 && config.on_time_fraction < 1.0))
    throw std::invalid_argument("cycle source: on_time_fraction must be in (0.05, 1)");
  // Auto starts on the timer: nothing is known of the joint states yet.
  source_ = config.mode == CycleSourceConfig::Mode::JointState ? CycleSource::JointState : CycleSource::Timer;
  intervals_.assign(config.window, 0.0);
}

bool CycleSourceSelector::jointStateArrived(double t)
{
  if (!std::isfinite(t))
    return false;
  if (!have_last_ || t < last_)
  {
    // The first arrival, or time jumped back (a restarted simulated clock): no interval from it;
    // the window keeps the intervals before.
    have_last_ = true;
    last_ = t;
    return false;
  }
  const double dt = t - last_;
  last_ = t;
  const double late = 1.5 * config_.control_period;
  if (full_)
  {
    sum_ -= intervals_[next_];
    on_time_ -= intervals_[next_] <= late ? 1 : 0;
  }
  intervals_[next_] = dt;
  sum_ += dt;
  on_time_ += dt <= late ? 1 : 0;
  next_ = (next_ + 1) % intervals_.size();
  full_ = full_ || next_ == 0;
  if (!full_ || config_.mode != CycleSourceConfig::Mode::Auto)
    return false;
  // > 0: the joint states come slower than the control rate; < 0: faster.
  const double deviation = (meanInterval() - config_.control_period) / config_.control_period;
  const double on_time = static_cast<double>(on_time_) / static_cast<double>(intervals_.size());
  const CycleSource before = source_;
  // Every cycle integrates one control period (MotionControlInput::dt): cycling faster than the
  // control rate would move the joints faster than their velocity limits by that fraction, so
  // the band on that side is only as wide as a clock's drift (kFasterEnter, kFasterLeave).
  if (source_ == CycleSource::Timer && deviation >= -kFasterEnter && deviation <= config_.rate_tolerance &&
      on_time >= config_.on_time_fraction)
    source_ = CycleSource::JointState;
  else if (source_ == CycleSource::JointState &&
           (deviation < -kFasterLeave || deviation > 2.0 * config_.rate_tolerance ||
            on_time < config_.on_time_fraction - 0.05))
    source_ = CycleSource::Timer;
  return source_ != before;
}
}  // namespace self_collision_avoidance
