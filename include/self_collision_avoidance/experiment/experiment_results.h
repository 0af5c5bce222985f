/// @file
/// What the experiment (sca_experiment) reports: the result of each case, its line of output,
/// the summary by class and the CSV. ROS-free.
#pragma once

#include <self_collision_avoidance/experiment/experiment_cases.h>
#include <self_collision_avoidance/experiment/target_run.h>

#include <limits>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// The outcome of one experiment case: its class, the measurements of its run and why.
struct ExperimentResult
{
  ExperimentCase c;
  TargetOutcome outcome;
  std::string reason;
  double error, min_distance, settle_time, walked;
  bool red_zone;
  bool as_expected;
  std::string limits;  ///< the DOFs of the effector's arm at a position limit when it settled ("" none)
  double nearest_reachable;  ///< m: the whole-body search's nearest point (NaN: reached, not asked)
  bool reachable;            ///< reached or walked, or the search reaches it (within reach_tolerance)
  int yellow_entries;        ///< how often the robot entered the yellow zone during the run
  double settled_joint_speed;  ///< rad/s or m/s, the fastest joint while observed after settling
  /// m, the nearest the robot came to the case's external obstacles (inf: the case has none).
  double min_obstacle_distance = std::numeric_limits<double>::infinity();
};

/// The line of case `index` of `count`: the target, its outcome and measures; "walked" when the
/// base moved more than `walk_distance` (m).
void printExperimentResult(const ExperimentResult& r, const std::string& effector_name, int index, int count,
                           double walk_distance);

/// The table by class; the CSV (writeExperimentCsv) unless `csv` is empty; the share of the
/// reachable targets that were reached, settle-time percentiles, yellow-zone entries and joint
/// speeds after settling; last the line "targets: N reached: A
/// walked: B interval: C out_of_reach: O failed: F red_zone_entries: R min_distance_mm: D".
void printExperimentSummary(const std::vector<ExperimentResult>& results, const std::string& csv,
                            const std::string& label);

/// A header and a row per result, each starting with `label`.
void writeExperimentCsv(const std::string& path, const std::vector<ExperimentResult>& results,
                        const std::string& label);

}  // namespace self_collision_avoidance
