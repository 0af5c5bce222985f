/// @file
/// What starts the motion control's cycle in real time: each joint state, or the control timer.
/// ROS-free; the motion control nodelet feeds it the arrival times of the joint states (s).
///
/// Cycling on each joint state computes every command from the newest measurement as soon as it
/// arrives: no second wake-up, no command computed again from the previous state because the
/// timer fired just before the joint state. That is right only when the joint states come at the
/// control rate. A robot that publishes slower or unevenly is driven by the timer at the control
/// rate instead. `Auto` decides from the last `window` arrival intervals, with hysteresis so that
/// a few late messages do not toggle it:
///
///   to JointState  the mean interval is at most `rate_tolerance` longer and at most 2 % shorter
///                  than the control period, and at least `on_time_fraction` of the intervals
///                  are at most 1.5 periods;
///   to Timer       the mean interval is more than twice `rate_tolerance` longer or more than 5 %
///                  shorter than the period, or fewer than `on_time_fraction` - 0.05 of the
///                  intervals are on time.
///
/// Shorter intervals are held to a clock's drift: each cycle integrates one control period, so
/// cycling faster than the control rate would move the joints faster than their limits.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
enum class CycleSource
{
  Timer,
  JointState
};

const char* cycleSourceName(CycleSource source);

/// How the cycle source is chosen: the mode, and for `Auto` the control period and the window
/// and tolerances of the decision.
struct CycleSourceConfig
{
  enum class Mode
  {
    Auto,        ///< decided from the joint state rate (the default)
    JointState,  ///< always on each joint state
    Timer        ///< always on the timer
  };
  Mode mode = Mode::Auto;
  double control_period = 1e-3;   ///< s
  std::size_t window = 200;       ///< arrival intervals judged together
  double rate_tolerance = 0.1;    ///< relative deviation of the mean interval from the period
  double on_time_fraction = 0.95; ///< of the intervals at most 1.5 periods
};

/// Parses "auto", "joint_state" or "timer"; throws std::invalid_argument naming `name` otherwise.
CycleSourceConfig::Mode parseCycleSourceMode(const std::string& value, const std::string& name);

/// Decides from the arrival times of the joint states whether the motion control cycles on each
/// joint state or on its timer (the rules in the file comment).
class CycleSourceSelector
{
public:
  /// Throws std::invalid_argument for a non-finite or non-positive period, an empty window, or a
  /// tolerance or fraction outside (0, 1).
  explicit CycleSourceSelector(const CycleSourceConfig& config);

  /// A joint state arrived at `t` (s). Returns true when the source changed with it.
  bool jointStateArrived(double t);

  CycleSource source() const { return source_; }
  /// s, the mean arrival interval of the full window (0 before the window is full).
  double meanInterval() const { return full_ ? sum_ / static_cast<double>(intervals_.size()) : 0.0; }

private:
  CycleSourceConfig config_;
  CycleSource source_;
  std::vector<double> intervals_;  // ring buffer
  std::size_t next_ = 0;
  bool full_ = false;
  double last_ = 0.0;
  bool have_last_ = false;
  double sum_ = 0.0;
  std::size_t on_time_ = 0;
};
}  // namespace self_collision_avoidance
