/// @file
/// Statistics of the performance probe (scripts/bench, LatencyProbeNodelet): latency
/// percentiles, missed control periods in a periodic stream, and CPU load from process times.
/// ROS-free; times in seconds.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace self_collision_avoidance
{
/// Percentiles, mean and maximum of a set of latencies (s).
struct LatencySummary
{
  std::size_t count = 0;
  /// Nearest-rank percentiles and the maximum, in the unit of the samples; NaN without samples.
  double p50 = std::numeric_limits<double>::quiet_NaN();
  double p99 = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

/// The nearest-rank percentile p (0 < p <= 100) of `sorted` (ascending, non-empty).
double nearestRankPercentile(const std::vector<double>& sorted, double p);

/// Sorts `samples` and summarizes them.
LatencySummary summarizeLatencies(std::vector<double> samples);

/// A stream of times that should advance by one period per element (the stamps or arrival times
/// of a periodic topic). A step of more than tolerance * period counts as missed periods:
/// round(step / period) - 1 of them, at least one. A step of zero counts as a repeat (the same
/// stamp twice: e.g. a command computed again from the joint state of the previous cycle).
/// A step of more than stall_tolerance * period is also a stall: stalls() counts them and
/// missedInStalls() the periods they missed, which tells a few long freezes of the process or
/// machine from many late cycles.
class PeriodMonitor
{
public:
  /// period > 0, tolerance > 1, stall_tolerance > tolerance (else std::invalid_argument).
  PeriodMonitor(double period, double tolerance,
                double stall_tolerance = std::numeric_limits<double>::infinity());

  void add(double time);

  long samples() const { return samples_; }
  long missed() const { return missed_; }
  long repeats() const { return repeats_; }
  long stalls() const { return stalls_; }
  long missedInStalls() const { return missed_in_stalls_; }
  double largestStep() const { return largest_step_; }
  /// The periods the stream should have had from its first to its last element.
  double expectedPeriods() const;
  /// missed() as a percentage of expectedPeriods() (0 with fewer than two samples).
  double missedPercent() const;

private:
  double period_;
  double tolerance_;
  double stall_tolerance_;
  long samples_ = 0;
  long missed_ = 0;
  long repeats_ = 0;
  long stalls_ = 0;
  long missed_in_stalls_ = 0;
  double first_ = 0.0;
  double last_ = 0.0;
  double largest_step_ = 0.0;
};

/// The machine's own floor for a periodic thread (what cyclictest measures): a loop that sleeps
/// to absolute deadlines of the monotonic clock, `period` s apart, for `duration` s, and does
/// nothing else. Its wake-up times go through a PeriodMonitor with the tolerances of the
/// pipeline's joint commands, so its missed deadlines are those the machine itself (scheduler,
/// timers, hypervisor) misses with no work to do: a pipeline on the same CPU and priority does
/// not do better. The caller sets the thread's CPU and scheduling (taskset, chrt).
struct TimerFloor
{
  PeriodMonitor wakeups;
  LatencySummary lateness;  ///< s from each deadline to the wake-up
};

/// period > 0, duration >= period; tolerances as for PeriodMonitor (else std::invalid_argument).
TimerFloor measureTimerFloor(double period, double duration, double tolerance, double stall_tolerance);

/// CPU load as a percentage of one core: `cpu_seconds` of process time (user + system) over
/// `wall_seconds` (> 0) of wall time.
double cpuPercent(double cpu_seconds, double wall_seconds);

}  // namespace self_collision_avoidance
