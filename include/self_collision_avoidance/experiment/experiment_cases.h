/// @file
/// The targets of the experiment (sca_experiment): scripted cases from a file and seeded random
/// targets from each arm's workspace box. ROS-free.
#pragma once

#include <self_collision_avoidance/experiment/experiment_setup.h>
#include <self_collision_avoidance/experiment/target_run.h>
#include <self_collision_avoidance/obstacles.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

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
  /// External obstacles of the case (the paper's outlook), posed in the base frame like the
  /// target: placed once the via point is reached, before the target is sent, with the base
  /// where it stands then (fixed in the world for the run), and removed after the case.
  std::vector<PrimitiveObstacle> obstacles;
};

/// The cases of a YAML file (config/demo_cases.yaml: a list `cases` of name, description,
/// effector, via, target, expect, obstacles); throws ConfigError naming the entry at fault
/// ("<file>: cases[3].obstacles[0].dimensions: ...").
std::vector<ExperimentCase> loadExperimentCases(const std::string& file, const ExperimentRobot& robot);

/// One entry of a case's `obstacles:` list: id, type (sphere, box, cylinder or cone), dimensions
/// in shape_msgs/SolidPrimitive's order (sphere [radius]; box [x, y, z]; cylinder and cone
/// [height, radius]; m), position [x, y, z] (base frame, m) and optionally orientation, a unit
/// quaternion [x, y, z, w]. Throws ConfigError naming the entry below `path`.
PrimitiveObstacle parseCaseObstacle(const YAML::Node& node, const std::string& path);

/// The case's obstacles posed in the root frame, the base at `base_pose` (root frame): each pose
/// converted as ExperimentRobot::toRoot converts the target.
std::vector<PrimitiveObstacle> caseObstaclesInRoot(const ExperimentCase& c, const ExperimentRobot& robot,
                                                   const Eigen::Isometry3d& base_pose);

/// n targets random_1 .. random_n, each for a random arm, uniform in that arm's workspace box
/// (effectorWorkspaceBox, over config.workspace_samples configurations grown by
/// config.workspace_margin) from the resting body; the same seed gives the same targets. Prints
/// each box.
std::vector<ExperimentCase> randomExperimentCases(const ExperimentRobot& robot, const ExperimentConfig& config, int n,
                                                  unsigned seed);

}  // namespace self_collision_avoidance
