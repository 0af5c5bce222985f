// Shared by the avoidance rostests (avoidance_fig6, avoidance_fig5b, avoidance_red_zone): the
// pipeline's topics seen from a test node. Wrist positions are computed here from the published
// joint states with the core's forward kinematics (no tf lag).
#pragma once

#include <self_collision_avoidance/AvoidanceState.h>
#include <self_collision_avoidance/ResetEmergencyStop.h>
#include <self_collision_avoidance/TaskIntervals.h>
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/task_interval.h>

#include <dynamic_reconfigure/BoolParameter.h>
#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/DoubleParameter.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <geometry_msgs/PointStamped.h>
#include <gtest/gtest.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Empty.h>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
namespace test
{
constexpr double kReachTolerance = 1e-3;  // m: reached within 1 mm
constexpr double kSettleSpeed = 1e-4;     // m/s: settled at a velocity < 1e-4 m/s

// A case of config/demo_cases.yaml (the paper's scripted cases).
struct DemoCase
{
  std::string effector;
  Eigen::Vector3d target;  // in the frame `feet`
};

inline DemoCase demoCase(const std::string& name)
{
  const YAML::Node cases = YAML::LoadFile(std::string(SCA_SOURCE_DIR) + "/config/demo_cases.yaml")["cases"];
  for (const YAML::Node& c : cases)
    if (c["name"].as<std::string>() == name)
    {
      const std::vector<double> t = c["target"].as<std::vector<double>>();
      return {c["effector"].as<std::string>(), Eigen::Vector3d(t.at(0), t.at(1), t.at(2))};
    }
  throw std::runtime_error("config/demo_cases.yaml: no case " + name);
}

// The main() of a gtest node over the pipeline: the tests run while `threads` spinner threads
// serve the subscriptions.
inline int runPipelineTests(int argc, char** argv, const char* node_name, int threads = 2)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, node_name);
  ros::AsyncSpinner spinner(threads);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}

// The nodes publishing each topic (resolved names), from the master: where the pipeline runs.
inline std::map<std::string, std::set<std::string>> topicPublishers()
{
  std::map<std::string, std::set<std::string>> out;
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, true))
    return out;
  XmlRpc::XmlRpcValue& pubs = payload[0];
  for (int i = 0; i < pubs.size(); ++i)
    for (int j = 0; j < pubs[i][1].size(); ++j)
      out[static_cast<std::string>(pubs[i][0])].insert(static_cast<std::string>(pubs[i][1][j]));
  return out;
}

class AvoidanceHarness
{
public:
  // subscribe_joint_states: false when the test itself is the simulator.
  explicit AvoidanceHarness(bool subscribe_joint_states = true)
  {
    LoadedRobot robot = loadRobot(nh_);
    model_ = robot.model;
    config_ = robot.config;
    state_ = model_->makeState();
    map_ = std::make_unique<JointNameMap>(*model_);
    q_ = config_.rest_posture;
    for (const Effector& e : config_.effectors)
    {
      target_pubs_.push_back(nh_.advertise<geometry_msgs::PointStamped>(e.name + "/" + names::kTargetSuffix, 1, true));
      clear_pubs_.push_back(nh_.advertise<std_msgs::Empty>(e.name + "/" + names::kClearTargetSuffix, 1, true));
    }
    if (subscribe_joint_states)
      joint_states_sub_ = nh_.subscribe(names::kJointStates, 100, &AvoidanceHarness::jointStateCallback, this,
                                        ros::TransportHints().tcpNoDelay());
    state_sub_ = nh_.subscribe(names::kAvoidanceState, 1000, &AvoidanceHarness::stateCallback, this,
                               ros::TransportHints().tcpNoDelay());
    intervals_sub_ = nh_.subscribe(names::kTaskIntervals, 10, &AvoidanceHarness::intervalsCallback, this);
    stop_sub_ = nh_.subscribe(names::kEmergencyStop, 10, &AvoidanceHarness::stopCallback, this);
  }

  ros::NodeHandle& nh() { return nh_; }
  const KinematicModel& model() const { return *model_; }
  const RobotConfig& config() const { return config_; }
  int effector(const std::string& name) const
  {
    for (std::size_t e = 0; e < config_.effectors.size(); ++e)
      if (config_.effectors[e].name == name)
        return static_cast<int>(e);
    return -1;
  }

  void publishTarget(int effector, const Eigen::Vector3d& target)
  {
    geometry_msgs::PointStamped msg;
    msg.header.stamp = ros::Time::now();
    msg.header.frame_id = model_->linkName(model_->rootLink());
    msg.point = toPointMsg(target);
    target_pubs_[static_cast<std::size_t>(effector)].publish(msg);
  }

  // `relative` given in the frame of link `frame` as it is at the last joint state (e.g. the
  // feet, which move when the robot walks); published in the root frame. Returns the target in
  // the root frame.
  Eigen::Vector3d publishTargetIn(int effector, const std::string& frame, const Eigen::Vector3d& relative)
  {
    Eigen::Vector3d target;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      model_->forwardKinematics(q_, state_);
      target = state_.link_poses[model_->linkIndex(frame)] * relative;
    }
    publishTarget(effector, target);
    return target;
  }

  // `relative` in the frame of link `frame` at the last joint state, in the root frame.
  Eigen::Vector3d inFrame(const std::string& frame, const Eigen::Vector3d& relative)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    model_->forwardKinematics(q_, state_);
    return state_.link_poses[model_->linkIndex(frame)] * relative;
  }

  void clearTarget(int effector) { clear_pubs_[static_cast<std::size_t>(effector)].publish(std_msgs::Empty()); }

  // The largest joint speed (rad/s or m/s) over the last `window` s of joint states.
  double jointSpeed(double window)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (history_.size() < 2 || (history_.back().first - history_.front().first).toSec() < window)
      return std::numeric_limits<double>::infinity();
    for (auto it = history_.rbegin(); it != history_.rend(); ++it)
    {
      const double dt = (history_.back().first - it->first).toSec();
      if (dt >= window)
        return (history_.back().second - it->second).cwiseAbs().maxCoeff() / dt;
    }
    return std::numeric_limits<double>::infinity();
  }

  // Waits (spinning in the background) until `done` holds or `timeout` s pass.
  bool waitFor(const std::function<bool()>& done, double timeout)
  {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::ok() && ros::WallTime::now() < end)
    {
      if (done())
        return true;
      ros::WallDuration(0.005).sleep();
    }
    return done();
  }

  bool haveJointState()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return have_joint_state_;
  }
  bool haveState()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return have_state_;
  }
  Eigen::VectorXd q()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return q_;
  }
  // The wrist of `effector` at the last joint state, root frame.
  Eigen::Vector3d wrist(int effector)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    model_->forwardKinematics(q_, state_);
    return state_.link_poses[config_.effectors[static_cast<std::size_t>(effector)].link_index].translation();
  }
  // The wrist `window` s ago (from the joint-state history), for the speed.
  double wristSpeed(int effector, double window)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (history_.size() < 2 || (history_.back().first - history_.front().first).toSec() < window)
      return std::numeric_limits<double>::infinity();
    const ros::Time now = history_.back().first;
    const Eigen::VectorXd* past = nullptr;
    double dt = 0.0;
    for (auto it = history_.rbegin(); it != history_.rend(); ++it)
    {
      dt = (now - it->first).toSec();
      past = &it->second;
      if (dt >= window)
        break;
    }
    const int link = config_.effectors[static_cast<std::size_t>(effector)].link_index;
    model_->forwardKinematics(*past, state_);
    const Eigen::Vector3d before = state_.link_poses[link].translation();
    model_->forwardKinematics(history_.back().second, state_);
    return (state_.link_poses[link].translation() - before).norm() / dt;
  }

  AvoidanceState lastState()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_state_;
  }
  // Minimum distance and stop seen on avoidance_state since the last resetTracking().
  void resetTracking()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    min_distance_ = std::numeric_limits<double>::infinity();
    stop_seen_ = false;
    states_seen_ = 0;
  }
  double trackedMinDistance()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return min_distance_;
  }
  bool trackedStop()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return stop_seen_;
  }
  int statesSeen()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return states_seen_;
  }
  // The avoidance_state messages received of the cycles computed at joint states stamped
  // `stamp` or later, in the order received. Not necessarily one per joint state: every nodelet
  // subscribes with a queue of one (README "Using it"), so on a loaded machine a cycle computes
  // at a later joint state and skips the ones between.
  std::vector<AvoidanceState> statesFrom(const ros::Time& stamp)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<AvoidanceState> out;
    for (const AvoidanceState& s : recent_states_)
      if (s.header.stamp >= stamp)
        out.push_back(s);
    return out;
  }
  bool emergencyStop()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return emergency_stop_;
  }
  bool haveIntervals()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return have_intervals_;
  }
  // The task interval of `effector` (last task_intervals) and its commanded target.
  TaskInterval interval(int effector, Eigen::Vector3d* commanded = nullptr)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    TaskInterval interval;
    for (const EffectorTaskInterval& m : last_intervals_.intervals)
      if (m.effector == config_.effectors[static_cast<std::size_t>(effector)].name)
      {
        interval.lower = toEigen(m.lower);
        interval.upper = toEigen(m.upper);
        interval.displacement = toEigen(m.displacement);
        if (commanded)
          *commanded = commandedTarget(toEigen(m.target), interval);
      }
    return interval;
  }

  // dynamic_reconfigure of the avoidance: enabled on/off; true when accepted as asked.
  bool setEnabled(bool enabled)
  {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::BoolParameter p;
    p.name = "enabled";
    p.value = enabled;
    srv.request.config.bools.push_back(p);
    if (!ros::service::waitForService("collision_avoidance/set_parameters", ros::Duration(10.0)) ||
        !ros::service::call("collision_avoidance/set_parameters", srv))
      return false;
    for (const dynamic_reconfigure::BoolParameter& b : srv.response.config.bools)
      if (b.name == "enabled")
        return b.value == enabled;
    return false;
  }

  // dynamic_reconfigure of a double; returns the value in force afterwards (NaN on failure).
  double setDouble(const std::string& name, double value)
  {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
    if (!ros::service::waitForService("collision_avoidance/set_parameters", ros::Duration(10.0)) ||
        !ros::service::call("collision_avoidance/set_parameters", srv))
      return std::numeric_limits<double>::quiet_NaN();
    for (const dynamic_reconfigure::DoubleParameter& d : srv.response.config.doubles)
      if (d.name == name)
        return d.value;
    return std::numeric_limits<double>::quiet_NaN();
  }

  bool reset(bool force, const std::string& reason, ResetEmergencyStop::Response& response)
  {
    ResetEmergencyStop srv;
    srv.request.force = force;
    srv.request.reason = reason;
    if (!ros::service::waitForService(names::kResetEmergencyStop, ros::Duration(10.0)) ||
        !ros::service::call(names::kResetEmergencyStop, srv))
      return false;
    response = srv.response;
    return true;
  }

private:
  void jointStateCallback(const sensor_msgs::JointState::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string error;
    if (!map_->read(msg->name, msg->position, q_, error))
      return;
    have_joint_state_ = true;
    history_.emplace_back(msg->header.stamp, q_);
    while (history_.size() > 2 && (history_.back().first - history_.front().first).toSec() > 3.0)
      history_.pop_front();
  }
  void stateCallback(const AvoidanceState::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_state_ = *msg;
    have_state_ = true;
    ++states_seen_;
    min_distance_ = std::min(min_distance_, msg->min_distance);
    stop_seen_ = stop_seen_ || msg->emergency_stop;
    recent_states_.push_back(*msg);
    if (recent_states_.size() > 2000)
      recent_states_.pop_front();
  }
  void intervalsCallback(const TaskIntervals::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_intervals_ = *msg;
    have_intervals_ = true;
  }
  void stopCallback(const std_msgs::Bool::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    emergency_stop_ = msg->data;
  }

  ros::NodeHandle nh_;
  std::shared_ptr<const KinematicModel> model_;
  RobotConfig config_;
  std::vector<ros::Publisher> target_pubs_, clear_pubs_;
  ros::Subscriber joint_states_sub_, state_sub_, intervals_sub_, stop_sub_;

  std::mutex mutex_;
  std::unique_ptr<JointNameMap> map_;
  KinematicState state_;
  Eigen::VectorXd q_;
  bool have_joint_state_ = false;
  std::deque<std::pair<ros::Time, Eigen::VectorXd>> history_;
  AvoidanceState last_state_;
  bool have_state_ = false;
  std::deque<AvoidanceState> recent_states_;
  double min_distance_ = std::numeric_limits<double>::infinity();
  bool stop_seen_ = false;
  int states_seen_ = 0;
  TaskIntervals last_intervals_;
  bool have_intervals_ = false;
  bool emergency_stop_ = false;
};

// A harness that lives until the process ends (the spinner threads may still call back into it
// at exit); `up`: the pipeline published joint states and avoidance states within `timeout` s.
inline AvoidanceHarness& pipelineHarness(bool& up, double timeout = 60.0)
{
  AvoidanceHarness& harness = *new AvoidanceHarness();
  up = harness.waitFor([&] { return harness.haveJointState() && harness.haveState(); }, timeout);
  return harness;
}

}  // namespace test
}  // namespace self_collision_avoidance
