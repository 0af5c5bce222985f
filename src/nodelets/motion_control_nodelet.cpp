// MotionControlNodelet: the whole-body motion control (paper Section III.A, IV) at the control
// rate, on a timer, on each joint state (~cycle_on_joint_state: auto decides by the joint state
// rate, cycle_source.h) or in lockstep. A thin adapter
// over MotionController (motion_control.h) and HoldMonitor (hold_monitor.h): messages in, core
// inputs; core outputs, messages out (ros/motion_control_messages.h). It never moves without a
// fresh guard (task_intervals and joint_center), and holds every DOF while any stop source says
// so. Topics, services and parameters: docs/ros_api.md.
#include <self_collision_avoidance/TaskIntervals.h>
#include <self_collision_avoidance/cycle_source.h>
#include <self_collision_avoidance/hold_monitor.h>
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/lockstep.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/cycle_queue.h>
#include <self_collision_avoidance/ros/shared_tf.h>
#include <self_collision_avoidance/ros/message_checks.h>
#include <self_collision_avoidance/ros/motion_control_messages.h>
#include <self_collision_avoidance/ros/publish_hook.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/target_listener.h>
#include <self_collision_avoidance/ros/subscribed_timer.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/ros/wall_throttle.h>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TwistStamped.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <algorithm>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
class MotionControlNodelet : public nodelet::Nodelet
{
public:
  ~MotionControlNodelet() override;

private:
  void onInit() override;

  void jointStateCallback(const sensor_msgs::JointState::ConstPtr& msg);
  void acceptTarget(int effector, const Eigen::Vector3d& target);  // in the root frame, checked
  void clearTarget(int effector);
  void jointCenterCallback(const sensor_msgs::JointState::ConstPtr& msg);
  void taskIntervalsCallback(const TaskIntervals::ConstPtr& msg);
  void emergencyStopCallback(const std_msgs::Bool::ConstPtr& msg);
  // The time an avoidance output arrived, for the guard (mutex_ held).
  double arrivalTime() const;
  void controlCallback(const ros::TimerEvent& event);
  // The control cycle, at `now`: on the timer (real time), on a joint state (the cycle source
  // says so) or on the lockstep trigger.
  void controlCycle(const ros::Time& now, bool on_joint_state);
  // Lockstep: what the trigger said, acted on (outside mutex_).
  void lockstepAction(LockstepTrigger::Action action);
  // The timer's period for the current cycle source (mutex_ held).
  double timerPeriod() const;
  void publishMarkers(const ros::Publisher& publisher);
  void log(const LogLine& line);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  // First: destroyed last, after every subscription on it is shut down.
  std::shared_ptr<CycleQueue> cycle_queue_;
  std::shared_ptr<const KinematicModel> model_;
  std::string root_frame_;
  MotionControlConfig config_;
  InputChecks checks_;
  std::shared_ptr<SharedTfBuffer> tf_;  // the process's; before target_listener_, which reads it

  ros::Publisher joint_command_pub_;
  ros::Publisher walk_request_pub_;
  std::vector<ros::Subscriber> subscribers_;
  ros::Timer control_timer_;
  SubscribedTimer marker_timer_;  // sca/markers, while subscribed
  ros::Timer diagnostic_timer_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;

  // Each subscription's callbacks run one at a time, so each map has one user.
  std::vector<std::string> effector_names_;
  std::unique_ptr<JointNameMap> joint_state_map_;
  std::unique_ptr<JointNameMap> joint_center_map_;
  Eigen::VectorXd joint_state_q_;
  Eigen::VectorXd joint_center_q_;

  std::mutex mutex_;  // guards everything below
  std::unique_ptr<MotionController> controller_;
  MotionControlInput input_;
  std::unique_ptr<HoldMonitor> monitor_;  // joint states and guard: hold or move
  ros::Time joint_state_stamp_;  // the header stamp of the last valid joint state
  bool was_stopped_ = false;
  StopSources stop_sources_;
  std::unique_ptr<CycleSourceSelector> cycle_source_;
  MotionControlStatus last_status_ = MotionControlStatus::NoState;  // of the last cycle
  bool last_walking_ = false;
  bool lockstep_ = false;
  LockstepTrigger trigger_;
  sensor_msgs::JointStateConstPtr last_command_;  // lockstep: re-sent on a re-published joint state
  geometry_msgs::TwistStampedConstPtr last_walk_;

  // Last: destroyed first, so that no target callback runs on a half-destroyed nodelet.
  std::unique_ptr<TargetListener> target_listener_;
};

MotionControlNodelet::~MotionControlNodelet()
{
  // Unloaded from a running manager (unload_nodelet): stop every callback source first.
  // Each shutdown waits for its callback in flight, so none runs while the members it uses are
  // destroyed (members go in reverse order of declaration, the state before the handles).
  target_listener_.reset();  // its thread first: it calls into the members below
  for (ros::Subscriber& s : subscribers_)
    s.shutdown();  // before the timers: the joint state callback sets the control timer's period
  control_timer_.stop();
  marker_timer_.shutdown();
  diagnostic_timer_.stop();
}

void MotionControlNodelet::onInit()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();

  // --- Parameters: the robot and the motion_control section, validated. ---------------------
  RobotConfig robot_config;
  try
  {
    LoadedRobot robot = loadRobot(nh);
    model_ = robot.model;
    robot_config = robot.config;
    double rate = 0.0;  // validated: > 0
    readRateOverride(pnh, names::kControlRateParam, rate);
    config_ = parseMotionControlConfig(robot.yaml["motion_control"], *model_,
                                       names::kConfigParam + std::string(".motion_control"), rate);
    controller_ = std::make_unique<MotionController>(model_, robot_config, config_);
  }
  catch (const std::exception& e)
  {
    NODELET_FATAL("MotionControlNodelet: %s", e.what());
    throw;
  }
  pnh.param("lockstep", lockstep_, false);
  bool require_guard = true;
  pnh.param("require_guard", require_guard, true);
  monitor_ = std::make_unique<HoldMonitor>(config_.joint_state_timeout, config_.guard_timeout, require_guard);
  root_frame_ = model_->linkName(model_->rootLink());
  input_ = controller_->makeInput();
  input_.dt = 1.0 / config_.control_rate;
  try
  {
    // true (or "joint_state"), false (or "timer") or "auto", the default: on each joint state
    // while they come at the control rate (cycle_source.h).
    CycleSourceConfig cycle;
    cycle.control_period = 1.0 / config_.control_rate;
    cycle.mode = readCycleSourceMode(pnh, "cycle_on_joint_state", CycleSourceConfig::Mode::Auto);
    cycle_source_ = std::make_unique<CycleSourceSelector>(cycle);
    cycle_queue_ = acquireCycleQueue(pnh, "cycle_thread");
  }
  catch (const std::exception& e)
  {
    NODELET_FATAL("MotionControlNodelet: %s", e.what());
    throw;
  }
  checks_ = robot_config.input_checks;
  joint_state_map_ = makeJointStateMap(*model_, checks_);
  joint_center_map_ = std::make_unique<JointNameMap>(*model_);
  joint_state_q_ = input_.q;
  joint_center_q_ = input_.joint_center;
  tf_ = SharedTfBuffer::acquire(nh);

  // --- Advertise. ------------------------------------------------------------------------------
  joint_command_pub_ = nh.advertise<sensor_msgs::JointState>(names::kJointCommand, names::kRecordedQueueSize);
  walk_request_pub_ = nh.advertise<geometry_msgs::TwistStamped>(names::kWalkRequest, names::kRecordedQueueSize);

  // --- Subscribe (the callbacks read effector_names_). ------------------------------------------
  for (int e = 0; e < controller_->effectorCount(); ++e)
    effector_names_.push_back(controller_->effector(e).name);
  // The cycle: joint states and the avoidance's outputs on one queue (the cycle queue, or the
  // nodelet's own single-threaded one), so they never run at the same time.
  ros::NodeHandle cycle_nh = cycleHandle(nh, cycle_queue_);
  subscribers_.push_back(cycle_nh.subscribe(names::kJointStates, 1, &MotionControlNodelet::jointStateCallback, this,
                                            ros::TransportHints().tcpNoDelay()));
  subscribers_.push_back(cycle_nh.subscribe(names::kJointCenter, 1, &MotionControlNodelet::jointCenterCallback, this));
  subscribers_.push_back(
      cycle_nh.subscribe(names::kTaskIntervals, 1, &MotionControlNodelet::taskIntervalsCallback, this));
  subscribers_.push_back(nh.subscribe(names::kEmergencyStop, 1, &MotionControlNodelet::emergencyStopCallback, this));
  // Targets, on a thread of their own: one waiting up to tf_timeout for its transform never
  // holds up the control cycle (include/self_collision_avoidance/ros/target_listener.h).
  target_listener_ = std::make_unique<TargetListener>(
      nh, effector_names_, root_frame_, tf_->buffer(), config_.tf_timeout, checks_,
      [this](int e, const Eigen::Vector3d& target) { acceptTarget(e, target); },
      [this](const std::string& topic, const std::string& reason) {
        SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s; keeping the last valid target",
            topic.c_str(), reason.c_str());
      },
      [this](int e) { clearTarget(e); });

  // ros::Timer (not WallTimer): runs on simulated time too. Lockstep: no timer, the trigger.
  // On the nodelet's own queue, not the cycle queue: a cycle that hangs stops the joint states
  // reaching this nodelet, and the timer still holds (controlCycle takes mutex_).
  if (!lockstep_)
    control_timer_ = nh.createTimer(ros::Duration(timerPeriod()),
                                    [this](const ros::TimerEvent& ev) { controlCallback(ev); });
  marker_timer_.advertise<visualization_msgs::MarkerArray>(
      nh, names::kMarkers, names::kLatestOnlyQueueSize, 1.0 / config_.marker_rate,
      [this](const ros::Publisher& publisher) { publishMarkers(publisher); });
  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  diagnostics_->setHardwareID(root_frame_);
  diagnostics_->add("motion control", this, &MotionControlNodelet::diagnose);
  // ros::Timer: follows simulated time (the updater itself limits to its ~diagnostic_period).
  // Twice per period: the updater skips a call that comes before its period is up.
  diagnostic_timer_ = nh.createTimer(ros::Duration(0.5 * diagnostics_->getPeriod()),
                                     [this](const ros::TimerEvent&) { diagnostics_->update(); });
  if (!require_guard)
    NODELET_WARN("MotionControlNodelet: ~require_guard false: moving without the self-collision guard (for testing "
                 "the motion control alone)");
  NODELET_INFO("MotionControlNodelet: %s", motionControlSummary(*controller_, config_, lockstep_, require_guard).c_str());
}

void MotionControlNodelet::jointStateCallback(const sensor_msgs::JointState::ConstPtr& msg)
{
  if (lockstep_)
  {
    // The simulator re-publishes the joint state of a step whose command it did not get: that
    // repeated stamp is the lockstep protocol, not bad input (the checks would refuse it).
    std::lock_guard<std::mutex> lock(mutex_);
    if (last_command_ && static_cast<std::int64_t>(msg->header.stamp.toNSec()) == trigger_.lastStepped())
    {
      joint_command_pub_.publish(last_command_);
      walk_request_pub_.publish(last_walk_);
      return;
    }
  }
  std::string error;
  if (!readJointState(*joint_state_map_, *msg, checks_, ros::Time::now().toSec(), joint_state_q_, error))
  {
    SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s (holding)", names::kJointStates, error.c_str());
    return;
  }
  LockstepTrigger::Action action = LockstepTrigger::Action::Wait;
  bool on_joint_state = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!lockstep_ && cycle_source_->jointStateArrived(ros::Time::now().toSec()))
    {
      control_timer_.setPeriod(ros::Duration(timerPeriod()));
      NODELET_INFO("MotionControlNodelet: cycling on %s (joint states every %.3f ms, control period %.3f ms)",
                   cycleSourceName(cycle_source_->source()), 1e3 * cycle_source_->meanInterval(),
                   1e3 / config_.control_rate);
    }
    on_joint_state = cycle_source_->source() == CycleSource::JointState;
    // (A repeated stamp, LockstepTrigger's Resend, never gets here: answered above, before the
    // checks that refuse it as a duplicate.)
    if (lockstep_)
      action = trigger_.jointState(static_cast<std::int64_t>(msg->header.stamp.toNSec()));
    input_.q = joint_state_q_;
    // Lockstep: simulated time is the stamp (this process's clock may lag a step behind).
    monitor_->jointStateArrived((lockstep_ ? msg->header.stamp : ros::Time::now()).toSec(), msg->header.stamp.toSec());
    joint_state_stamp_ = msg->header.stamp;
  }
  if (lockstep_)
    lockstepAction(action);
  else if (on_joint_state)
    controlCycle(ros::Time::now(), true);
}

// trigger_ is used by the joint state, joint center and task interval callbacks only, which
// share one single-threaded queue (the cycle queue or the nodelet's own).
void MotionControlNodelet::lockstepAction(LockstepTrigger::Action action)
{
  if (action != LockstepTrigger::Action::Step)
    return;
  ros::Time stamp;
  stamp.fromNSec(static_cast<std::uint64_t>(trigger_.lastStepped()));
  controlCycle(stamp, true);
}

double MotionControlNodelet::timerPeriod() const
{
  // Cycling on joint states, the timer only has to notice that they stopped: twice per
  // joint_state_timeout (a stop is held within 1.5 timeouts), not at the control rate.
  const double period = 1.0 / config_.control_rate;
  return cycle_source_->source() == CycleSource::JointState ? std::max(period, 0.5 * config_.joint_state_timeout)
                                                            : period;
}

void MotionControlNodelet::acceptTarget(int effector, const Eigen::Vector3d& target)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (lockstep_)
    return;  // the task intervals bring the target of each step
  EffectorInput& in = input_.effectors[static_cast<std::size_t>(effector)];
  in.has_target = true;
  in.target = target;
}

void MotionControlNodelet::clearTarget(int effector)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!lockstep_)  // in lockstep the task intervals drop it
    input_.effectors[static_cast<std::size_t>(effector)].has_target = false;
  NODELET_INFO("%s: target dropped", controller_->effector(effector).name.c_str());
}

void MotionControlNodelet::jointCenterCallback(const sensor_msgs::JointState::ConstPtr& msg)
{
  std::string error;
  if (!checkJointCenterStamp(*msg, checks_, ros::Time::now().toSec(), error) ||
      !joint_center_map_->read(msg->name, msg->position, joint_center_q_, error))
  {
    SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s; keeping the last valid joint center",
        names::kJointCenter, error.c_str());
    return;
  }
  LockstepTrigger::Action action = LockstepTrigger::Action::Wait;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Applied only when the guard accepts it (not out of order, not from the future).
    if (!monitor_->guardOutputArrived(GuardOutput::JointCenter, msg->header.stamp.toSec(), arrivalTime()))
      return;
    input_.joint_center = joint_center_q_;
    if (lockstep_)
      action = trigger_.jointCenter(static_cast<std::int64_t>(msg->header.stamp.toNSec()));
  }
  lockstepAction(action);
}

void MotionControlNodelet::taskIntervalsCallback(const TaskIntervals::ConstPtr& msg)
{
  // The whole message or nothing: a refused one neither moves an interval nor freshens the guard.
  std::string error;
  if (!checkTaskIntervalsMsg(*msg, effector_names_, root_frame_, checks_, ros::Time::now().toSec(), error))
  {
    SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s; keeping the last valid intervals",
        names::kTaskIntervals, error.c_str());
    return;
  }
  LockstepTrigger::Action action = LockstepTrigger::Action::Wait;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Applied only when the guard accepts it: an older message must not undo a newer hold or
    // stop, and one from the future is clock skew (the guard holds).
    if (!monitor_->guardOutputArrived(GuardOutput::TaskIntervals, msg->header.stamp.toSec(), arrivalTime()))
      return;
    // The stop and the hold travel with the intervals, under the same guard: the control knows
    // the stop state whenever it may move. Lockstep: the step takes the target this interval was
    // computed for (the target listener's own accepts and clears are ignored).
    applyTaskIntervals(*msg, *controller_, lockstep_, input_, stop_sources_);
    input_.emergency_stop = stop_sources_.any();
    if (lockstep_)
      action = trigger_.taskIntervals(static_cast<std::int64_t>(msg->header.stamp.toNSec()));
  }
  lockstepAction(action);
}

double MotionControlNodelet::arrivalTime() const
{
  // Lockstep: simulated time is the newest joint state's stamp (this process's clock may lag).
  return (lockstep_ && !joint_state_stamp_.isZero() ? joint_state_stamp_ : ros::Time::now()).toSec();
}

void MotionControlNodelet::emergencyStopCallback(const std_msgs::Bool::ConstPtr& msg)
{
  // A second source of the stop (e.g. an operator's): either one stops.
  std::lock_guard<std::mutex> lock(mutex_);
  stop_sources_.topic = msg->data;
  input_.emergency_stop = stop_sources_.any();
}

void MotionControlNodelet::log(const LogLine& line)
{
  if (line.level == LogLine::Level::Error)
    NODELET_ERROR("%s", line.text.c_str());
  else if (line.level == LogLine::Level::Warn)
    NODELET_WARN("%s", line.text.c_str());
  else
    NODELET_INFO("%s", line.text.c_str());
}

void MotionControlNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = arrivalTime();
  // The state the control cycle last acted on; before any cycle (no joint state yet) the
  // decision at this moment.
  const HoldState hold = monitor_->haveJointState() ? monitor_->state() : monitor_->evaluate(now);
  diagnoseMotionControl(hold, *monitor_, now, stop_sources_, last_status_, last_walking_, status);
  status.add("cycle source", lockstep_ ? "lockstep" : cycleSourceName(cycle_source_->source()));
}

void MotionControlNodelet::controlCallback(const ros::TimerEvent&)
{
  controlCycle(ros::Time::now(), false);
}

void MotionControlNodelet::controlCycle(const ros::Time& now, bool on_joint_state)
{
  sensor_msgs::JointStatePtr command;
  geometry_msgs::TwistStampedPtr walk;
  ros::Time stamp = now;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!monitor_->haveJointState())
      return;  // nothing to command from yet
    const HoldState& hold = monitor_->update(now.toSec());
    for (const LogLine& line : holdChangeLog(hold))
      log(line);
    const bool stale = hold.cause != HoldCause::None;
    if (cycle_source_->source() == CycleSource::JointState && !on_joint_state && hold.cause != HoldCause::JointStates)
      return;  // the joint-state callback runs the cycle; the timer only holds
    if (input_.emergency_stop != was_stopped_)
    {
      log(stopChangeLog(stop_sources_));
      was_stopped_ = input_.emergency_stop;
    }
    const MotionControlOutput& out = stale ? controller_->hold() : controller_->step(input_);
    last_status_ = out.status;
    last_walking_ = out.walking;
    // A command computed from a joint state carries that state's stamp (latency from measurement
    // to command can be read off the messages); a hold carries the current time.
    if (!stale && !joint_state_stamp_.isZero())
      stamp = joint_state_stamp_;
    if (out.refused != 0)
      SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "refused:%s keeping the last valid values",
          refusalText(out, *controller_).c_str());
    if (out.status == MotionControlStatus::NoState)
      return;
    command.reset(new sensor_msgs::JointState);
    toJointCommandMsg(*model_, controller_->config().commanded, out.q_cmd, out.qdot_cmd, *command);
    command->header.stamp = stamp;
    walk = toWalkRequestMsg(out.walk_velocity, root_frame_, stamp);
    if (lockstep_)
    {
      last_command_ = command;
      last_walk_ = walk;
    }
    // Published with mutex_ held: the joint-state callback (cycle queue) and the timer (the
    // nodelet's queue) may both run a cycle, and a command must never go out after a newer one
    // (a move after the timer's hold). Publishing only queues the message.
    const sensor_msgs::JointStateConstPtr published(command);
    publish_hook::published(names::kJointCommand, published);  // zero-copy evidence, when scripts/bench is on
    joint_command_pub_.publish(published);
    walk_request_pub_.publish(geometry_msgs::TwistStampedConstPtr(walk));
  }
}

void MotionControlNodelet::publishMarkers(const ros::Publisher& publisher)
{
  visualization_msgs::MarkerArrayPtr markers;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    markers = targetMarkers(input_, controller_->output(), config_.marker_scale, root_frame_, ros::Time::now());
  }
  publisher.publish(visualization_msgs::MarkerArrayConstPtr(markers));
}

}  // namespace self_collision_avoidance

PLUGINLIB_EXPORT_CLASS(self_collision_avoidance::MotionControlNodelet, nodelet::Nodelet)
