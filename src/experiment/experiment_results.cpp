#include <self_collision_avoidance/experiment/experiment_results.h>

#include <self_collision_avoidance/experiment/latency_stats.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>

namespace self_collision_avoidance
{
namespace
{
std::string formatMillimetres(double metres)
{
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f", 1000.0 * metres);
  return text;
}

// The row of one class: count, mean settle time, largest error, smallest distance.
void printClass(TargetOutcome o, const std::vector<const ExperimentResult*>& list)
{
  double settle = 0.0, error = 0.0, dmin = std::numeric_limits<double>::infinity();
  int settled = 0;
  for (const ExperimentResult* r : list)
  {
    if (std::isfinite(r->settle_time))
    {
      settle += r->settle_time;
      ++settled;
    }
    error = std::max(error, r->error);
    dmin = std::min(dmin, r->min_distance);
  }
  if (list.empty())
    std::printf("%-13s %6d %14s %14s %16s\n", targetOutcomeName(o), 0, "-", "-", "-");
  else
    std::printf("%-13s %6zu %14.2f %14.1f %16.1f\n", targetOutcomeName(o), list.size(),
                settled ? settle / settled : std::nan(""), 1000.0 * error, 1000.0 * dmin);
}
// The figures of the paper's claim (every reachable target reached) and of a smooth, settled
// motion.
void printReachAndSmoothness(const std::vector<ExperimentResult>& results)
{
  int reachable = 0, reached = 0, entries_max = 0;
  long entries = 0;
  std::vector<double> settle, speed;
  for (const ExperimentResult& r : results)
  {
    reachable += r.reachable ? 1 : 0;
    reached += r.reachable && reachedTarget(r.outcome) ? 1 : 0;
    entries += r.yellow_entries;
    entries_max = std::max(entries_max, r.yellow_entries);
    if (std::isfinite(r.settle_time))
      settle.push_back(r.settle_time);
    if (std::isfinite(r.settled_joint_speed))
      speed.push_back(r.settled_joint_speed);
  }
  std::printf("[experiment] reachable by the whole-body search (walking included): %d of %zu; reached or walked: %d "
              "(%.1f %%)\n",
              reachable, results.size(), reached, reachable ? 100.0 * reached / reachable : 100.0);
  const LatencySummary settled = summarizeLatencies(settle);  // (nearest-rank percentiles of any samples)
  const LatencySummary speeds = summarizeLatencies(speed);
  std::printf("[experiment] settle time s: p50 %.2f p99 %.2f max %.2f (%zu of %zu settled)\n", settled.p50, settled.p99,
              settled.max, settled.count, results.size());
  std::printf("[experiment] yellow-zone entries per target: mean %.2f max %d; joint speed after settling rad/s: p99 "
              "%.2e max %.2e\n",
              results.empty() ? 0.0 : static_cast<double>(entries) / static_cast<double>(results.size()), entries_max,
              speeds.p99, speeds.max);
}
}  // namespace

void printExperimentResult(const ExperimentResult& r, const std::string& effector_name, int index, int count,
                           double walk_distance)
{
  const ExperimentCase& c = r.c;
  std::printf("[%3d/%d] %-22s %-9s target (%6.3f %6.3f %6.3f) %-12s error %7.1f mm  min distance %6.1f mm  "
              "settled %5.2f s%s%s%s%s%s%s\n",
              index, count, c.name.c_str(), effector_name.c_str(), c.target.x(), c.target.y(), c.target.z(),
              targetOutcomeName(r.outcome), 1000.0 * r.error, 1000.0 * r.min_distance, r.settle_time,
              std::isfinite(r.min_obstacle_distance)
                  ? ("  obstacle " + formatMillimetres(r.min_obstacle_distance) + " mm").c_str()
                  : "",
              r.walked > walk_distance ? "  walked" : "", r.red_zone ? "  RED ZONE" : "",
              r.limits.empty() ? "" : ("  at limit: " + r.limits).c_str(),
              r.yellow_entries > 1 ? ("  yellow entries: " + std::to_string(r.yellow_entries)).c_str() : "",
              r.reason.empty() ? "" : ("  (" + r.reason + ")").c_str());
}

void printExperimentSummary(const std::vector<ExperimentResult>& results, const std::string& csv,
                            const std::string& label)
{
  std::map<TargetOutcome, std::vector<const ExperimentResult*>> by_class;
  int red = 0;
  double min_distance = std::numeric_limits<double>::infinity();
  for (const ExperimentResult& r : results)
  {
    by_class[r.outcome].push_back(&r);
    red += r.red_zone ? 1 : 0;
    min_distance = std::min(min_distance, r.min_distance);
  }
  std::printf("\n%-13s %6s %14s %14s %16s\n", "class", "count", "settle mean s", "error max mm", "min distance mm");
  for (TargetOutcome o : kTargetOutcomes)
    printClass(o, by_class[o]);
  if (!csv.empty())
  {
    writeExperimentCsv(csv, results, label);
    std::printf("[experiment] CSV: %s\n", csv.c_str());
  }
  printReachAndSmoothness(results);
  std::printf("targets: %zu reached: %zu walked: %zu interval: %zu out_of_reach: %zu failed: %zu red_zone_entries: %d "
              "min_distance_mm: %.1f\n",
              results.size(), by_class[TargetOutcome::Reached].size(), by_class[TargetOutcome::Walked].size(),
              by_class[TargetOutcome::Interval].size(), by_class[TargetOutcome::OutOfReach].size(),
              by_class[TargetOutcome::Failed].size(), red, 1000.0 * min_distance);
}

void writeExperimentCsv(const std::string& path, const std::vector<ExperimentResult>& results,
                        const std::string& label)
{
  std::ofstream out(path);
  out << "label,name,effector_index,target_x,target_y,target_z,outcome,reason,error_m,min_distance_m,settle_time_s,"
         "walked_m,red_zone,as_expected,dofs_at_limit,nearest_reachable_m,reachable,yellow_entries,"
         "settled_joint_speed,min_obstacle_distance_m\n";
  for (const ExperimentResult& r : results)
    out << label << ',' << r.c.name << ',' << r.c.effector << ',' << r.c.target.x() << ',' << r.c.target.y() << ','
        << r.c.target.z() << ',' << targetOutcomeName(r.outcome) << ",\"" << r.reason << "\"," << r.error << ','
        << r.min_distance << ',' << r.settle_time << ',' << r.walked << ',' << (r.red_zone ? 1 : 0) << ','
        << (r.as_expected ? 1 : 0) << ',' << r.limits << ',' << r.nearest_reachable << ',' << (r.reachable ? 1 : 0)
        << ',' << r.yellow_entries << ',' << r.settled_joint_speed << ',' << r.min_obstacle_distance << '\n';
}

}  // namespace self_collision_avoidance
