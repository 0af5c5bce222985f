#include <self_collision_avoidance/experiment/core_target_driver.h>

#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/simulation/kinematic_sim.h>

#include <algorithm>
#include <cmath>

namespace self_collision_avoidance
{
CoreTargetDriver::CoreTargetDriver(const ExperimentRobot& robot, const ExperimentConfig& config,
                                   bool avoidance_enabled, ExperimentTrace* trace)
  : robot_(robot), config_(config), trace_(trace)
{
  CollisionAvoidanceParams avoidance = parseCollisionAvoidanceParams(robot.yaml(), robot.model(), robot.config());
  avoidance.enabled = avoidance_enabled;
  // The avoidance-off comparison counts the red-zone entries the method prevents: nothing
  // may stop the run there (as the pipeline's red_zone_stop:=false).
  avoidance.red_zone_stop = avoidance_enabled;
  loop_ = std::make_unique<ClosedLoop>(
      robot.sharedModel(), robot.config(),
      parseMotionControlConfig(robot.yaml()["motion_control"], robot.model(), "motion_control"), avoidance,
      parseKinematicSimConfig(robot.yaml()["simulation"], "simulation"),
      parseObstacleConfig(robot.yaml(), robot.config().zones));
  targets_.resize(robot.config().effectors.size());
  trace_every_ = std::max(1L, std::lround(config.trace_period / loop_->period()));
}

void CoreTargetDriver::startCase(const ExperimentCase& c)
{
  loop_->reset();
  trace_name_ = c.name;
}

void CoreTargetDriver::placeObstacles(const ExperimentCase& c)
{
  // The base where it stands, as goTo converts the target.
  loop_->setObstacles(caseObstaclesInRoot(c, robot_, loop_->linkPose(robot_.baseLink())));
}

void CoreTargetDriver::endCase(const ExperimentCase&)
{
  loop_->setObstacles({});
}

TargetRunSample CoreTargetDriver::sample(int effector) const
{
  const AvoidanceOutput& a = loop_->avoidance();
  const TaskInterval& interval = a.intervals[static_cast<std::size_t>(effector)];
  const int link = robot_.config().effectors[static_cast<std::size_t>(effector)].link_index;
  TargetRunSample s;
  s.time = loop_->time();
  s.effector = loop_->state().link_poses[link].translation();
  s.base = robot_.basePosition(loop_->q());
  s.min_distance = a.min_distance;
  s.obstacle_distance = loop_->distances().obstacle_minimum.distance;
  s.zone = a.zone;
  s.emergency_stop = a.emergency_stop;
  s.avoidance_active = avoidanceActive(a.virtual_force.norm(), a.delta_q_norm);
  s.interval_active = intervalNonZero(interval.lower, interval.upper, config_.interval_epsilon);
  return s;
}

bool CoreTargetDriver::goTo(int effector, const Eigen::Vector3d& base_target, TargetRun* scored)
{
  const Eigen::Vector3d target = robot_.toRoot(loop_->linkPose(robot_.baseLink()), base_target);
  const NearestReachableDistance nearest = [this, effector, target] {
    return robot_.nearestReachable(effector, loop_->q(), target).distance;
  };
  TargetRun own(config_.target_run, target, nearest);
  TargetRun& run = scored ? *scored : own;
  if (scored)
    *scored = TargetRun(config_.target_run, target, nearest);
  const std::vector<int>& arm = robot_.armDofs(effector);
  for (std::size_t e = 0; e < targets_.size(); ++e)
    targets_[e] = {static_cast<int>(e) == effector, target};
  long cycle = 0;
  Eigen::VectorXd previous = loop_->positions();
  while (!run.finished())  // a run finishes by itself at its time limit
  {
    loop_->step(targets_);
    TargetRunSample s = sample(effector);
    s.joint_speed = robot_.jointSpeed(loop_->q(), previous, loop_->period());
    previous = loop_->q();
    run.add(s);
    if (run.finished())
    {
      final_limits_ = dofsAtLimit(robot_.model(), loop_->q(), arm, config_.joint_limit_tolerance);
    }
    if (scored && trace_ && (cycle % trace_every_ == 0 || run.finished()))
      trace_->write(trace_name_, s, target, loop_->avoidance(), effector,
                    robot_.dofNames(dofsAtLimit(robot_.model(), loop_->q(), robot_.allDofs(),
                                                config_.joint_limit_tolerance)));
    ++cycle;
  }
  return reachedTarget(run.outcome());
}

}  // namespace self_collision_avoidance
