// CollisionAvoidanceNodelet: virtual force, joint center, task intervals and the red-zone stop
// (paper Section III.B-C), one core cycle per self_distance message at the joint positions that
// message was computed at. A thin adapter over CollisionAvoidance (collision_avoidance.h):
// messages in, core inputs; core outputs, messages out (ros/avoidance_messages.h); parameters
// through one table (ros/avoidance_parameters.h). Topics, services and parameters: docs/ros_api.md.
#include <self_collision_avoidance/CollisionAvoidanceConfig.h>
#include <self_collision_avoidance/ResetEmergencyStop.h>
#include <self_collision_avoidance/SelfDistance.h>
#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/ros/avoidance_messages.h>
#include <self_collision_avoidance/ros/avoidance_parameters.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/cycle_queue.h>
#include <self_collision_avoidance/ros/shared_tf.h>
#include <self_collision_avoidance/ros/message_checks.h>
#include <self_collision_avoidance/ros/publish_hook.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/self_distance_conversions.h>
#include <self_collision_avoidance/ros/target_listener.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/ros/wall_throttle.h>

#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
class CollisionAvoidanceNodelet : public nodelet::Nodelet
{
private:
  using ReconfigureServer = dynamic_reconfigure::Server<CollisionAvoidanceConfig>;

public:
  ~CollisionAvoidanceNodelet() override;

private:
  void onInit() override;
  void selfDistanceCallback(const SelfDistance::ConstPtr& msg);
  void acceptTarget(int effector, const Eigen::Vector3d& target);  // in the root frame, checked
  void clearTarget(int effector);
  bool resetCallback(ResetEmergencyStop::Request& request, ResetEmergencyStop::Response& response);
  void reconfigureCallback(CollisionAvoidanceConfig& config, uint32_t level);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  // A refused self_distance: outputs held, hold set, published with `stamp`.
  void refuse(const std::string& error, const ros::Time& stamp);
  void publishOutputs(const ros::Time& stamp);
  void publishEmergencyStop(bool stopped);  // with mutex_ held (or before any callback)
  // ~latched_stop: restored at start-up, written when the stop latches, deleted on its reset.
  void restoreLatchedStop(const ros::NodeHandle& pnh);
  void recordLatchedStop();  // with mutex_ held

  // First: destroyed last, after every subscription on it is shut down.
  std::shared_ptr<CycleQueue> cycle_queue_;
  std::shared_ptr<const KinematicModel> model_;
  RobotConfig robot_;
  std::string root_frame_;
  std::shared_ptr<SharedTfBuffer> tf_;  // the process's; before target_listener_, which reads it
  double tf_timeout_ = 0.05;
  std::size_t max_obstacle_pairs_ = 0;  // segments x (obstacles.max_count + 1)

  ros::Publisher joint_center_pub_, task_intervals_pub_, emergency_stop_pub_, state_pub_, marker_pub_;
  std::vector<ros::Subscriber> subscribers_;
  ros::ServiceServer reset_service_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  std::unique_ptr<ReconfigureServer> reconfigure_server_;
  boost::recursive_mutex reconfigure_mutex_;  // dynamic_reconfigure's own lock

  std::mutex mutex_;  // guards everything below
  std::unique_ptr<CollisionAvoidance> avoidance_;
  std::unique_ptr<JointNameMap> joint_map_;
  KinematicState state_;
  SelfDistanceResult result_;
  AvoidanceOutput out_;
  std::vector<EffectorTarget> targets_;
  Eigen::VectorXd q_;
  bool have_cycle_ = false;
  ros::Time last_stamp_;
  ros::Time last_marker_time_;
  bool lockstep_ = false;
  // The outputs of the last cycle (lockstep: sent again for a re-published self_distance).
  sensor_msgs::JointStateConstPtr last_center_;
  TaskIntervalsConstPtr last_intervals_;
  AvoidanceStateConstPtr last_state_;

  // Last: destroyed first, so that no target callback runs on a half-destroyed nodelet.
  std::unique_ptr<TargetListener> target_listener_;
};

CollisionAvoidanceNodelet::~CollisionAvoidanceNodelet()
{
  // Unloaded from a running manager (unload_nodelet): stop every callback source first.
  // Each shutdown waits for its callback in flight, so none runs while the members it uses are
  // destroyed (members go in reverse order of declaration, the state before the handles).
  target_listener_.reset();  // its thread first: it calls into the members below
  for (ros::Subscriber& s : subscribers_)
    s.shutdown();
  reset_service_.shutdown();
  reconfigure_server_.reset();
}

void CollisionAvoidanceNodelet::onInit()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();

  // --- Parameters: the robot and the collision_avoidance section, validated. -----------------
  CollisionAvoidanceParams params;
  try
  {
    LoadedRobot robot = loadRobot(nh);
    model_ = robot.model;
    robot_ = robot.config;
    // The motion control's section, for eq. 10's H and J# and the targets' transform wait.
    const MotionControlConfig motion = parseMotionControlConfig(robot.yaml["motion_control"], *model_, "motion_control");
    tf_timeout_ = motion.tf_timeout;
    params = parseCollisionAvoidanceParams(robot.yaml, *model_, robot_, motion);
    const ObstacleConfig obstacles = parseObstacleConfig(robot.yaml, robot_.zones);
    max_obstacle_pairs_ = robot_.capsules.segments.size() * (static_cast<std::size_t>(obstacles.max_count) + 1);
    readAvoidanceOverrides(pnh, params);
    pnh.param("lockstep", lockstep_, false);
    cycle_queue_ = acquireCycleQueue(pnh, "cycle_thread");
    validateCollisionAvoidanceParams(params, *model_, pnh.getNamespace());
    avoidance_ = std::make_unique<CollisionAvoidance>(*model_, robot_, params);
  }
  catch (const std::exception& e)
  {
    NODELET_FATAL("CollisionAvoidanceNodelet: %s", e.what());
    throw;
  }
  root_frame_ = model_->linkName(model_->rootLink());
  joint_map_ = makeJointStateMap(*model_, robot_.input_checks);
  state_ = model_->makeState();
  result_.pairs.reserve(robot_.capsules.pairs.size() + max_obstacle_pairs_);
  out_ = avoidance_->makeOutput();
  targets_.assign(robot_.effectors.size(), EffectorTarget());
  q_ = robot_.rest_posture;
  tf_ = SharedTfBuffer::acquire(nh);

  // --- Advertise. ------------------------------------------------------------------------------
  joint_center_pub_ = nh.advertise<sensor_msgs::JointState>(names::kJointCenter, names::kRecordedQueueSize);
  task_intervals_pub_ = nh.advertise<TaskIntervals>(names::kTaskIntervals, names::kRecordedQueueSize);
  emergency_stop_pub_ = nh.advertise<std_msgs::Bool>(names::kEmergencyStop, names::kRecordedQueueSize,
                                                     true);  // latched
  state_pub_ = nh.advertise<AvoidanceState>(names::kAvoidanceState, names::kRecordedQueueSize);
  marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>(names::kMarkers, names::kLatestOnlyQueueSize);
  restoreLatchedStop(pnh);
  publishEmergencyStop(avoidance_->stopped());
  reset_service_ = nh.advertiseService(names::kResetEmergencyStop, &CollisionAvoidanceNodelet::resetCallback, this);
  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  diagnostics_->setHardwareID(root_frame_);
  diagnostics_->add("collision avoidance", this, &CollisionAvoidanceNodelet::diagnose);

  // Run-time reconfiguration, starting from the validated values.
  reconfigure_server_ = std::make_unique<ReconfigureServer>(reconfigure_mutex_, pnh);
  // From the generated defaults, not default-constructed: the constructor leaves members (the
  // groups' state flags) uninitialized, and copying them is undefined behaviour (UBSan: "load of
  // value 208, which is not a valid value for type 'bool'", found by scripts/sanitize).
  CollisionAvoidanceConfig initial = CollisionAvoidanceConfig::__getDefault__();
  toReconfigureConfig(params, initial);
  reconfigure_server_->updateConfig(initial);
  reconfigure_server_->setCallback(
      [this](CollisionAvoidanceConfig& config, uint32_t level) { reconfigureCallback(config, level); });

  // --- Subscribe. ------------------------------------------------------------------------------
  subscribers_.push_back(cycleHandle(nh, cycle_queue_)
                             .subscribe(names::kSelfDistance, 1, &CollisionAvoidanceNodelet::selfDistanceCallback,
                                        this, ros::TransportHints().tcpNoDelay()));
  // Targets, on a thread of their own: one waiting up to tf_timeout for its transform never
  // holds up the self-distance callbacks (include/self_collision_avoidance/ros/target_listener.h).
  std::vector<std::string> effectors;
  for (const Effector& effector : robot_.effectors)
    effectors.push_back(effector.name);
  target_listener_ = std::make_unique<TargetListener>(
      nh, effectors, root_frame_, tf_->buffer(), tf_timeout_, robot_.input_checks,
      [this](int e, const Eigen::Vector3d& target) { acceptTarget(e, target); },
      [this](const std::string& topic, const std::string& reason) {
        SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s; keeping the last valid target",
            topic.c_str(), reason.c_str());
      },
      [this](int e) { clearTarget(e); });
  NODELET_INFO("CollisionAvoidanceNodelet: %s", avoidanceSummary(*model_, robot_, params).c_str());
  if (!params.red_zone_stop)
    NODELET_WARN("%s", redZoneStopBanner(params).c_str());
}

void CollisionAvoidanceNodelet::refuse(const std::string& error, const ros::Time& stamp)
{
  SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s (outputs held, motion control holds)",
      names::kSelfDistance, error.c_str());
  const std::string reason = std::string(names::kSelfDistance) + " refused: " + error;
  avoidance_->refuseCycle(reason.c_str(), out_);
  if (!stamp.isZero())  // nothing valid yet: the motion control does not move without a guard
    publishOutputs(stamp);
}

void CollisionAvoidanceNodelet::selfDistanceCallback(const SelfDistance::ConstPtr& msg)
{
  const sensor_msgs::JointState& js = msg->joint_state;
  std::string error;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (lockstep_ && last_state_ && msg->header.stamp == last_state_->header.stamp)
    {
      // The lockstep protocol, not bad input: the same messages again, in the order of a cycle.
      joint_center_pub_.publish(last_center_);
      task_intervals_pub_.publish(last_intervals_);
      state_pub_.publish(last_state_);
      return;
    }
    // The distances were computed at the joint state the message carries: one stamp for both.
    // A refusal here is published with the last valid cycle's stamp: the message's own stamp
    // may be the bad part, and must never make the guard look fresher.
    if (msg->header.stamp != js.header.stamp)
    {
      refuse("header.stamp " + std::to_string(msg->header.stamp.toSec()) + " s is not joint_state.header.stamp " +
                 std::to_string(js.header.stamp.toSec()) + " s",
             last_stamp_);
      return;
    }
    if (!readJointState(*joint_map_, js, robot_.input_checks, ros::Time::now().toSec(), q_, error))
    {
      refuse("joint_state: " + error, last_stamp_);
      return;
    }
    // From here the stamp is that of an accepted joint state: a refusal carries it (in lockstep
    // the motion control then holds at this very step instead of waiting for it).
    if (!fromSelfDistanceMsg(*model_, *msg, robot_.capsules.pairs.size(), max_obstacle_pairs_, result_, error))
    {
      refuse(error, msg->header.stamp);
      return;
    }
    // Stale obstacle data, or an obstacle that cannot be placed: nothing is known of the world,
    // so no motion (the motion control holds every DOF) until the data is fresh.
    if (!msg->obstacle_hold.empty())
    {
      refuse("obstacle_hold: " + msg->obstacle_hold, msg->header.stamp);
      return;
    }
    // dt from the stamps of the joint states the distances were computed at; a repeated or
    // older stamp does not advance the filters.
    double dt = 0.0;
    if (have_cycle_)
      dt = (msg->header.stamp - last_stamp_).toSec();
    if (!have_cycle_ || dt > 0.0)
      last_stamp_ = msg->header.stamp;
    have_cycle_ = true;
    model_->forwardKinematics(q_, state_);
    const bool was_stopped = avoidance_->stopped();
    avoidance_->step(state_, result_, targets_, dt, out_);
    if (out_.hold)
      SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s (outputs held, motion control holds)",
          names::kSelfDistance, out_.reason.c_str());
    const bool stopped = out_.emergency_stop;
    const bool stop_changed = stopped != was_stopped;
    const bool latched = stopped && !was_stopped;
    if (latched)
      NODELET_ERROR("%s", out_.reason.c_str());
    if (!avoidance_->params().red_zone_stop && out_.zone == Zone::Red && !out_.hold)
      SCA_WALL_THROTTLE(NODELET_WARN, kRepeatedLogPeriod, "red_zone_stop false: red zone entered (%.4f m), no stop",
          out_.min_distance);
    // The stop goes out in the same cycle, before the other outputs.
    if (stop_changed)
      publishEmergencyStop(stopped);
    publishOutputs(msg->header.stamp);
    // After the outputs: a round trip to the parameter server (~latched_stop).
    if (latched)
      recordLatchedStop();
  }
  diagnostics_->update();
}

void CollisionAvoidanceNodelet::restoreLatchedStop(const ros::NodeHandle& pnh)
{
  std::string reason;
  if (!pnh.getParam(names::kLatchedStopParam, reason))
    return;
  avoidance_->restoreEmergencyStop(reason);
  NODELET_ERROR("emergency stop re-latched at start-up: %s says a stop latched before this start was never reset "
                "(%s); every DOF holds until %s",
                pnh.resolveName(names::kLatchedStopParam).c_str(), avoidance_->stopReason().c_str(),
                names::kResetEmergencyStop);
}

void CollisionAvoidanceNodelet::recordLatchedStop()
{
  getPrivateNodeHandle().setParam(names::kLatchedStopParam, avoidance_->persistentStopReason());
}

void CollisionAvoidanceNodelet::publishEmergencyStop(bool stopped)
{
  std_msgs::BoolPtr msg(new std_msgs::Bool);
  msg->data = stopped;
  emergency_stop_pub_.publish(std_msgs::BoolConstPtr(msg));
}

// Called with mutex_ held.
void CollisionAvoidanceNodelet::publishOutputs(const ros::Time& stamp)
{
  sensor_msgs::JointStatePtr center(new sensor_msgs::JointState);
  center->header.stamp = stamp;
  toJointStateMsg(*model_, out_.joint_center, *center);
  const sensor_msgs::JointStateConstPtr published(center);
  publish_hook::published(names::kJointCenter, published);  // zero-copy evidence, when scripts/bench is on
  joint_center_pub_.publish(published);
  last_center_ = published;

  last_intervals_ = toTaskIntervalsMsg(robot_, targets_, out_, root_frame_, stamp);
  task_intervals_pub_.publish(last_intervals_);
  last_state_ = toAvoidanceStateMsg(*model_, out_, root_frame_, stamp);
  state_pub_.publish(last_state_);

  const double rate = avoidance_->params().marker_rate;
  if (rate > 0.0 && marker_pub_.getNumSubscribers() > 0 &&
      (last_marker_time_.isZero() || (ros::Time::now() - last_marker_time_).toSec() >= 1.0 / rate))
  {
    last_marker_time_ = ros::Time::now();
    marker_pub_.publish(visualization_msgs::MarkerArrayConstPtr(avoidanceMarkers(targets_, out_, root_frame_, stamp)));
  }
}

void CollisionAvoidanceNodelet::acceptTarget(int effector, const Eigen::Vector3d& target)
{
  const std::string topic = robot_.effectors[static_cast<std::size_t>(effector)].name + "/" + names::kTargetSuffix;
  std::string error;
  std::lock_guard<std::mutex> lock(mutex_);
  // As the motion control (which refuses the same target): no further than
  // input_checks.max_target_distance from the effector at the last joint state.
  if (have_cycle_ &&
      !checkTargetDistance(
          target,
          state_.link_poses[static_cast<std::size_t>(robot_.effectors[static_cast<std::size_t>(effector)].link_index)]
              .translation(),
          robot_.input_checks.max_target_distance, error))
  {
    SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s; keeping the last valid target",
        topic.c_str(), error.c_str());
    return;
  }
  targets_[static_cast<std::size_t>(effector)].active = true;
  targets_[static_cast<std::size_t>(effector)].position = target;
}

void CollisionAvoidanceNodelet::clearTarget(int effector)
{
  std::lock_guard<std::mutex> lock(mutex_);
  targets_[static_cast<std::size_t>(effector)].active = false;
}

bool CollisionAvoidanceNodelet::resetCallback(ResetEmergencyStop::Request& request,
                                              ResetEmergencyStop::Response& response)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const bool was_stopped = avoidance_->stopped();
  response.success = avoidance_->resetEmergencyStop(request.force, request.reason, response.message);
  if (response.success)
    NODELET_WARN("%s: %s", names::kResetEmergencyStop, response.message.c_str());
  else
    NODELET_ERROR("%s: %s", names::kResetEmergencyStop, response.message.c_str());
  if (was_stopped && !avoidance_->stopped())
  {
    getPrivateNodeHandle().deleteParam(names::kLatchedStopParam);
    publishEmergencyStop(false);
  }
  return true;
}

void CollisionAvoidanceNodelet::reconfigureCallback(CollisionAvoidanceConfig& config, uint32_t)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const CollisionAvoidanceParams old = avoidance_->params();
  CollisionAvoidanceParams params = old;
  try
  {
    fromReconfigureConfig(config, params);
    avoidance_->setParams(params);
    if (params.enabled != old.enabled)
      NODELET_WARN("collision avoidance %s",
                   params.enabled ? "enabled" : "DISABLED (no force, no interval; the red-zone stop stays)");
  }
  catch (const ConfigError& e)
  {
    // Refused: keep (and show) the old values.
    NODELET_ERROR("dynamic_reconfigure refused: %s; keeping the previous values", e.what());
    toReconfigureConfig(old, config);
  }
}

void CollisionAvoidanceNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  std::lock_guard<std::mutex> lock(mutex_);
  diagnoseAvoidance(*avoidance_, out_, *model_, have_cycle_, status);
}

}  // namespace self_collision_avoidance

PLUGINLIB_EXPORT_CLASS(self_collision_avoidance::CollisionAvoidanceNodelet, nodelet::Nodelet)
