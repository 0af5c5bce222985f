/// @file
/// The targets of the experiment (sca_experiment): scripted cases from a file and seeded random
/// targets from each arm's workspace box. ROS-free.
#pragma once

#include <self_collision_avoidance/experiment/experiment_setup.h>
#include <self_collision_avoidance/experiment/target_run.h>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// One target of the experiment: effector, position, and the class expected for it, if any.
struct ExperimentCase
{
  std::string name;
  std::string description;
  int effector = 0;                    ///< index into RobotConfig::effectors
  std::optional<Eigen::Vector3d> via;  ///< base frame: reached first, not scored
  Eigen::Vector3d target;              ///< base frame
  std::vector<TargetOutcome> expect;   ///< empty: anything but failed
};

/// The cases of a YAML file (config/demo_cases.yaml: a list `cases` of name, description,
/// effector, via, target, expect); throws ConfigError naming the entry at fault.
std::vector<ExperimentCase> loadExperimentCases(const std::string& file, const ExperimentRobot& robot);

/// n targets random_1 .. random_n, each for a random arm, uniform in that arm's workspace box
/// (effectorWorkspaceBox, over config.workspace_samples configurations grown by
/// config.workspace_margin) from the resting body; the same seed gives the same targets. Prints
/// each box.
std::vector<ExperimentCase> randomExperimentCases(const ExperimentRobot& robot, const ExperimentConfig& config, int n,
                                                  unsigned seed);

}  // namespace self_collision_avoidance
