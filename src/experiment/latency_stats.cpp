#include <self_collision_avoidance/experiment/latency_stats.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <utility>

namespace self_collision_avoidance
{
double nearestRankPercentile(const std::vector<double>& sorted, double p)
{
  if (sorted.empty() || !(p > 0.0 && p <= 100.0))
    throw std::invalid_argument("nearestRankPercentile: needs samples and 0 < p <= 100");
  const double rank = std::ceil(p / 100.0 * static_cast<double>(sorted.size()));
  const std::size_t index = static_cast<std::size_t>(std::max(rank, 1.0)) - 1;
  return sorted[std::min(index, sorted.size() - 1)];
}

LatencySummary summarizeLatencies(std::vector<double> samples)
{
  LatencySummary summary;
  summary.count = samples.size();
  if (samples.empty())
    return summary;
  std::sort(samples.begin(), samples.end());
  summary.p50 = nearestRankPercentile(samples, 50.0);
  summary.p99 = nearestRankPercentile(samples, 99.0);
  summary.max = samples.back();
  return summary;
}

PeriodMonitor::PeriodMonitor(double period, double tolerance, double stall_tolerance)
  : period_(period), tolerance_(tolerance), stall_tolerance_(stall_tolerance)
{
  if (!(period > 0.0) || !std::isfinite(period))
    throw std::invalid_argument("PeriodMonitor: period must be > 0");
  if (!(tolerance > 1.0) || !std::isfinite(tolerance))
    throw std::invalid_argument("PeriodMonitor: tolerance must be > 1");
  if (!(stall_tolerance > tolerance))
    throw std::invalid_argument("PeriodMonitor: stall_tolerance must be > tolerance");
}

void PeriodMonitor::add(double time)
{
  if (samples_ == 0)
    first_ = time;
  else
  {
    const double step = time - last_;
    largest_step_ = std::max(largest_step_, step);
    if (step == 0.0)
      ++repeats_;
    else if (step > tolerance_ * period_)
    {
      const long missed = std::max(1L, std::lround(step / period_) - 1);
      missed_ += missed;
      if (step > stall_tolerance_ * period_)
      {
        ++stalls_;
        missed_in_stalls_ += missed;
      }
    }
  }
  last_ = time;
  ++samples_;
}

double PeriodMonitor::expectedPeriods() const
{
  return samples_ < 2 ? 0.0 : (last_ - first_) / period_;
}

double PeriodMonitor::missedPercent() const
{
  const double expected = expectedPeriods();
  return expected > 0.0 ? 100.0 * static_cast<double>(missed_) / expected : 0.0;
}

TimerFloor measureTimerFloor(double period, double duration, double tolerance, double stall_tolerance)
{
  TimerFloor floor{ PeriodMonitor(period, tolerance, stall_tolerance), LatencySummary() };
  if (!(duration >= period) || !std::isfinite(duration))
    throw std::invalid_argument("measureTimerFloor: duration must be >= period");
  using Clock = std::chrono::steady_clock;
  const auto step = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
  const long cycles = std::lround(duration / period);
  std::vector<double> lateness;
  lateness.reserve(static_cast<std::size_t>(cycles));
  const Clock::time_point start = Clock::now();
  Clock::time_point deadline = start;
  for (long i = 0; i < cycles; ++i)
  {
    // Absolute deadlines (clock_nanosleep with TIMER_ABSTIME): a late wake-up does not shift
    // the ones after it, as in the simulator and the motion control's timers.
    deadline += step;
    std::this_thread::sleep_until(deadline);
    const Clock::time_point woken = Clock::now();
    lateness.push_back(std::chrono::duration<double>(woken - deadline).count());
    floor.wakeups.add(std::chrono::duration<double>(woken - start).count());
  }
  floor.lateness = summarizeLatencies(std::move(lateness));
  return floor;
}

double cpuPercent(double cpu_seconds, double wall_seconds)
{
  if (!(wall_seconds > 0.0))
    throw std::invalid_argument("cpuPercent: wall_seconds must be > 0");
  return 100.0 * cpu_seconds / wall_seconds;
}

}  // namespace self_collision_avoidance
