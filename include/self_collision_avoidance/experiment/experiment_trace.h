/// @file
/// The trace of the experiment's core mode (sca_experiment --cores --trace): a CSV row per
/// trace_period of every scored run and one for the sample that finished it, to see why a target
/// failed. ROS-free.
#pragma once

#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/experiment/target_run.h>
#include <self_collision_avoidance/kinematics.h>

#include <Eigen/Core>

#include <fstream>
#include <string>

namespace self_collision_avoidance
{
/// The per-cycle trace of the experiment (--trace): one CSV row per control cycle.
class ExperimentTrace
{
public:
  /// Writes the header to `path`; throws std::runtime_error if it cannot be written.
  ExperimentTrace(const std::string& path, const KinematicModel& model);

  /// One row of case `name`: the sample the run was judged by, its target (root frame), what the
  /// avoidance commanded for `effector`, and `limits`, the DOFs at a position limit (dofNames).
  void write(const std::string& name, const TargetRunSample& s, const Eigen::Vector3d& target,
             const AvoidanceOutput& a, int effector, const std::string& limits);

private:
  const KinematicModel& model_;
  std::ofstream out_;
};

}  // namespace self_collision_avoidance
