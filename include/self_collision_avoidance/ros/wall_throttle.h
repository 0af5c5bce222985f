/// @file
/// Throttled logging on the wall clock. rosconsole's *_THROTTLE macros compare ros::Time::now(),
/// which is simulated time under /use_sim_time. In lockstep (lockstep.h) simulated time stands
/// still while the pipeline stalls, so a throttled message is not printed again, and one that
/// comes before simulated time reaches its period is never printed at all (the first is due at
/// 0 + period): a refusal that stalls a lockstep run at its first step would be silent.
/// SCA_WALL_THROTTLE prints the first message of a call site at once and then at most one per
/// `period` seconds of wall clock, whatever the ROS clock does; in real time it behaves as
/// rosconsole's. The macro needs <ros/time.h> (ros::WallTime) where it is used.
#pragma once

#include <atomic>
#include <cstdint>

namespace self_collision_avoidance
{
/// s, wall clock: a message that would repeat every cycle (a refused input, a warning) is logged at
/// most this often.
constexpr double kRepeatedLogPeriod = 1.0;

/// Whether the call site whose last message was at `last_ns` (0: none yet) may log at `now_ns`
/// (wall clock, ns); if so, the slot is taken (last_ns = now_ns). At most one of concurrent callers
/// gets it.
inline bool wallThrottleDue(std::atomic<std::int64_t>& last_ns, std::int64_t now_ns, double period)
{
  std::int64_t last = last_ns.load(std::memory_order_relaxed);
  if (last != 0 && static_cast<double>(now_ns - last) < period * 1e9)
    return false;
  return last_ns.compare_exchange_strong(last, now_ns, std::memory_order_relaxed);
}
}  // namespace self_collision_avoidance

/// log_macro: e.g. NODELET_ERROR or ROS_WARN; the rest as for it.
#define SCA_WALL_THROTTLE(log_macro, period, ...)                                                            \
  do                                                                                                         \
  {                                                                                                          \
    static std::atomic<std::int64_t> sca_wall_throttle_last_{ 0 };                                         \
    if (::self_collision_avoidance::wallThrottleDue(                                                         \
            sca_wall_throttle_last_, static_cast<std::int64_t>(::ros::WallTime::now().toNSec()), (period))) \
      log_macro(__VA_ARGS__);                                                                                \
  } while (false)
