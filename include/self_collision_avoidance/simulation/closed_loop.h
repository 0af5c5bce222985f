/// @file
/// The whole stack in closed loop in one process, without ROS: per control period the self
/// distance and the collision avoidance at the simulated q, the motion control's command from
/// their outputs, one step of the kinematic simulator toward it. The same cores the nodelets run,
/// in the pipeline's order, but without the pipeline's latency (the command is always computed
/// from the joint state of the same cycle) and without process boundaries. Used by the
/// experiment's core mode (sca_experiment --cores) and by the closed-loop unit tests. ROS-free.
#pragma once

#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/simulation/kinematic_sim.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/self_distance.h>

#include <Eigen/Geometry>

#include <memory>
#include <vector>

namespace self_collision_avoidance
{
/// The cores in closed loop without ROS: self distance, avoidance, motion control and the kinematic
/// simulator, one control period per step.
class ClosedLoop
{
public:
  /// The period is the motion control's (1 / control.control_rate). Throws what the cores throw
  /// for configurations that do not fit the model.
  /// The self distance's obstacle entries are their defaults, the zones avoidance.obstacle_zones.
  ClosedLoop(std::shared_ptr<const KinematicModel> model, const RobotConfig& robot,
             const MotionControlConfig& control, const CollisionAvoidanceParams& avoidance,
             const KinematicSimConfig& simulation);
  /// With the robot YAML's `obstacles:` section (parseObstacleConfig), as the self distance
  /// nodelet has it.
  ClosedLoop(std::shared_ptr<const KinematicModel> model, const RobotConfig& robot,
             const MotionControlConfig& control, const CollisionAvoidanceParams& avoidance,
             const KinematicSimConfig& simulation, const ObstacleConfig& obstacles);

  /// Back to the start: the rest posture, no target, fresh controller, avoidance and simulator.
  /// The obstacles stay.
  void reset();

  /// Replaces the external obstacles (root frame; SelfDistanceCalculator::setObstacles, whose
  /// errors it throws): the self distance of the next step() measures against them.
  void setObstacles(const std::vector<PrimitiveObstacle>& obstacles);

  /// One control period with these targets (one per effector, root frame). Throws
  /// std::runtime_error if the simulator refuses the command (it never should).
  void step(const std::vector<EffectorTarget>& targets);

  /// Of the period just computed (after step): its start time (s, 0 after reset), the q the
  /// cores computed at, its forward kinematics, the self distance and the avoidance's output.
  double time() const { return time_ - dt_; }
  double period() const { return dt_; }
  const Eigen::VectorXd& q() const { return input_.q; }
  const KinematicState& state() const { return state_; }
  const SelfDistanceResult& distances() const { return distances_; }
  const AvoidanceOutput& avoidance() const { return avoidance_out_; }
  /// The simulated q, where the next period starts.
  const Eigen::VectorXd& positions() const { return sim_->positions(); }
  /// The pose (root frame) of `link` at positions().
  Eigen::Isometry3d linkPose(int link);

private:
  std::shared_ptr<const KinematicModel> model_;
  RobotConfig robot_;
  MotionControlConfig control_;
  CollisionAvoidanceParams avoidance_params_;
  KinematicSimConfig sim_config_;
  SelfDistanceCalculator distance_;
  KinematicState state_;
  KinematicState pose_state_;  // linkPose()
  SelfDistanceResult distances_;
  double dt_;
  std::unique_ptr<MotionController> controller_;
  std::unique_ptr<CollisionAvoidance> avoidance_;
  std::unique_ptr<KinematicSim> sim_;
  AvoidanceOutput avoidance_out_;
  MotionControlInput input_;
  double time_ = 0.0;
};

}  // namespace self_collision_avoidance
