#include "pipeline_target_driver.h"

#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/ros/wall_throttle.h>
#include <self_collision_avoidance/simulation/kinematic_sim.h>

#include <self_collision_avoidance/Obstacles.h>

#include <geometry_msgs/PointStamped.h>
#include <shape_msgs/SolidPrimitive.h>
#include <tf2_eigen/tf2_eigen.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Empty.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace self_collision_avoidance
{
namespace
{
constexpr double kSameTarget = 1e-9;   // m: the avoidance reports the target this experiment sent
constexpr std::uint32_t kQueue = 1000;  // messages per subscription (a few wall-clock ms of lockstep)
}  // namespace

PipelineTargetDriver::PipelineTargetDriver(ros::NodeHandle& nh, const ExperimentRobot& robot,
                                           const ExperimentConfig& config)
  : robot_(robot)
  , config_(config)
  , model_(robot.model())
  , names_(model_)
  , state_(model_.makeState())
  , nh_(nh)
  , obstacle_distance_(std::numeric_limits<double>::infinity())
{
  // Latched: the self distance nodelet gets the set also if it subscribes after it went out.
  obstacles_pub_ = nh.advertise<Obstacles>(names::kObstacles, 1, true);
  period_ = 1.0 / parseKinematicSimConfig(robot.yaml()["simulation"], "simulation").rate;
  for (const Effector& e : robot.config().effectors)
  {
    target_pubs_.push_back(nh.advertise<geometry_msgs::PointStamped>(e.name + "/" + names::kTargetSuffix, 1, true));
    clear_pubs_.push_back(nh.advertise<std_msgs::Empty>(e.name + "/" + names::kClearTargetSuffix, 1));
  }
  subscribe(nh);
}

void PipelineTargetDriver::subscribe(ros::NodeHandle& nh)
{
  // Deep queues: in lockstep the pipeline may outrun this process for a while.
  joint_sub_ = nh.subscribe<sensor_msgs::JointState>(
      names::kJointStates, kQueue,
      boost::function<void(const sensor_msgs::JointStateConstPtr&)>(
          [this](const sensor_msgs::JointStateConstPtr& m) { onJointState(*m); }),
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  state_sub_ = nh.subscribe<AvoidanceState>(
      names::kAvoidanceState, kQueue,
      boost::function<void(const AvoidanceStateConstPtr&)>([this](const AvoidanceStateConstPtr& m) {
        avoidance_ = m;
      }),
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  interval_sub_ = nh.subscribe<TaskIntervals>(
      names::kTaskIntervals, kQueue,
      boost::function<void(const TaskIntervalsConstPtr&)>([this](const TaskIntervalsConstPtr& m) {
        onTaskIntervals(m);
      }),
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  stop_sub_ = nh.subscribe<std_msgs::Bool>(
      names::kEmergencyStop, 1,
      boost::function<void(const std_msgs::BoolConstPtr&)>([this](const std_msgs::BoolConstPtr& m) {
        emergency_stop_ = m->data;
      }));
}

// The subscriptions first: the spinner thread keeps running callbacks into this object until
// each is shut down (shutdown() waits for a callback in flight), and members such as mutex_ are
// declared after them, so without this they would be destroyed while a callback may still use
// them. The pipeline publishes joint states until the launch ends.
PipelineTargetDriver::~PipelineTargetDriver()
{
  joint_sub_.shutdown();
  distance_sub_.shutdown();
  state_sub_.shutdown();
  interval_sub_.shutdown();
  stop_sub_.shutdown();
}

bool PipelineTargetDriver::waitForPipeline(double timeout)
{
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ros::WallTime::now() < end)
  {
    bool subscribed = true;
    for (auto& p : target_pubs_)
      subscribed = subscribed && p.getNumSubscribers() > 0;
    if (have_state_ && avoidance_ && subscribed)
      return true;
    ros::WallDuration(0.01).sleep();
  }
  return false;
}

long PipelineTargetDriver::missedSamples() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return missed_;
}

long PipelineTargetDriver::samples() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return samples_;
}

std::vector<int> PipelineTargetDriver::finalLimits() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return final_limits_;
}

bool PipelineTargetDriver::goTo(int effector, const Eigen::Vector3d& base_target, TargetRun* scored)
{
  Eigen::Isometry3d base_pose;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    base_pose = last_base_pose_;
  }
  const Eigen::Vector3d target = robot_.toRoot(base_pose, base_target);
  // Asked from onJointState, under mutex_, when q_ is the sample's configuration.
  const NearestReachableDistance nearest = [this, effector, target] {
    return robot_.nearestReachable(effector, q_, target).distance;
  };
  TargetRun own(config_.target_run, target, nearest);
  TargetRun& run = scored ? *scored : own;
  if (scored)
    *scored = TargetRun(config_.target_run, target, nearest);
  geometry_msgs::PointStamped msg;
  // Stamp zero ("now", the latest transform): the target is in the root frame, and this
  // process's clock may lag the simulated time (it reads /clock behind a queue of joint states;
  // a lagging stamp would be refused as stale and the run would wait for ever).
  msg.header.stamp = ros::Time(0);
  msg.header.frame_id = model_.linkName(model_.rootLink());
  msg.point.x = target.x();
  msg.point.y = target.y();
  msg.point.z = target.z();
  armGate(effector, true, target);
  target_pubs_[effector].publish(msg);
  waitFor(run, effector, [&] { target_pubs_[effector].publish(msg); });
  return reachedTarget(run.outcome());
}

void PipelineTargetDriver::placeObstacles(const ExperimentCase& c)
{
  if (c.obstacles.empty())
    return;
  Eigen::Isometry3d base_pose;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    base_pose = last_base_pose_;
  }
  publishObstacles(caseObstaclesInRoot(c, robot_, base_pose));
}

namespace
{
Obstacles obstaclesMessage(const std::vector<PrimitiveObstacle>& obstacles, const std::string& frame)
{
  Obstacles msg;
  // Stamp zero, as the targets: the set holds until replaced (obstacles.timeout 0), and this
  // process's clock may lag the simulated time.
  msg.header.stamp = ros::Time(0);
  msg.header.frame_id = frame;
  for (const PrimitiveObstacle& o : obstacles)
  {
    Obstacle m;
    m.id = o.id;
    // SolidPrimitive's order: SPHERE radius; BOX x y z; CYLINDER and CONE height, radius.
    switch (o.shape)
    {
      case ObstacleShape::Sphere:
        m.shape.type = shape_msgs::SolidPrimitive::SPHERE;
        m.shape.dimensions = {o.size.x()};
        break;
      case ObstacleShape::Box:
        m.shape.type = shape_msgs::SolidPrimitive::BOX;
        m.shape.dimensions = {o.size.x(), o.size.y(), o.size.z()};
        break;
      case ObstacleShape::Cylinder:
      case ObstacleShape::Cone:
        m.shape.type = o.shape == ObstacleShape::Cylinder ? shape_msgs::SolidPrimitive::CYLINDER
                                                          : shape_msgs::SolidPrimitive::CONE;
        m.shape.dimensions = {o.size.y(), o.size.x()};
        break;
    }
    m.pose = tf2::toMsg(o.pose);
    msg.obstacles.push_back(m);
  }
  return msg;
}
}  // namespace

void PipelineTargetDriver::publishObstacles(const std::vector<PrimitiveObstacle>& obstacles)
{
  const Obstacles msg = obstaclesMessage(obstacles, model_.linkName(model_.rootLink()));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    obstacle_ids_.clear();
    for (const PrimitiveObstacle& o : obstacles)
      obstacle_ids_.insert(o.id);
    obstacles_seen_ = false;
  }
  if (!distance_sub_)
    distance_sub_ = nh_.subscribe<SelfDistance>(
        names::kSelfDistance, 1,
        boost::function<void(const SelfDistanceConstPtr&)>([this](const SelfDistanceConstPtr& m) { onSelfDistance(m); }),
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  obstacles_pub_.publish(msg);
  obstacles_out_ = !obstacles.empty();
  const ros::WallTime start = ros::WallTime::now();
  ros::WallTime published = start;
  for (;;)
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (obstacles_seen_)
        break;
    }
    const ros::WallTime now = ros::WallTime::now();
    if (!ros::ok() || (now - start).toSec() > config_.stall_timeout)
      throw std::runtime_error("the self distance did not report the " +
                               std::string(obstacles.empty() ? "cleared obstacles" : "case's obstacles") + " within " +
                               std::to_string(config_.stall_timeout) + " s (wall clock)");
    if ((now - published).toSec() > config_.republish_period)
    {
      obstacles_pub_.publish(msg);  // as the targets: a message may be lost
      published = now;
    }
    ros::WallDuration(0.001).sleep();
  }
  if (obstacles.empty())
  {
    distance_sub_.shutdown();
    std::lock_guard<std::mutex> lock(mutex_);
    obstacle_distance_ = std::numeric_limits<double>::infinity();
  }
}

void PipelineTargetDriver::onSelfDistance(const SelfDistanceConstPtr& m)
{
  const SegmentPairDistance& nearest = m->obstacle_minimum;
  const bool has_obstacle = nearest.obstacle && !nearest.link_b.empty();
  std::lock_guard<std::mutex> lock(mutex_);
  obstacle_distance_ = has_obstacle ? nearest.distance : std::numeric_limits<double>::infinity();
  if (obstacle_ids_.empty() ? !has_obstacle : has_obstacle && obstacle_ids_.count(nearest.link_b) > 0)
    obstacles_seen_ = true;
}

void PipelineTargetDriver::endCase(const ExperimentCase& c)
{
  // The obstacles first: the arm's way back to rest is the robot's own again.
  if (obstacles_out_)
    publishObstacles({});
  armGate(c.effector, false, Eigen::Vector3d::Zero());
  clear_pubs_[c.effector].publish(std_msgs::Empty());
  settle(c.effector, config_.rest_time_limit);
}

// Waits until the effector has settled wherever it goes (the rest posture after a drop).
void PipelineTargetDriver::settle(int effector, double time_limit)
{
  TargetRunConfig config = config_.target_run;
  config.time_limit = time_limit;
  TargetRun run(config, Eigen::Vector3d::Zero());
  waitFor(run, effector, [&] { clear_pubs_[effector].publish(std_msgs::Empty()); });
}

// The run is fed only from the joint states from the cycle on which the avoidance reports the
// effector's new target (or, want_target false, no target): the motion starts there, and the
// robot standing still before the pipeline has the target is not "settled".
void PipelineTargetDriver::armGate(int effector, bool want_target, const Eigen::Vector3d& target)
{
  std::lock_guard<std::mutex> lock(mutex_);
  gate_pending_ = true;
  gate_effector_ = effector;
  gate_want_target_ = want_target;
  gate_target_ = target;
}

void PipelineTargetDriver::onTaskIntervals(const TaskIntervalsConstPtr& m)
{
  intervals_ = m;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!gate_pending_)
    return;
  for (const auto& i : m->intervals)
  {
    if (i.effector != robot_.config().effectors[static_cast<std::size_t>(gate_effector_)].name)
      continue;
    const Eigen::Vector3d t(i.target.x, i.target.y, i.target.z);
    if (gate_want_target_ ? (i.has_target && (t - gate_target_).norm() < kSameTarget) : !i.has_target)
    {
      gate_pending_ = false;
      gate_stamp_ = m->header.stamp;
    }
  }
}

// Feeds `run` from the joint-state callback until it finishes. Until the avoidance reports the
// new target (the gate), `publish` sends it again every republish_period (wall clock), as an
// operator would: a message can be lost (queues of one) or refused.
void PipelineTargetDriver::waitFor(TargetRun& run, int effector, const std::function<void()>& publish)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    active_ = &run;
    active_effector_ = effector;
  }
  long seen = -1;
  ros::WallTime last_progress = ros::WallTime::now();
  ros::WallTime published = last_progress;
  const ros::WallTime first_published = last_progress;
  for (bool done = false; ros::ok() && !done;)
  {
    ros::WallDuration(0.001).sleep();
    std::lock_guard<std::mutex> lock(mutex_);
    done = run.finished();
    const ros::WallTime now = ros::WallTime::now();
    if (gate_pending_ && (now - published).toSec() > config_.republish_period)
    {
      if ((now - first_published).toSec() > config_.stall_timeout)
      {
        // Not the pipeline stopping (that is the joint-state check below): it never took this
        // target (or its drop). The target fails; the experiment goes on.
        gate_pending_ = false;
        run.abort("the avoidance did not report the " + std::string(gate_want_target_ ? "target" : "drop") +
                  " within " + std::to_string(config_.stall_timeout) + " s (wall clock)");
        break;
      }
      publish();
      published = now;
    }
    if (samples_ != seen)
    {
      seen = samples_;
      last_progress = ros::WallTime::now();
    }
    else if ((ros::WallTime::now() - last_progress).toSec() > config_.stall_timeout)
    {
      active_ = nullptr;
      throw std::runtime_error("no joint states for " + std::to_string(config_.stall_timeout) +
                               " s (wall clock) after the one stamped " + std::to_string(last_stamp_.toSec()) +
                               ": the pipeline stopped");
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  active_ = nullptr;
}

TargetRunSample PipelineTargetDriver::sample(const ros::Time& stamp) const
{
  const Effector& e = robot_.config().effectors[static_cast<std::size_t>(active_effector_)];
  TargetRunSample s;
  s.time = stamp.toSec();
  s.effector = state_.link_poses[e.link_index].translation();
  s.base = robot_.basePosition(q_);
  const AvoidanceStateConstPtr avoidance = avoidance_;
  s.min_distance = avoidance ? avoidance->min_distance : std::numeric_limits<double>::infinity();
  s.zone = avoidance ? static_cast<Zone>(avoidance->zone) : Zone::Free;
  s.emergency_stop = emergency_stop_ || (avoidance && avoidance->emergency_stop);
  s.obstacle_distance = obstacle_distance_;
  s.avoidance_active =
      avoidance && avoidanceActive(std::hypot(avoidance->virtual_force.x, avoidance->virtual_force.y,
                                              avoidance->virtual_force.z),
                                   avoidance->delta_q_norm);
  s.interval_active = false;
  const TaskIntervalsConstPtr intervals = intervals_;
  if (intervals)
    for (const auto& i : intervals->intervals)
      if (i.effector == e.name)
        s.interval_active = intervalNonZero(Eigen::Vector3d(i.lower.x, i.lower.y, i.lower.z),
                                            Eigen::Vector3d(i.upper.x, i.upper.y, i.upper.z),
                                            config_.interval_epsilon);
  return s;
}

void PipelineTargetDriver::onJointState(const sensor_msgs::JointState& msg)
{
  std::string error;
  previous_q_ = q_;
  if (!names_.read(msg.name, msg.position, q_, error))
  {
    SCA_WALL_THROTTLE(ROS_ERROR, kRepeatedLogPeriod, "sca_experiment: joint_states refused: %s", error.c_str());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  model_.forwardKinematics(q_, state_);
  last_base_pose_ = state_.link_poses[robot_.baseLink()];
  have_state_ = true;
  ++samples_;
  if (!last_stamp_.isZero() && (msg.header.stamp - last_stamp_).toSec() > 1.5 * period_)
    ++missed_;
  const double dt = last_stamp_.isZero() ? 0.0 : (msg.header.stamp - last_stamp_).toSec();
  last_stamp_ = msg.header.stamp;
  TargetRun* run = active_;
  if (!run || gate_pending_ || msg.header.stamp < gate_stamp_)
    return;
  const bool was_finished = run->finished();
  TargetRunSample s = sample(msg.header.stamp);
  s.joint_speed = robot_.jointSpeed(q_, previous_q_, dt);
  run->add(s);
  if (run->finished() && !was_finished)
  {
    final_limits_ = dofsAtLimit(model_, q_, robot_.armDofs(active_effector_), config_.joint_limit_tolerance);
  }
}

}  // namespace self_collision_avoidance
