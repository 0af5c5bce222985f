// KinematicSimNodelet: the robot without hardware. A thin adapter over KinematicSim
// (simulation/kinematic_sim.h): integrates joint_command and publishes joint_states at
// simulation.rate, from a loop of its own as a robot's driver does (on a timer under simulated
// time) or in lockstep with the pipeline (lockstep.h). Topics and parameters: docs/ros_api.md.
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/simulation/kinematic_sim.h>
#include <self_collision_avoidance/lockstep.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/cycle_queue.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/ros/wall_throttle.h>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace self_collision_avoidance
{
namespace
{
constexpr double kWarningPeriod = 5.0;  // s, wall clock: lockstep warnings at most this often (logging only)
}  // namespace

class KinematicSimNodelet : public nodelet::Nodelet
{
public:
  ~KinematicSimNodelet() override;

private:
  void onInit() override;
  void commandCallback(const sensor_msgs::JointState::ConstPtr& msg);
  void emergencyStopCallback(const std_msgs::Bool::ConstPtr& msg);
  void timerCallback(const ros::TimerEvent& event);
  void publishBaseTransform(const ros::Time& now);
  // Steps the simulator to `now` and publishes the joint states stamped `now` (mutex_ held).
  void stepAndPublish(const ros::Time& now);
  void publishJointStates(const ros::Time& stamp);  // mutex_ held
  void lockstepLoop();
  // Real time: steps at the rate on the wall clock, one wake-up per step (a ros::Timer costs
  // three hand-offs between threads per step: timer, callback queue manager, worker).
  void realtimeLoop(double rate);

  // First: destroyed last, after every subscription on it is shut down.
  std::shared_ptr<CycleQueue> cycle_queue_;
  std::shared_ptr<const KinematicModel> model_;
  ros::Publisher joint_states_pub_;
  ros::Publisher display_pub_;  // ~display_rate > 0 only
  double display_period_ = 0.0;  // s; 0: no display copy
  ros::Time last_display_;
  ros::Subscriber command_sub_;
  static constexpr double kBaseTfPeriod = 0.02;  // s
  tf2_ros::TransformBroadcaster base_tf_;
  ros::Time last_base_tf_;
  KinematicState base_state_;
  ros::Subscriber emergency_stop_sub_;
  ros::Timer timer_;

  std::unique_ptr<JointNameMap> command_map_;  // used by the command callback only
  Eigen::VectorXd command_q_;

  std::mutex mutex_;  // guards the simulator and the lockstep clock
  std::unique_ptr<KinematicSim> sim_;
  SimStatus last_status_ = SimStatus::NoCommand;

  // Lockstep mode.
  bool lockstep_ = false;
  ros::Publisher clock_pub_;
  std::unique_ptr<LockstepClock> clock_;
  Eigen::VectorXd lockstep_command_;  // the command of the current step
  std::condition_variable command_arrived_;
  std::atomic<bool> running_{ false };
  std::thread lockstep_thread_;
  std::thread realtime_thread_;
};

KinematicSimNodelet::~KinematicSimNodelet()
{
  // Unloaded from a running manager (unload_nodelet): stop every callback source first.
  // Each shutdown waits for its callback in flight, so none runs while the members it uses are
  // destroyed (members go in reverse order of declaration, the state before the handles).
  timer_.stop();
  command_sub_.shutdown();
  emergency_stop_sub_.shutdown();
  running_ = false;
  command_arrived_.notify_all();
  if (lockstep_thread_.joinable())
    lockstep_thread_.join();
  if (realtime_thread_.joinable())
    realtime_thread_.join();
}

void KinematicSimNodelet::onInit()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  KinematicSimConfig config;
  try
  {
    LoadedRobot robot = loadRobot(nh);
    model_ = robot.model;
    const YAML::Node& root = robot.yaml;
    config = parseKinematicSimConfig(root["simulation"], names::kConfigParam + std::string(".simulation"));
    readRateOverride(pnh, names::kControlRateParam, config.rate);
    cycle_queue_ = acquireCycleQueue(pnh, "cycle_thread");
    Eigen::VectorXd initial = robot.config.rest_posture;
    XmlRpc::XmlRpcValue posture;
    if (pnh.getParam("initial_posture", posture))
      initial = parsePosture(toYaml(posture), *model_, initial, pnh.resolveName("initial_posture"));
    sim_ = std::make_unique<KinematicSim>(model_, config, initial);
    base_state_ = model_->makeState();
    // joint_command names the commanded DOFs only; the others hold where they are.
    command_map_ = std::make_unique<JointNameMap>(
        *model_, parseCommandedJoints(root["motion_control"], names::kConfigParam + std::string(".motion_control"), *model_));
  }
  catch (const std::exception& e)
  {
    NODELET_FATAL("KinematicSimNodelet: %s", e.what());
    throw;
  }
  command_q_ = sim_->positions();
  lockstep_command_ = command_q_;
  pnh.param("lockstep", lockstep_, false);
  if (lockstep_ && !ros::Time::isSimTime())
  {
    NODELET_FATAL("KinematicSimNodelet: %s is true but /use_sim_time is not: lockstep drives simulated time",
                  pnh.resolveName("lockstep").c_str());
    throw std::runtime_error("lockstep without /use_sim_time");
  }

  joint_states_pub_ = nh.advertise<sensor_msgs::JointState>(names::kJointStates, names::kRecordedQueueSize);
  double display_rate = 0.0;
  try
  {
    if (readRateOverride(pnh, "display_rate", display_rate))
      display_period_ = 1.0 / display_rate;
  }
  catch (const std::exception& e)
  {
    NODELET_FATAL("KinematicSimNodelet: %s", e.what());
    throw;
  }
  if (display_period_ > 0.0)
    display_pub_ = nh.advertise<sensor_msgs::JointState>(names::kDisplayJointStates, names::kLatestOnlyQueueSize);
  if (lockstep_)
  {
    // One period in whole nanoseconds; the clock starts one period after zero (a zero time
    // means "no time yet" to roscpp).
    const auto period = static_cast<std::int64_t>(std::llround(1e9 / config.rate));
    clock_ = std::make_unique<LockstepClock>(period, period);
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 1);
    running_ = true;
    lockstep_thread_ = std::thread([this] { lockstepLoop(); });
  }
  else if (ros::Time::isSimTime())
  {
    // Simulated time from elsewhere (a bag's /clock): the timer follows it.
    timer_ =
        nh.createTimer(ros::Duration(1.0 / config.rate), [this](const ros::TimerEvent& ev) { timerCallback(ev); });
  }
  else
  {
    running_ = true;
    const double rate = config.rate;
    realtime_thread_ = std::thread([this, rate] { realtimeLoop(rate); });
  }
  // Last: the command callback uses the lockstep clock.
  command_sub_ = cycleHandle(nh, cycle_queue_)
                     .subscribe(names::kJointCommand, 1, &KinematicSimNodelet::commandCallback, this,
                                ros::TransportHints().tcpNoDelay());
  emergency_stop_sub_ = nh.subscribe(names::kEmergencyStop, 1, &KinematicSimNodelet::emergencyStopCallback, this);
  NODELET_INFO("KinematicSimNodelet: %d DOF at %.0f Hz, command timeout %.3f s, %s", model_->dofCount(), config.rate,
               config.command_timeout,
               lockstep_ ? "lockstep (simulated time on /clock, one period per command)"
                         : (ros::Time::isSimTime() ? "on a timer of simulated time" : "real time, a loop of its own"));
}

void KinematicSimNodelet::commandCallback(const sensor_msgs::JointState::ConstPtr& msg)
{
  std::string error;
  if (!command_map_->read(msg->name, msg->position, command_q_, error))
  {
    SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s (the joints keep the previous command)",
        names::kJointCommand, error.c_str());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (lockstep_)
  {
    // Only the command of the current step counts; it is integrated by the lockstep thread.
    if (clock_->offer(static_cast<std::int64_t>(msg->header.stamp.toNSec())))
    {
      lockstep_command_ = command_q_;
      command_arrived_.notify_all();
    }
    return;
  }
  if (!sim_->setCommand(command_q_, ros::Time::now().toSec(), error))
    SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s", names::kJointCommand, error.c_str());
}

void KinematicSimNodelet::emergencyStopCallback(const std_msgs::Bool::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  sim_->setEmergencyStop(msg->data);
}

void KinematicSimNodelet::timerCallback(const ros::TimerEvent&)
{
  std::lock_guard<std::mutex> lock(mutex_);
  stepAndPublish(ros::Time::now());
}

void KinematicSimNodelet::realtimeLoop(double rate)
{
  // Absolute deadlines on the steady clock, so that the period does not drift with the work. A
  // step that ends more than a period past the next deadline re-anchors there (no burst of
  // catch-up steps, as a driver would).
  const std::chrono::nanoseconds period(static_cast<std::int64_t>(std::llround(1e9 / rate)));
  auto next = std::chrono::steady_clock::now() + period;
  while (running_ && ros::ok())
  {
    std::this_thread::sleep_until(next);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!running_)
        break;
      stepAndPublish(ros::Time::now());
    }
    next += period;
    const auto now = std::chrono::steady_clock::now();
    if (now > next + period)
      next = now + period;
  }
}

void KinematicSimNodelet::lockstepLoop()
{
  const auto grace = std::chrono::duration<double>(sim_->config().lockstep_grace);
  std::unique_lock<std::mutex> lock(mutex_);
  ros::Time now;
  now.fromNSec(static_cast<std::uint64_t>(clock_->now()));
  sim_->step(now.toSec());  // starts the simulator's clock
  rosgraph_msgs::ClockPtr clock(new rosgraph_msgs::Clock);
  clock->clock = now;
  clock_pub_.publish(rosgraph_msgs::ClockConstPtr(clock));
  publishJointStates(now);
  long republished = 0;
  while (running_ && ros::ok())
  {
    if (!command_arrived_.wait_for(lock, grace, [this] { return !running_ || clock_->commandArrived(); }))
    {
      // A lost message or a pipeline that is not up yet: never wait forever. Throttled on the
      // wall clock (simulated time stands still meanwhile).
      ++republished;
      SCA_WALL_THROTTLE(NODELET_WARN, kWarningPeriod,
                        "lockstep: no %s stamped %.3f within %.3f s (wall clock): re-publishing %s (%ld times so far)",
                        names::kJointCommand, now.toSec(), grace.count(), names::kJointStates, republished);
      // /clock too: a process whose clock subscription connected after the step's /clock
      // (a pipeline starting up) has no time until it comes again.
      clock_pub_.publish(rosgraph_msgs::ClockConstPtr(clock));
      publishJointStates(now);
      continue;
    }
    if (!running_)
      break;
    std::string error;
    if (!sim_->setCommand(lockstep_command_, now.toSec(), error))
      SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s", names::kJointCommand, error.c_str());
    clock_->advance();
    now.fromNSec(static_cast<std::uint64_t>(clock_->now()));
    clock.reset(new rosgraph_msgs::Clock);
    clock->clock = now;
    clock_pub_.publish(rosgraph_msgs::ClockConstPtr(clock));
    stepAndPublish(now);
  }
}

void KinematicSimNodelet::stepAndPublish(const ros::Time& now)
{
  sim_->step(now.toSec());
  publishJointStates(now);
}

void KinematicSimNodelet::publishJointStates(const ros::Time& now)
{
  sensor_msgs::JointStatePtr msg(new sensor_msgs::JointState);
  {
    const SimStatus status = sim_->status();
    if (status != last_status_)
    {
      if (status == SimStatus::CommandTimedOut)
        NODELET_WARN("%s: no command for longer than %.3f s: the joints hold", names::kJointCommand,
                     sim_->config().command_timeout);
      else if (status == SimStatus::EmergencyStop)
        NODELET_WARN("emergency stop: the joints hold");
      else if (status == SimStatus::Following)
        NODELET_INFO("following %s", names::kJointCommand);
      last_status_ = status;
    }
    toJointStateMsg(*model_, sim_->positions(), sim_->velocities(), *msg);
  }
  msg->header.stamp = now;
  const sensor_msgs::JointStateConstPtr published(msg);
  joint_states_pub_.publish(published);
  if (display_period_ > 0.0 && (now < last_display_ || (now - last_display_).toSec() >= display_period_))
  {
    last_display_ = now;
    display_pub_.publish(published);  // the same message, no copy
  }
  publishBaseTransform(now);
}

// A floating base: robot_state_publisher knows only the URDF, so the simulator publishes the
// virtual planar base, frame -> URDF root, at robot_state_publisher's default rate.
void KinematicSimNodelet::publishBaseTransform(const ros::Time& now)
{
  if (!model_->planarBase() || (now >= last_base_tf_ && now - last_base_tf_ < ros::Duration(kBaseTfPeriod)))
    return;
  last_base_tf_ = now;
  model_->forwardKinematics(sim_->positions(), base_state_);
  geometry_msgs::TransformStamped tf =
      tf2::eigenToTransform(base_state_.link_poses[static_cast<std::size_t>(model_->urdfRootLink())]);
  tf.header.stamp = now;
  tf.header.frame_id = model_->planarBase()->frame;
  tf.child_frame_id = model_->linkName(model_->urdfRootLink());
  base_tf_.sendTransform(tf);
}

}  // namespace self_collision_avoidance

PLUGINLIB_EXPORT_CLASS(self_collision_avoidance::KinematicSimNodelet, nodelet::Nodelet)
