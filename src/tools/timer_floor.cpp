// The machine's floor for a periodic thread at the control rate (what cyclictest measures):
// sleeps to absolute deadlines of the monotonic clock one control period apart and counts the
// missed deadlines with the tolerances of the pipeline's probe (measureTimerFloor,
// latency_stats.h). scripts/bench runs it on the CPU and at the priority of its pinned runs, so
// the table shows how many of the pipeline's missed deadlines the machine misses with no work.
//
//   timer_floor --rate HZ --duration S --config BENCH_YAML
// BENCH_YAML: config/bench.yaml (deadline_tolerance, stall_tolerance). Prints YAML:
//   rate_hz, duration_s, cycles, deadline_missed, deadline_miss_pct, stalls,
//   deadline_missed_in_stalls, largest_gap_us, lateness_us {p50, p99, max}
// Set the CPU and scheduling from outside (taskset -c N chrt -f P timer_floor ...).
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/experiment/latency_stats.h>

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

namespace sca = self_collision_avoidance;

namespace
{
int usage(const char* error)
{
  std::fprintf(stderr, "timer_floor: %s\nusage: timer_floor --rate HZ --duration S --config BENCH_YAML\n", error);
  return 2;
}

}  // namespace

int main(int argc, char** argv)
{
  if (sca::printHelpIfAsked(argc, argv,
                             "usage: timer_floor --rate HZ --duration S --config BENCH_YAML\n"
                             "An empty loop that sleeps to absolute deadlines 1/HZ apart for S seconds and counts\n"
                             "the missed ones with the latency probe's tolerances (config/bench.yaml): the\n"
                             "machine's own floor, which no pipeline on it can beat (scripts/bench runs it).\n"))
    return 0;
  double rate = 0.0;
  double duration = 0.0;
  std::string config;
  try
  {
    try
    {
      for (int i = 1; i < argc; ++i)
      {
        const std::string option = argv[i];
        if (i + 1 >= argc)
          return usage((option + " needs a value").c_str());
        if (option == "--rate")
          rate = sca::parsePositiveArgument(option, argv[++i]);
        else if (option == "--duration")
          duration = sca::parsePositiveArgument(option, argv[++i]);
        else if (option == "--config")
          config = argv[++i];
        else
          return usage(("unknown option " + option).c_str());
      }
    }
    catch (const sca::ConfigError& e)  // a bad number: a usage error, as a missing one
    {
      return usage(e.what());
    }
    if (rate == 0.0 || duration == 0.0 || config.empty())
      return usage("--rate, --duration and --config are required");
    const YAML::Node bench = YAML::LoadFile(config);
    const double tolerance = sca::requireDouble(bench, "deadline_tolerance", config);
    const double stall_tolerance = sca::requireDouble(bench, "stall_tolerance", config);
    sca::checkPeriodTolerances(tolerance, config + ": deadline_tolerance", stall_tolerance,
                               config + ": stall_tolerance");
    const sca::TimerFloor floor = sca::measureTimerFloor(1.0 / rate, duration, tolerance, stall_tolerance);
    std::printf("rate_hz: %.1f\nduration_s: %.3f\ncycles: %ld\ndeadline_tolerance: %.3f\nstall_tolerance: %.3f\n", rate,
                duration, floor.wakeups.samples(), tolerance, stall_tolerance);
    std::printf("deadline_missed: %ld\ndeadline_miss_pct: %.4f\nstalls: %ld\ndeadline_missed_in_stalls: %ld\n",
                floor.wakeups.missed(), floor.wakeups.missedPercent(), floor.wakeups.stalls(),
                floor.wakeups.missedInStalls());
    std::printf("largest_gap_us: %.1f\nlateness_us: {p50: %.1f, p99: %.1f, max: %.1f}\n",
                1e6 * floor.wakeups.largestStep(), 1e6 * floor.lateness.p50, 1e6 * floor.lateness.p99,
                1e6 * floor.lateness.max);
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "timer_floor: %s\n", e.what());
    return 1;
  }
}
