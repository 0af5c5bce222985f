// The whole stack in closed loop without ROS (see closed_loop.h).
#include <self_collision_avoidance/simulation/closed_loop.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace self_collision_avoidance
{
ClosedLoop::ClosedLoop(std::shared_ptr<const KinematicModel> model, const RobotConfig& robot,
                       const MotionControlConfig& control, const CollisionAvoidanceParams& avoidance,
                       const KinematicSimConfig& simulation)
  // The other obstacle entries their defaults (the aggregate's first member is the zones).
  : ClosedLoop(std::move(model), robot, control, avoidance, simulation, ObstacleConfig{avoidance.obstacle_zones})
{
}

ClosedLoop::ClosedLoop(std::shared_ptr<const KinematicModel> model, const RobotConfig& robot,
                       const MotionControlConfig& control, const CollisionAvoidanceParams& avoidance,
                       const KinematicSimConfig& simulation, const ObstacleConfig& obstacles)
  : model_(std::move(model))
  , robot_(robot)
  , control_(control)
  , avoidance_params_(avoidance)
  , sim_config_(simulation)
  , distance_(*model_, robot_.capsules, robot_.zones, obstacles)
  , state_(model_->makeState())
  , pose_state_(model_->makeState())
  , distances_(distance_.makeResult())
  , dt_(1.0 / control.control_rate)
{
  reset();
}

void ClosedLoop::reset()
{
  controller_ = std::make_unique<MotionController>(model_, robot_, control_);
  avoidance_ = std::make_unique<CollisionAvoidance>(*model_, robot_, avoidance_params_);
  sim_ = std::make_unique<KinematicSim>(model_, sim_config_, robot_.rest_posture);
  avoidance_out_ = avoidance_->makeOutput();
  input_ = controller_->makeInput();
  input_.dt = dt_;
  time_ = 0.0;
  sim_->step(time_);  // starts the simulator's clock
}

void ClosedLoop::setObstacles(const std::vector<PrimitiveObstacle>& obstacles)
{
  distance_.setObstacles(obstacles);
}

void ClosedLoop::step(const std::vector<EffectorTarget>& targets)
{
  // The pipeline's order: self distance and avoidance at the joint state, then the command.
  model_->forwardKinematics(sim_->positions(), state_);
  distance_.compute(state_, distances_);
  avoidance_->step(state_, distances_, targets, dt_, avoidance_out_);
  input_.q = sim_->positions();
  input_.joint_center = avoidance_out_.joint_center;
  // As the motion control nodelet: a refused avoidance cycle (hold) holds like the stop.
  input_.emergency_stop = avoidance_out_.emergency_stop || avoidance_out_.hold;
  for (std::size_t e = 0; e < input_.effectors.size() && e < targets.size(); ++e)
  {
    input_.effectors[e].has_target = targets[e].active;
    input_.effectors[e].target = targets[e].position;
    input_.effectors[e].interval = avoidance_out_.intervals[e];
  }
  const MotionControlOutput& command = controller_->step(input_);
  sim_->setEmergencyStop(avoidance_out_.emergency_stop);
  std::string error;
  if (command.status != MotionControlStatus::NoState && !sim_->setCommand(command.q_cmd, time_, error))
    throw std::runtime_error("ClosedLoop: the simulator refused a command: " + error);
  time_ += dt_;
  sim_->step(time_);
}

Eigen::Isometry3d ClosedLoop::linkPose(int link)
{
  model_->forwardKinematics(sim_->positions(), pose_state_);
  return pose_state_.link_poses[static_cast<std::size_t>(link)];
}

}  // namespace self_collision_avoidance
