/// @file
/// One case of the experiment (sca_experiment): the robot driven to the via point and the target,
/// the run toward the target scored and judged. How the robot is driven is the mode's: the
/// running pipeline (the tool's) or the nodelets' cores in closed loop (CoreTargetDriver). ROS-free.
#pragma once

#include <self_collision_avoidance/experiment/experiment_cases.h>
#include <self_collision_avoidance/experiment/experiment_results.h>
#include <self_collision_avoidance/experiment/experiment_setup.h>
#include <self_collision_avoidance/experiment/target_run.h>

#include <Eigen/Core>

#include <vector>

namespace self_collision_avoidance
{
/// What the experiment needs of a running pipeline or of the cores: send a target, run until settled, read
/// the posture.
class TargetDriver
{
public:
  virtual ~TargetDriver() = default;

  /// Before the case's first motion.
  virtual void startCase(const ExperimentCase& c) = 0;
  /// After the via point, before the target is sent: the case's obstacles (none: nothing to
  /// do) posed in the root frame with the base where it stands then, as the target is; they
  /// stay until endCase removes them.
  virtual void placeObstacles(const ExperimentCase& c) = 0;
  /// Sends the effector to `base_target` (base frame) and feeds the run toward it until it
  /// finishes: `scored`, which becomes a run toward the root-frame target, or, null, a run of its
  /// own. True if the target was reached or walked to.
  virtual bool goTo(int effector, const Eigen::Vector3d& base_target, TargetRun* scored) = 0;
  /// Of the sample that finished the last run: the DOFs of the arm at a position limit.
  virtual std::vector<int> finalLimits() const = 0;
  /// After the case is scored (e.g. the arm back to rest, not scored).
  virtual void endCase(const ExperimentCase& c) = 0;
};

/// Runs case `index` of `count` through `driver`: the via point first (not scored), then the
/// case's obstacles, then the target, judged against the case's expectations; prints its line
/// (printExperimentResult).
ExperimentResult runExperimentCase(TargetDriver& driver, ExperimentRobot& robot, const ExperimentConfig& config,
                                   const ExperimentCase& c, int index, int count);

}  // namespace self_collision_avoidance
