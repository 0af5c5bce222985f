/// @file
/// The set-up of the target experiment (sca_experiment, paper Section V): its parameters
/// (config/experiment.yaml) and the robot as the experiment drives and judges it (its base, the
/// DOFs of each arm, the proof of out_of_reach). ROS-free.
#pragma once

#include <self_collision_avoidance/experiment/target_run.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// The experiment's settings (config/experiment.yaml): how targets are drawn and judged.
struct ExperimentConfig
{
  TargetRunConfig target_run;
  int workspace_samples;         ///< sampling: configurations that span an effector's target box
  double workspace_margin;       ///< m, sampling: added to the box on every side
  double interval_epsilon;       ///< m: a wider task interval is non-zero (intervalNonZero)
  double rest_time_limit;        ///< s: the pipeline's return to rest after a target is dropped
  double joint_limit_tolerance;  ///< rad or m: a DOF this close to a position limit is at it
  double stall_timeout;          ///< s, wall clock: the pipeline stopped, or never took a target
  double republish_period;       ///< s, wall clock: a target not reported yet is sent again
  double trace_period;           ///< s, simulated time between rows of --trace
  ReachSearchConfig reach_search;
};

/// YAML: config/experiment.yaml as a whole; errors name the entry below `path`.
ExperimentConfig parseExperimentConfig(const YAML::Node& experiment, const std::string& path);

/// The robot as the experiment sees it: its walking DOFs, base link, arm DOFs and reach search.
class ExperimentRobot
{
public:
  /// `robot_yaml`: the whole robot YAML, for its motion_control section (the walking DOFs).
  /// Throws ConfigError for a section that does not fit the model.
  ExperimentRobot(std::shared_ptr<const KinematicModel> model, const RobotConfig& config, const YAML::Node& robot_yaml,
                  const ReachSearchConfig& reach_search);

  const std::shared_ptr<const KinematicModel>& sharedModel() const { return model_; }
  const KinematicModel& model() const { return *model_; }
  const RobotConfig& config() const { return config_; }
  const YAML::Node& yaml() const { return yaml_; }

  /// The walking DOFs (x, y, yaw, those the model has) and the link they carry, i.e. the deepest
  /// child of their joints (the root without walking DOFs).
  const std::vector<int>& walkingDofs() const { return walking_dofs_; }
  int baseLink() const { return base_link_; }
  /// 0 .. dofCount - 1 (--trace lists every DOF at a limit).
  const std::vector<int>& allDofs() const { return all_dofs_; }
  /// The DOFs of an effector's arm: those that move it and no other effector.
  const std::vector<int>& armDofs(int effector) const { return effector_dofs_[static_cast<std::size_t>(effector)]; }

  /// The planar base position and yaw at q (TargetRunSample::base): the walking DOFs in order,
  /// zero for those the model lacks.
  Eigen::Vector3d basePosition(const Eigen::VectorXd& q) const;
  /// The root-frame point of a base-frame target, with the base at `base_pose` (root frame).
  Eigen::Vector3d toRoot(const Eigen::Isometry3d& base_pose, const Eigen::Vector3d& base_target) const;
  /// The same for a base-frame pose (an obstacle of a case).
  Eigen::Isometry3d toRoot(const Eigen::Isometry3d& base_pose, const Eigen::Isometry3d& base_frame_pose) const;
  /// The index into RobotConfig::effectors of `name`; throws ConfigError naming `path`.
  int effectorIndex(const std::string& name, const std::string& path) const;
  /// The names of `dofs`, separated by '+' (a CSV field).
  std::string dofNames(const std::vector<int>& dofs) const;

  /// The nearest the effector can come to `target` (target_run.h, nearestReachable), by the whole
  /// body, walking included: every DOF that moves the effector, within its limits. The best of
  /// three starts: q; the rest posture with q's base; the rest posture with the base moved so
  /// that the effector is horizontally at the target. The proof of out_of_reach, and whether a
  /// target is reachable at all.
  ReachSearchResult nearestReachable(int effector, const Eigen::VectorXd& q, const Eigen::Vector3d& target) const;
  /// The largest |q_i - previous_i| / dt over the DOFs that are not walking DOFs (rad/s, m/s).
  double jointSpeed(const Eigen::VectorXd& q, const Eigen::VectorXd& previous, double dt) const;

private:
  bool isAncestor(int ancestor, int link) const;

  std::shared_ptr<const KinematicModel> model_;
  const RobotConfig& config_;
  YAML::Node yaml_;
  ReachSearchConfig reach_search_;
  std::vector<int> walking_dofs_;
  int base_link_ = 0;
  std::vector<int> all_dofs_;
  std::vector<std::vector<int>> effector_dofs_;
  std::vector<std::vector<int>> reach_dofs_;  // per effector: the DOFs nearestReachable moves
  Eigen::Isometry3d base_at_rest_ = Eigen::Isometry3d::Identity();
};

}  // namespace self_collision_avoidance
