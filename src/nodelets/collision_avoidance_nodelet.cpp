// CollisionAvoidanceNodelet: virtual force, joint center, task intervals and the red-zone stop
// (paper Section III.B-C). A thin adapter over CollisionAvoidance
// (include/self_collision_avoidance/collision_avoidance.h): one core cycle per self_distance
// message, at the joint positions that message was computed at.
//
// Subscribes (relative names, in the launch namespace):
//   self_distance              SelfDistance (root frame; carries the joint positions)
//   <effector>/target          geometry_msgs/PointStamped, any tf frame: transformed into the
//                              root frame on arrival (as the motion control does)
//   <effector>/clear_target    std_msgs/Empty: the effector has no task any more
// Publishes:
//   joint_center               sensor_msgs/JointState: q~ (every DOF, model order)
//   task_intervals             TaskIntervals (root frame), one entry per effector, and the stop
//                              state: emergency_stop, hold (this cycle's input was refused) and
//                              the reason; the motion control moves only on fresh ones
//   emergency_stop             std_msgs/Bool, latched; published at start-up and on every change
//   avoidance_state            AvoidanceState: min distance, pair, dx, f, |dq|, zone, mode, reason
//   sca/markers                MarkerArray at collision_avoidance.marker_rate: namespaces
//                              task_intervals (boxes around the targets, Fig. 2) and
//                              virtual_force (arrow from the closest point on B along dx)
// Services:
//   reset_emergency_stop       ResetEmergencyStop (force, reason): logged; refused while inside
//                              the red zone unless forced
// A latched stop survives a restart of the nodelet (issue 8): its reason is kept in the private
// parameter ~latched_stop from the moment it latches until it is reset; a nodelet that starts
// and finds it starts stopped (and publishes emergency_stop true) until reset_emergency_stop.
// Diagnostics (diagnostic_updater): zone, mode, min distance, the reason of a stop.
// A refused self_distance (a bad joint_state inside it, a stamp that is not the joint state's, an
// unknown link, too many pairs; or, in the core, a value that is not finite) holds the outputs:
// they are published with hold set and the stamp of the last valid cycle, so the motion control
// holds every DOF and the guard never looks fresher than the last valid cycle.
// Parameters: robot_description, sca_config (robot YAML, sections collision_avoidance, zones,
// motion_control); a private parameter named like a collision_avoidance entry (enabled, pairs,
// spring_constant, compliance_scale, step_width, max_displacement, approach_distance, approach_limit,
// joint_center_time_constant, interval_time_constant, recovery_tolerance, marker_rate,
// red_zone_stop) overrides it (e.g. ~enabled:=false for the comparison runs). red_zone_stop is a
// start-up parameter only: false (a banner warning) removes the stop; `enabled` never does. Private ~lockstep (bool, default
// false; lockstep.h): a self_distance message repeating the stamp of the last cycle (the
// simulator re-publishing a step whose joint_command it did not get) is answered with that
// cycle's joint_center, task_intervals and avoidance_state again, not refused as a repeated
// stamp: the message lost may be one of them. dynamic_reconfigure
// (cfg/CollisionAvoidance.cfg) on the private namespace, validated by the core: an invalid
// set (e.g. spring_constant 0) is refused and the previous values stay. The zones are not
// reconfigurable: the self distance judges the pairs by the same zones.
#include <self_collision_avoidance/AvoidanceState.h>
#include <self_collision_avoidance/CollisionAvoidanceConfig.h>
#include <self_collision_avoidance/ResetEmergencyStop.h>
#include <self_collision_avoidance/SelfDistance.h>
#include <self_collision_avoidance/TaskIntervals.h>
#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/message_checks.h>
#include <self_collision_avoidance/ros/publish_hook.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/self_distance_conversions.h>
#include <self_collision_avoidance/ros/target_listener.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/ros/wall_throttle.h>

#include <boost/function.hpp>
#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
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
  void readPrivateOverrides(const ros::NodeHandle& pnh, CollisionAvoidanceParams& params) const;
  void selfDistanceCallback(const SelfDistance::ConstPtr& msg);
  void acceptTarget(int effector, const Eigen::Vector3d& target);  // in the root frame, checked
  void clearTarget(int effector);
  bool resetCallback(ResetEmergencyStop::Request& request, ResetEmergencyStop::Response& response);
  void reconfigureCallback(CollisionAvoidanceConfig& config, uint32_t level);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  // A refused self_distance: outputs held, hold set, published with `stamp`.
  void refuse(const std::string& error, const ros::Time& stamp);
  void publishOutputs(const ros::Time& stamp);
  void publishMarkers(const ros::Time& stamp);
  void publishEmergencyStop(bool stopped);  // with mutex_ held (or before any callback)
  // ~latched_stop: restored at start-up, written when the stop latches, deleted on its reset.
  void restoreLatchedStop(const ros::NodeHandle& pnh);
  void recordLatchedStop();  // with mutex_ held

  std::shared_ptr<const KinematicModel> model_;
  RobotConfig robot_;
  std::string root_frame_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  double tf_timeout_ = 0.05;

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

void CollisionAvoidanceNodelet::readPrivateOverrides(const ros::NodeHandle& pnh,
                                                     CollisionAvoidanceParams& params) const
{
  pnh.getParam("enabled", params.enabled);
  std::string pairs;
  if (pnh.getParam("pairs", pairs) && !parsePairSelection(pairs, params.pairs))
    throw ConfigError(pnh.resolveName("pairs") + ": must be " + pairSelectionChoices() + ", got '" + pairs + "'");
  pnh.getParam("spring_constant", params.spring_constant);
  pnh.getParam("compliance_scale", params.compliance_scale);
  pnh.getParam("step_width", params.step_width);
  pnh.getParam("max_displacement", params.max_displacement);
  pnh.getParam("approach_distance", params.approach_distance);
  std::string limit;
  if (pnh.getParam("approach_limit", limit) && !parseApproachLimit(limit, params.approach_limit))
    throw ConfigError(pnh.resolveName("approach_limit") + ": must be " + approachLimitChoices() + ", got '" +
                      limit + "'");
  pnh.getParam("joint_center_time_constant", params.joint_center_time_constant);
  pnh.getParam("interval_time_constant", params.interval_time_constant);
  pnh.getParam("recovery_tolerance", params.recovery_tolerance);
  pnh.getParam("marker_rate", params.marker_rate);
  pnh.getParam("red_zone_stop", params.red_zone_stop);  // start-up only, never reconfigured
}

CollisionAvoidanceNodelet::~CollisionAvoidanceNodelet()
{
  // Unloaded from a running manager (unload_nodelet, issue 8): stop every callback source first.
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
    params = parseCollisionAvoidanceParams(robot.yaml, *model_, robot_);
    readPrivateOverrides(pnh, params);
    pnh.param("lockstep", lockstep_, false);
    validateCollisionAvoidanceParams(params, *model_, pnh.getNamespace());
    // The targets' transform wait, as the motion control's (its parser validates the section).
    tf_timeout_ = parseMotionControlConfig(robot.yaml["motion_control"], *model_, "motion_control").tf_timeout;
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
  result_.pairs.reserve(robot_.capsules.pairs.size());
  out_ = avoidance_->makeOutput();
  targets_.assign(robot_.effectors.size(), EffectorTarget());
  q_ = robot_.rest_posture;
  tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);

  // --- Advertise. ------------------------------------------------------------------------------
  joint_center_pub_ = nh.advertise<sensor_msgs::JointState>(names::kJointCenter, names::kRecordedQueueSize);
  task_intervals_pub_ = nh.advertise<TaskIntervals>(names::kTaskIntervals, names::kRecordedQueueSize);
  emergency_stop_pub_ = nh.advertise<std_msgs::Bool>(names::kEmergencyStop, names::kRecordedQueueSize,
                                                     true);  // latched
  state_pub_ = nh.advertise<AvoidanceState>(names::kAvoidanceState, names::kRecordedQueueSize);
  marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>(names::kMarkers, names::kLatestOnlyQueueSize);
  restoreLatchedStop(pnh);
  publishEmergencyStop(avoidance_->stopped());
  reset_service_ = nh.advertiseService(
      names::kResetEmergencyStop,
      boost::function<bool(ResetEmergencyStop::Request&, ResetEmergencyStop::Response&)>(
          [this](ResetEmergencyStop::Request& req, ResetEmergencyStop::Response& res) {
            return resetCallback(req, res);
          }));
  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  diagnostics_->setHardwareID(root_frame_);
  diagnostics_->add("collision avoidance",
                    boost::function<void(diagnostic_updater::DiagnosticStatusWrapper&)>(
                        [this](diagnostic_updater::DiagnosticStatusWrapper& status) { diagnose(status); }));

  // Run-time reconfiguration, starting from the validated values.
  reconfigure_server_ = std::make_unique<ReconfigureServer>(reconfigure_mutex_, pnh);
  // From the generated defaults, not default-constructed: the constructor leaves members (the
  // groups' state flags) uninitialized, and copying them is undefined behaviour (UBSan: "load of
  // value 208, which is not a valid value for type 'bool'", found by scripts/sanitize).
  CollisionAvoidanceConfig initial = CollisionAvoidanceConfig::__getDefault__();
  initial.enabled = params.enabled;
  initial.pairs = pairSelectionName(params.pairs);
  initial.spring_constant = params.spring_constant;
  initial.compliance_scale = params.compliance_scale;
  initial.step_width = params.step_width;
  initial.max_displacement = params.max_displacement;
  initial.approach_distance = params.approach_distance;
  initial.approach_limit = approachLimitName(params.approach_limit);
  initial.joint_center_time_constant = params.joint_center_time_constant;
  initial.interval_time_constant = params.interval_time_constant;
  initial.recovery_tolerance = params.recovery_tolerance;
  reconfigure_server_->updateConfig(initial);
  reconfigure_server_->setCallback(
      [this](CollisionAvoidanceConfig& config, uint32_t level) { reconfigureCallback(config, level); });

  // --- Subscribe. ------------------------------------------------------------------------------
  subscribers_.push_back(nh.subscribe<SelfDistance>(
      names::kSelfDistance, 1,
      boost::function<void(const SelfDistance::ConstPtr&)>(
          [this](const SelfDistance::ConstPtr& m) { selfDistanceCallback(m); }),
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
  // Targets, on a thread of their own: one waiting up to tf_timeout for its transform never
  // holds up the self-distance callbacks (include/self_collision_avoidance/ros/target_listener.h).
  std::vector<std::string> effectors;
  for (const Effector& effector : robot_.effectors)
    effectors.push_back(effector.name);
  target_listener_ = std::make_unique<TargetListener>(
      nh, effectors, root_frame_, *tf_buffer_, tf_timeout_, robot_.input_checks,
      [this](int e, const Eigen::Vector3d& target) { acceptTarget(e, target); },
      [this](const std::string& topic, const std::string& reason) {
        SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s; keeping the last valid target",
            topic.c_str(), reason.c_str());
      },
      [this](int e) { clearTarget(e); });
  NODELET_INFO("CollisionAvoidanceNodelet: %d DOF, %zu effectors, zones red %.3f yellow %.3f m, "
               "k %.1f, alpha %.3f, pairs %s, avoidance %s",
               model_->dofCount(), robot_.effectors.size(), params.zones.red_zone, params.zones.yellow_zone,
               params.spring_constant, params.step_width,
               pairSelectionName(params.pairs),
               params.enabled ? "enabled" : "DISABLED (no force, no interval; the red-zone stop stays)");
  if (!params.red_zone_stop)
    NODELET_WARN("**********************************************************************************\n"
                 "  RED-ZONE STOP DISABLED (red_zone_stop: false): nothing stops this robot when two of\n"
                 "  its segments come closer than %.4f m. For avoidance-off comparison runs in\n"
                 "  simulation only; never on a robot.\n"
                 "**********************************************************************************",
                 params.zones.red_zone);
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
    if (!fromSelfDistanceMsg(*model_, *msg, robot_.capsules.pairs.size(), result_, error))
    {
      refuse(error, msg->header.stamp);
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
    if (stopped && !was_stopped)
    {
      NODELET_ERROR("%s", out_.reason.c_str());
      recordLatchedStop();
    }
    if (!avoidance_->params().red_zone_stop && out_.zone == Zone::Red && !out_.hold)
      SCA_WALL_THROTTLE(NODELET_WARN, kRepeatedLogPeriod, "red_zone_stop false: red zone entered (%.4f m), no stop",
          out_.min_distance);
    // The stop goes out in the same cycle, before the other outputs.
    if (stop_changed)
      publishEmergencyStop(stopped);
    publishOutputs(msg->header.stamp);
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

  TaskIntervalsPtr intervals(new TaskIntervals);
  intervals->header.stamp = stamp;
  intervals->header.frame_id = root_frame_;
  intervals->intervals.resize(robot_.effectors.size());
  for (std::size_t e = 0; e < robot_.effectors.size(); ++e)
  {
    EffectorTaskInterval& m = intervals->intervals[e];
    m.effector = robot_.effectors[e].name;
    m.has_target = out_.interval_active[e];
    m.target = toPointMsg(targets_[e].position);
    m.lower = toVector3Msg(out_.intervals[e].lower);
    m.upper = toVector3Msg(out_.intervals[e].upper);
    m.displacement = toVector3Msg(out_.intervals[e].displacement);
  }
  intervals->emergency_stop = out_.emergency_stop;
  intervals->hold = out_.hold;
  intervals->reason = out_.reason;
  last_intervals_ = intervals;
  task_intervals_pub_.publish(last_intervals_);

  AvoidanceStatePtr state(new AvoidanceState);
  state->header.stamp = stamp;
  state->header.frame_id = root_frame_;
  state->min_distance = out_.min_distance;
  state->zone = static_cast<uint8_t>(out_.zone);
  if (out_.link_a >= 0)
    state->link_a = model_->linkName(out_.link_a);
  if (out_.link_b >= 0)
    state->link_b = model_->linkName(out_.link_b);
  state->min_vector = toVector3Msg(out_.min_vector);
  state->delta_x = toVector3Msg(out_.delta_x);
  state->virtual_force = toVector3Msg(out_.virtual_force);
  state->delta_q_norm = out_.delta_q_norm;
  state->emergency_stop = out_.emergency_stop;
  state->mode = static_cast<uint8_t>(out_.mode);
  state->reason = out_.reason;
  last_state_ = state;
  state_pub_.publish(last_state_);

  const double rate = avoidance_->params().marker_rate;
  if (rate > 0.0 && marker_pub_.getNumSubscribers() > 0 &&
      (last_marker_time_.isZero() || (ros::Time::now() - last_marker_time_).toSec() >= 1.0 / rate))
  {
    last_marker_time_ = ros::Time::now();
    publishMarkers(stamp);
  }
}

// Called with mutex_ held.
void CollisionAvoidanceNodelet::publishMarkers(const ros::Time& stamp)
{
  visualization_msgs::MarkerArrayPtr markers(new visualization_msgs::MarkerArray);
  for (std::size_t e = 0; e < robot_.effectors.size(); ++e)
  {
    // The task interval (Fig. 2): the box spanned by lower and upper around the target.
    const TaskInterval& interval = out_.intervals[e];
    visualization_msgs::Marker box;
    box.header.frame_id = root_frame_;
    box.header.stamp = stamp;
    box.ns = "task_intervals";
    box.id = static_cast<int>(e);
    box.type = visualization_msgs::Marker::CUBE;
    const Eigen::Vector3d size = interval.upper - interval.lower;
    const bool shown = out_.interval_active[e] && size.maxCoeff() > 0.0;
    box.action = shown ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
    box.pose.position = toPointMsg(targets_[e].position + 0.5 * (interval.lower + interval.upper));
    box.pose.orientation.w = 1.0;
    // A flat box (one axis zero) still shows as a thin plate.
    box.scale.x = std::max(size.x(), 1e-3);
    box.scale.y = std::max(size.y(), 1e-3);
    box.scale.z = std::max(size.z(), 1e-3);
    box.color.r = 0.2f;
    box.color.g = 0.4f;
    box.color.b = 1.0f;
    box.color.a = 0.35f;
    markers->markers.push_back(box);
  }
  // The virtual force: an arrow from the closest point on B along dx (length |dx|, m).
  visualization_msgs::Marker arrow;
  arrow.header.frame_id = root_frame_;
  arrow.header.stamp = stamp;
  arrow.ns = "virtual_force";
  arrow.id = 0;
  arrow.type = visualization_msgs::Marker::ARROW;
  const bool pushing = out_.pushing_pairs > 0;
  arrow.action = pushing ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
  arrow.points.push_back(toPointMsg(out_.point_b));
  arrow.points.push_back(toPointMsg(out_.point_b + out_.delta_x));
  arrow.pose.orientation.w = 1.0;
  arrow.scale.x = 0.005;  // shaft diameter, m
  arrow.scale.y = 0.01;   // head diameter, m
  arrow.scale.z = 0.01;   // head length, m
  arrow.color = zoneColor(out_.zone, 0.9f);
  markers->markers.push_back(arrow);
  marker_pub_.publish(visualization_msgs::MarkerArrayConstPtr(markers));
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
  params.enabled = config.enabled;
  params.spring_constant = config.spring_constant;
  params.compliance_scale = config.compliance_scale;
  params.step_width = config.step_width;
  params.max_displacement = config.max_displacement;
  params.approach_distance = config.approach_distance;
  params.joint_center_time_constant = config.joint_center_time_constant;
  params.interval_time_constant = config.interval_time_constant;
  params.recovery_tolerance = config.recovery_tolerance;
  try
  {
    if (!parsePairSelection(config.pairs, params.pairs))
      throw ConfigError("pairs: must be " + pairSelectionChoices() + ", got '" + config.pairs + "'");
    if (!parseApproachLimit(config.approach_limit, params.approach_limit))
      throw ConfigError("approach_limit: must be " + approachLimitChoices() + ", got '" + config.approach_limit +
                        "'");
    avoidance_->setParams(params);
    if (params.enabled != old.enabled)
      NODELET_WARN("collision avoidance %s",
                   params.enabled ? "enabled" : "DISABLED (no force, no interval; the red-zone stop stays)");
  }
  catch (const ConfigError& e)
  {
    // Refused: keep (and show) the old values.
    NODELET_ERROR("dynamic_reconfigure refused: %s; keeping the previous values", e.what());
    config.enabled = old.enabled;
    config.pairs = pairSelectionName(old.pairs);
    config.spring_constant = old.spring_constant;
    config.compliance_scale = old.compliance_scale;
    config.step_width = old.step_width;
    config.max_displacement = old.max_displacement;
    config.approach_distance = old.approach_distance;
    config.approach_limit = approachLimitName(old.approach_limit);
    config.joint_center_time_constant = old.joint_center_time_constant;
    config.interval_time_constant = old.interval_time_constant;
    config.recovery_tolerance = old.recovery_tolerance;
  }
}

void CollisionAvoidanceNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const AvoidanceMode mode = avoidance_->mode();
  if (!have_cycle_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no self_distance received yet");
  else if (mode == AvoidanceMode::Stopped)
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, avoidance_->stopReason());
  else if (out_.hold)
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "holding: " + out_.reason);
  else if (mode == AvoidanceMode::Disabled)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "avoidance disabled (no force, no interval)");
  else if (mode == AvoidanceMode::Recovery)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "recovery: pushing out of the yellow zone, targets ignored");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, std::string("zone ") + zoneName(out_.zone));
  status.add("mode", avoidanceModeName(mode));
  status.add("zone", zoneName(out_.zone));
  status.add("min distance (m)", out_.min_distance);
  status.add("pair", (out_.link_a >= 0 ? model_->linkName(out_.link_a) : std::string("-")) + " - " +
                         (out_.link_b >= 0 ? model_->linkName(out_.link_b) : std::string("-")));
  status.add("|dq|", out_.delta_q_norm);
  status.add("emergency stop", avoidance_->stopped());
  status.add("red-zone stop in force", avoidance_->params().red_zone_stop);
  status.add("hold (input refused)", out_.hold);
  status.add("reason", avoidance_->stopReason());
}

}  // namespace self_collision_avoidance

PLUGINLIB_EXPORT_CLASS(self_collision_avoidance::CollisionAvoidanceNodelet, nodelet::Nodelet)
