/// @file
/// What the experiment (sca_experiment) reports: the result of each case, its line of output,
/// the summary by class and the CSV. ROS-free.
#pragma once

#include <self_collision_avoidance/experiment/experiment_cases.h>
#include <self_collision_avoidance/experiment/target_run.h>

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
  double nearest_reachable;    ///< m: the proof of out_of_reach, from the settled posture (NaN: not asked)
  /// out_of_reach only (else NaN, false): a search from the rest posture, the base as settled ...
  double reachable_from_rest;  ///< m: ... ends this far from the target,
  double rest_search_distance; ///< m: ... at a posture this far from self-collision (self distance),
  bool closer_from_rest;       ///< ... more than reach_tolerance closer, outside the yellow zone
};

/// The line of case `index` of `count`: the target, its outcome and measures; "walked" when the
/// base moved more than `walk_distance` (m).
void printExperimentResult(const ExperimentResult& r, const std::string& effector_name, int index, int count,
                           double walk_distance);

/// The table by class; the CSV (writeExperimentCsv) unless `csv` is empty; how many out_of_reach
/// targets the search from the rest posture gets closer to; last the line "targets: N reached: A
/// walked: B interval: C out_of_reach: O failed: F red_zone_entries: R min_distance_mm: D".
void printExperimentSummary(const std::vector<ExperimentResult>& results, const std::string& csv,
                            const std::string& label);

/// A header and a row per result, each starting with `label`.
void writeExperimentCsv(const std::string& path, const std::vector<ExperimentResult>& results,
                        const std::string& label);

}  // namespace self_collision_avoidance
