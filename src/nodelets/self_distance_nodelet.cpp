// SelfDistanceNodelet: the self distance of paper Section II once per joint state. A thin adapter
// over SelfDistanceCalculator (self_distance.h): joint states in, forward kinematics and the
// two-layer distance computation in the core, messages out (ros/self_distance_conversions.h,
// ros/self_distance_markers.h). Topics, services and parameters: docs/ros_api.md.
#include <self_collision_avoidance/CheckConfiguration.h>
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/cycle_queue.h>
#include <self_collision_avoidance/ros/message_checks.h>
#include <self_collision_avoidance/ros/obstacle_messages.h>
#include <self_collision_avoidance/ros/publish_hook.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/self_distance_conversions.h>
#include <self_collision_avoidance/ros/self_distance_markers.h>
#include <self_collision_avoidance/ros/shared_tf.h>
#include <self_collision_avoidance/ros/subscribed_timer.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/ros/wall_throttle.h>
#include <self_collision_avoidance/self_distance.h>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <mutex>
#include <string>

namespace self_collision_avoidance
{
class SelfDistanceNodelet : public nodelet::Nodelet
{
public:
  ~SelfDistanceNodelet() override;

private:
  void onInit() override;
  void jointStateCallback(const sensor_msgs::JointState::ConstPtr& msg);
  bool checkConfiguration(CheckConfiguration::Request& request, CheckConfiguration::Response& response);
  void publishMarkers(const ros::Publisher& publisher);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  void obstaclesCallback(const Obstacles::ConstPtr& msg);
  void cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& msg);
  // With mutex_ held, after the forward kinematics of the joint state at `stamp`: every obstacle
  // posed in the root frame at that time; obstacle_hold_ says why not (stale data, no transform).
  void placeObstacles(const ros::Time& stamp);
  // T_root<-frame at `stamp`: a model link's from this cycle's forward kinematics, else tf's.
  bool rootTransform(const std::string& frame, const ros::Time& stamp, Eigen::Isometry3d& transform, std::string& error);

  // First: destroyed last, after every subscription on it is shut down.
  std::shared_ptr<CycleQueue> cycle_queue_;
  std::shared_ptr<const KinematicModel> model_;
  RobotConfig config_;
  SelfDistanceDisplay params_;
  std::string root_frame_;
  ObstacleConfig obstacle_config_;
  std::shared_ptr<SharedTfBuffer> tf_;

  ros::Publisher distance_pub_;
  SubscribedTimer marker_timer_;  // sca/markers, while subscribed
  ros::Subscriber joint_state_sub_;
  ros::Subscriber obstacles_sub_;
  ros::Subscriber cloud_sub_;
  ros::ServiceServer check_service_;
  ros::Timer diagnostic_timer_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;

  std::mutex mutex_;  // guards everything below (the calculator has per-cycle scratch)
  std::unique_ptr<SelfDistanceCalculator> calculator_;
  std::unique_ptr<JointNameMap> joint_state_map_;
  std::unique_ptr<JointNameMap> service_map_;
  Eigen::VectorXd q_;
  KinematicState state_;
  SelfDistanceResult result_;  // of the latest joint state
  KinematicState service_state_;
  SelfDistanceResult service_result_;
  std::unique_ptr<SelfDistanceMarkers> markers_;
  ros::Time last_marker_time_;
  bool have_result_ = false;
  ros::Time result_stamp_;
  bool lockstep_ = false;
  SelfDistanceConstPtr last_published_;  // lockstep: sent again for a re-published joint state
  // Diagnostics since the last report.
  long cycles_ = 0;
  long refused_ = 0;
  double cycle_time_sum_ = 0.0;  // s
  double cycle_time_max_ = 0.0;  // s
  std::string last_refusal_;
  // Obstacles: the latest set in its own frame, the stamps that judge staleness.
  bool have_obstacles_ = false;
  std::string obstacle_frame_;
  ros::Time obstacle_stamp_;
  std::vector<PrimitiveObstacle> obstacles_local_;
  bool have_cloud_ = false;
  ros::Time cloud_stamp_;
  std::string obstacle_hold_;  // of the latest cycle
  long obstacle_messages_ = 0;
  long obstacle_errors_ = 0;
  std::string last_obstacle_error_;
  int cloud_voxels_ = 0;
  int cloud_self_points_ = 0;
};

SelfDistanceNodelet::~SelfDistanceNodelet()
{
  // Unloaded from a running manager (unload_nodelet): stop every callback source first.
  // Each shutdown waits for its callback in flight, so none runs while the members it uses are
  // destroyed (members go in reverse order of declaration, the state before the handles).
  diagnostic_timer_.stop();
  marker_timer_.shutdown();
  joint_state_sub_.shutdown();
  obstacles_sub_.shutdown();
  cloud_sub_.shutdown();
  check_service_.shutdown();
}

void SelfDistanceNodelet::onInit()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();

  // --- Parameters: the robot and the self_distance section, validated. ----------------------
  try
  {
    LoadedRobot robot = loadRobot(nh);
    model_ = robot.model;
    config_ = robot.config;
    double marker_rate_override = 0.0;
    readRateOverride(pnh, "marker_rate", marker_rate_override);
    pnh.param("lockstep", lockstep_, false);
    cycle_queue_ = acquireCycleQueue(pnh, "cycle_thread");
    params_ = parseSelfDistanceDisplay(robot.yaml, marker_rate_override);
    obstacle_config_ = parseObstacleConfig(robot.yaml, config_.zones);
    calculator_ = std::make_unique<SelfDistanceCalculator>(*model_, config_.capsules, config_.zones, obstacle_config_);
  }
  catch (const std::exception& e)
  {
    NODELET_FATAL("SelfDistanceNodelet: %s", e.what());
    throw;
  }
  root_frame_ = model_->linkName(model_->rootLink());
  joint_state_map_ = makeJointStateMap(*model_, config_.input_checks);
  service_map_ = std::make_unique<JointNameMap>(*model_);
  q_ = config_.rest_posture;
  state_ = model_->makeState();
  service_state_ = model_->makeState();
  result_ = calculator_->makeResult();
  service_result_ = calculator_->makeResult();
  markers_ = std::make_unique<SelfDistanceMarkers>(model_, config_.capsules, params_.style);

  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  diagnostics_->setHardwareID(root_frame_);
  diagnostics_->add("self distance", this, &SelfDistanceNodelet::diagnose);

  // --- Advertise. ------------------------------------------------------------------------------
  distance_pub_ = nh.advertise<SelfDistance>(names::kSelfDistance, names::kRecordedQueueSize);
  check_service_ = nh.advertiseService(names::kCheckConfiguration, &SelfDistanceNodelet::checkConfiguration, this);

  // --- Subscribe. ------------------------------------------------------------------------------
  joint_state_sub_ = cycleHandle(nh, cycle_queue_)
                         .subscribe(names::kJointStates, 1, &SelfDistanceNodelet::jointStateCallback, this,
                                    ros::TransportHints().tcpNoDelay());
  // Obstacles on the manager's threads (a cloud takes milliseconds to build): the cycle only
  // places the latest set.
  tf_ = SharedTfBuffer::acquire(nh);
  obstacles_sub_ = nh.subscribe(names::kObstacles, 1, &SelfDistanceNodelet::obstaclesCallback, this);
  cloud_sub_ = nh.subscribe(names::kObstacleCloud, 1, &SelfDistanceNodelet::cloudCallback, this);
  // Markers while subscribed, diagnostics at the updater's period; ros::Timer so that both
  // follow simulated time too.
  marker_timer_.advertise<visualization_msgs::MarkerArray>(
      nh, names::kMarkers, names::kLatestOnlyQueueSize, 1.0 / params_.marker_rate,
      [this](const ros::Publisher& publisher) { publishMarkers(publisher); });
  // Twice per period: the updater skips a call that comes before its period is up.
  diagnostic_timer_ = nh.createTimer(ros::Duration(0.5 * diagnostics_->getPeriod()),
                                     [this](const ros::TimerEvent&) { diagnostics_->update(); });
  NODELET_INFO("SelfDistanceNodelet: %zu segments, %zu checked pairs, zones warning %.3f yellow %.3f red %.3f m, "
               "markers <= %.1f Hz",
               config_.capsules.segments.size(), config_.capsules.pairs.size(), config_.zones.warning_zone,
               config_.zones.yellow_zone, config_.zones.red_zone, params_.marker_rate);
}

void SelfDistanceNodelet::jointStateCallback(const sensor_msgs::JointState::ConstPtr& msg)
{
  SelfDistancePtr out(new SelfDistance);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (lockstep_ && last_published_ && msg->header.stamp == last_published_->header.stamp)
    {
      distance_pub_.publish(last_published_);  // the lockstep protocol, not bad input
      return;
    }
    std::string error;
    if (!readJointState(*joint_state_map_, *msg, config_.input_checks, ros::Time::now().toSec(), q_, error))
    {
      ++refused_;
      last_refusal_ = error;
      SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s", names::kJointStates, error.c_str());
      return;
    }
    const auto start = std::chrono::steady_clock::now();
    model_->forwardKinematics(q_, state_);
    placeObstacles(msg->header.stamp);
    calculator_->compute(state_, result_);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++cycles_;
    cycle_time_sum_ += elapsed;
    cycle_time_max_ = std::max(cycle_time_max_, elapsed);
    have_result_ = true;
    result_stamp_ = msg->header.stamp;

    toSelfDistanceMsg(*model_, result_, *out);
    out->obstacle_hold = obstacle_hold_;
    toJointStateMsg(*model_, q_, out->joint_state);
    out->header.stamp = msg->header.stamp;
    out->header.frame_id = root_frame_;
    out->joint_state.header = out->header;
    if (lockstep_)
      last_published_ = out;  // complete: it is never changed after this
  }
  const SelfDistanceConstPtr published(out);
  publish_hook::published(names::kSelfDistance, published);  // zero-copy evidence, when scripts/bench is on
  distance_pub_.publish(published);
}

bool SelfDistanceNodelet::checkConfiguration(CheckConfiguration::Request& request,
                                             CheckConfiguration::Response& response)
{
  std::lock_guard<std::mutex> lock(mutex_);
  Eigen::VectorXd q = config_.rest_posture;
  std::string error;
  if (!service_map_->read(request.joint_state.name, request.joint_state.position, q, error))
  {
    response.success = false;
    response.message = error;
    response.min_distance = std::numeric_limits<double>::quiet_NaN();
    return true;  // the call worked; the configuration is what is refused
  }
  model_->forwardKinematics(q, service_state_);
  calculator_->compute(service_state_, service_result_);
  const PairDistance& minimum = service_result_.minimum;
  response.success = true;
  response.min_distance = minimum.distance;
  response.zone = static_cast<std::uint8_t>(service_result_.zone);
  response.link_a = minimum.link_a >= 0 ? model_->linkName(minimum.link_a) : std::string();
  response.link_b = minimum.link_b >= 0 ? model_->linkName(minimum.link_b) : std::string();
  response.message = std::string(zoneName(service_result_.zone)) +
                     (minimum.pair >= 0 ? ": " + response.link_a + " - " + response.link_b : std::string(": no pairs"));
  return true;
}

void SelfDistanceNodelet::publishMarkers(const ros::Publisher& publisher)
{
  visualization_msgs::MarkerArrayPtr markers(new visualization_msgs::MarkerArray);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Only for a new result, so the rate is also bounded by the joint states.
    if (!have_result_ || result_stamp_ == last_marker_time_)
      return;
    last_marker_time_ = result_stamp_;
    std::vector<PrimitiveObstacle> obstacles;
    for (std::size_t i = 0; i < calculator_->obstacleCount(); ++i)
      obstacles.push_back(calculator_->obstacle(i));
    markers_->build(result_, calculator_->zones(), calculator_->obstacleZones(), obstacles,
                    calculator_->obstacleCloud().get(), result_stamp_, *markers);
  }
  publisher.publish(visualization_msgs::MarkerArrayConstPtr(markers));
}

void SelfDistanceNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!have_result_)
  {
    status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "no joint state computed yet (%ld refused)", refused_);
  }
  else
  {
    const Zone zone = result_.zone;
    const unsigned char level = zone == Zone::Red      ? diagnostic_msgs::DiagnosticStatus::ERROR
                                : zone == Zone::Yellow ? diagnostic_msgs::DiagnosticStatus::WARN
                                                       : diagnostic_msgs::DiagnosticStatus::OK;
    status.summaryf(level, "zone %s, minimum %.4f m", zoneName(zone), result_.minimum.distance);
    if (refused_ > 0)
      status.mergeSummaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%ld joint states refused", refused_);
  }
  status.add("cycles since last report", cycles_);
  status.add("cycle time mean (us)", cycles_ > 0 ? 1e6 * cycle_time_sum_ / static_cast<double>(cycles_) : 0.0);
  status.add("cycle time max (us)", 1e6 * cycle_time_max_);
  status.add("pairs checked", config_.capsules.pairs.size());
  status.add("pairs evaluated coarse", result_.coarse_evaluations);
  status.add("fine narrow-phase calls", result_.fine_evaluations);
  status.add("pairs inside the warning zone", result_.pairs.size());
  status.add("minimum distance (m)", result_.minimum.distance);
  status.add("zone", zoneName(result_.zone));
  if (result_.minimum.pair >= 0)
    status.add("minimum pair", model_->linkName(result_.minimum.link_a) + " - " + model_->linkName(result_.minimum.link_b));
  status.add("joint states refused", refused_);
  if (!last_refusal_.empty())
    status.add("last refusal", last_refusal_);
  if (!obstacle_hold_.empty())
    status.mergeSummaryf(diagnostic_msgs::DiagnosticStatus::ERROR, "obstacle hold: %s", obstacle_hold_.c_str());
  status.add("obstacle data", !have_obstacles_ && !have_cloud_ ? std::string("none received")
                                                                : obstacle_hold_.empty() ? std::string("valid")
                                                                                         : obstacle_hold_);
  status.add("obstacles", calculator_->obstacleCount());
  status.add("obstacles frame", obstacle_frame_);
  status.add("obstacle messages", obstacle_messages_);
  status.add("obstacle narrow-phase calls", result_.obstacle_evaluations);
  status.add("obstacle minimum distance (m)", result_.obstacle_minimum.distance);
  status.add("cloud voxels", cloud_voxels_);
  status.add("cloud points on the robot (dropped)", cloud_self_points_);
  status.add("obstacle errors", obstacle_errors_);
  if (!last_obstacle_error_.empty())
  {
    status.add("last obstacle error", last_obstacle_error_);
    status.mergeSummaryf(diagnostic_msgs::DiagnosticStatus::WARN, "obstacle input refused: %s",
                         last_obstacle_error_.c_str());
  }
  obstacle_errors_ = 0;
  last_obstacle_error_.clear();
  cycles_ = 0;
  refused_ = 0;
  cycle_time_sum_ = 0.0;
  cycle_time_max_ = 0.0;
}

bool SelfDistanceNodelet::rootTransform(const std::string& frame, const ros::Time& stamp, Eigen::Isometry3d& transform,
                                        std::string& error)
{
  const int link = model_->linkIndex(frame);
  if (link >= 0)
  {
    // The root is fixed in the world (the walking DOFs are joints below it), so a link's pose at
    // this joint state is the forward kinematics just computed, exact at the stamp.
    transform = state_.link_poses[static_cast<std::size_t>(link)];
    return true;
  }
  return lookupRootTransform(tf_->buffer(), root_frame_, frame, stamp, obstacle_config_.transform_tolerance, transform,
                             error);
}

void SelfDistanceNodelet::placeObstacles(const ros::Time& stamp)
{
  obstacle_hold_.clear();
  const auto stale = [&](const char* topic, const ros::Time& since, double timeout, const char* key) {
    const double age = (stamp - since).toSec();
    if (timeout > 0.0 && age > timeout)
    {
      obstacle_hold_ = std::string(topic) + ": stale, the latest is " + formatNumber(age) +
                       " s older than the joint state, more than " + key + " " + formatNumber(timeout) + " s";
      return true;
    }
    return false;
  };
  if (have_obstacles_ && !stale(names::kObstacles, obstacle_stamp_, obstacle_config_.timeout, "obstacles.timeout") &&
      !obstacles_local_.empty())
  {
    Eigen::Isometry3d transform;
    std::string error;
    if (rootTransform(obstacle_frame_, stamp, transform, error))
    {
      for (std::size_t i = 0; i < obstacles_local_.size(); ++i)
        calculator_->setObstaclePose(i, transform * obstacles_local_[i].pose);
    }
    else
    {
      obstacle_hold_ = std::string(names::kObstacles) + ": header.frame_id '" + obstacle_frame_ +
                       "' cannot be placed at the joint state: " + error;
    }
  }
  if (obstacle_hold_.empty() && have_cloud_)
    stale(names::kObstacleCloud, cloud_stamp_, obstacle_config_.cloud_timeout, "obstacles.cloud.timeout");
  if (!obstacle_hold_.empty())
    SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s (the avoidance holds)", obstacle_hold_.c_str());
}

void SelfDistanceNodelet::obstaclesCallback(const Obstacles::ConstPtr& msg)
{
  std::vector<PrimitiveObstacle> obstacles;
  std::vector<std::string> errors;
  std::string error;
  const bool read = readObstaclesMsg(*msg, obstacle_config_.max_count, obstacles, errors, error);
  const std::string& frame = msg->header.frame_id;
  // A frame tf does not know (yet) is not refused: a latched scene may come before its frame;
  // placeObstacles holds, naming header.frame_id, until the frame can be placed.
  std::lock_guard<std::mutex> lock(mutex_);
  ++obstacle_messages_;
  const bool accepted = read && error.empty();
  if (!accepted)
  {
    // Refused whole: the previous set stays (and keeps ageing towards obstacles.timeout).
    ++obstacle_errors_;
    last_obstacle_error_ = error;
    SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s; the previous set is kept", names::kObstacles,
                      error.c_str());
    return;
  }
  for (const std::string& e : errors)
  {
    ++obstacle_errors_;
    last_obstacle_error_ = e;
    SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s: %s; that obstacle is left out, the rest kept",
                      names::kObstacles, e.c_str());
  }
  calculator_->setObstacles(obstacles);  // root-frame poses are set at each joint state
  obstacles_local_ = std::move(obstacles);
  obstacle_frame_ = frame;
  obstacle_stamp_ = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;
  // An empty message clears the set, and nothing is then expected (as before the first one).
  have_obstacles_ = !msg->obstacles.empty();
  // Until the next joint state places them (for the markers and check_configuration).
  Eigen::Isometry3d transform;
  std::string unused;
  if (frame != root_frame_ && rootTransform(frame, ros::Time(0), transform, unused))
    for (std::size_t i = 0; i < obstacles_local_.size(); ++i)
      calculator_->setObstaclePose(i, transform * obstacles_local_[i].pose);
}

void SelfDistanceNodelet::cloudCallback(const sensor_msgs::PointCloud2::ConstPtr& msg)
{
  std::vector<Eigen::Vector3d> points;
  std::string error;
  const ros::Time stamp = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;
  bool ok = readPointCloud(*msg, points, error);
  KinematicState state;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // The posture for the self filter: the latest joint state's; none yet, no cloud (it would
    // filter against a posture that is not the robot's).
    if (ok && !have_result_)
    {
      ok = false;
      error = "no joint state computed yet (the self filter needs the posture)";
    }
    state = state_;
    // tf at the cloud's stamp, also for a camera on a link of the robot (robot_state_publisher's
    // transforms): the posture when the points were taken, not the latest.
    if (ok && msg->header.frame_id != root_frame_)
      ok = lookupRootTransform(tf_->buffer(), root_frame_, msg->header.frame_id, stamp,
                               obstacle_config_.transform_tolerance, transform, error);
    if (!ok)
    {
      ++obstacle_errors_;
      last_obstacle_error_ = std::string(names::kObstacleCloud) + ": " + error;
      SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s; the previous cloud is kept",
                        names::kObstacleCloud, error.c_str());
      return;
    }
  }
  // Into the root frame, which is fixed in the world: the cloud stays where it was seen.
  for (Eigen::Vector3d& point : points)
    point = transform * point;
  auto cloud = std::make_shared<const ObstacleCloud>(points, state, config_.capsules, obstacle_config_);
  std::lock_guard<std::mutex> lock(mutex_);
  cloud_voxels_ = static_cast<int>(cloud->voxels().size());
  cloud_self_points_ = cloud->selfPoints();
  calculator_->setObstacleCloud(cloud->voxels().empty() ? nullptr : cloud);
  cloud_stamp_ = stamp;
  // A cloud of no points at all clears it, and nothing is then expected (as before the first);
  // a camera that sees nothing in range still sends its points (out of range, or not finite).
  have_cloud_ = !points.empty();
}

}  // namespace self_collision_avoidance

PLUGINLIB_EXPORT_CLASS(self_collision_avoidance::SelfDistanceNodelet, nodelet::Nodelet)
