// MotionControlNodelet: the whole-body motion control (paper Section III.A, IV) at the control
// rate. A thin adapter over MotionController (include/self_collision_avoidance/motion_control.h):
// messages in, core inputs; core outputs, messages out.
//
// Subscribes (relative names, in the launch namespace):
//   joint_states               sensor_msgs/JointState   the measured joints (any order, by name)
//   <effector>/target          geometry_msgs/PointStamped, any tf frame: transformed into the
//                              root frame once, on arrival (the target then stays fixed in the
//                              world, also while the robot walks)
//   <effector>/clear_target    std_msgs/Empty: drop the target (the arm returns to the joint
//                              center, Fig. 5a)
//   joint_center               sensor_msgs/JointState   q~ of eq. 4 (default: the rest posture)
//   task_intervals             self_collision_avoidance/TaskIntervals (root frame): refused whole
//                              (naming the field) unless one valid entry per effector, a root
//                              frame and a plausible stamp; carries the stop state
//                              (emergency_stop, hold), which holds every DOF at the measured
//                              posture, so the stop is known whenever the guard lets it move
//   emergency_stop             std_msgs/Bool (latched): a second source of the stop (an operator's
//                              true stops as well)
// Publishes:
//   joint_command              sensor_msgs/JointState, position + velocity, every DOF in model
//                              order, every control cycle; stamp: that of the joint state it
//                              was computed from (the current time while holding)
//   walk_request               geometry_msgs/TwistStamped, root frame: the walking DOF
//                              velocities (linear.x, linear.y, angular.z); zero when not walking
//   sca/markers                visualization_msgs/MarkerArray: targets (yellow spheres, namespace
//                              targets) and commanded targets (namespace commanded_targets)
// Parameters: robot_description, sca_config (robot YAML, section motion_control); private
// ~control_rate (Hz, validated: > 0) overrides motion_control.control_rate; bringup.launch passes
// the same value to the kinematic simulator. Private ~lockstep (bool, default false):
// the control cycle (the same code) runs not on the timer but once the joint state, the joint
// center and the task intervals of one stamp have arrived, i.e. on the avoidance outputs
// computed from the very joint state it controls from (include/self_collision_avoidance/
// lockstep.h; the kinematic simulator in lockstep mode advances simulated time on its command).
// In lockstep each effector's target comes from the task intervals of the step (has_target,
// target), so each step uses the target its interval was computed for; <effector>/target and
// clear_target are still checked and logged but do not set it.
// Private ~cycle_on_joint_state (bool, default false; real time only): true runs the cycle as
// soon as a joint state arrives (no wait for the next timer tick: the latency from measurement
// to command is the computation alone); the timer then only holds the last command when the
// joint states stop. True expects joint states at the control rate (dt = 1 / control_rate
// either way); the timer then runs at twice per motion_control.joint_state_timeout.
// Private ~require_guard (bool, default true): the control holds (the last command, zero
// velocity) while the newest avoidance output (task_intervals and joint_center) was computed
// from a joint state older than motion_control.guard_timeout, or none arrived for that long, and
// before any arrived: it must not move without a working self-collision guard; outputs stamped
// off this host's clock hold it as clock skew (include/self_collision_avoidance/hold_monitor.h). False is for testing the motion control alone (test/integration/
// motion_control.test), without the avoidance nodelets.
// Diagnostics (diagnostic_updater, on a ros::Timer): ERROR while holding for stale joint states,
// a stale guard (naming which, with its age), clock skew (with its size) or an avoidance hold
// (with its reason), WARN on an emergency stop, else OK with the mode (tracking, walking,
// holding).
#include <self_collision_avoidance/TaskIntervals.h>
#include <self_collision_avoidance/hold_monitor.h>
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/lockstep.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/message_checks.h>
#include <self_collision_avoidance/ros/publish_hook.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/target_listener.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/ros/wall_throttle.h>

#include <boost/function.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TwistStamped.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <algorithm>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
namespace
{
constexpr double kCommandedMarkerRatio = 0.6;  // commanded-target sphere vs target sphere (looks only)
}  // namespace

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
  // input_.emergency_stop from its three sources (mutex_ held).
  void updateStopInput();
  // The time an avoidance output arrived, for the guard (mutex_ held).
  double arrivalTime() const;
  void controlCallback(const ros::TimerEvent& event);
  // The control cycle, at `now`: on the timer (real time), on a joint state
  // (cycle_on_joint_state) or on the lockstep trigger.
  void controlCycle(const ros::Time& now, bool on_joint_state);
  // Lockstep: what the trigger said, acted on (outside mutex_).
  void lockstepAction(LockstepTrigger::Action action);
  void markerCallback(const ros::TimerEvent& event);
  void reportRefusals(const MotionControlOutput& out);
  // Logs entering and leaving a hold (mutex_ held).
  void reportHold(const HoldState& hold);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::shared_ptr<const KinematicModel> model_;
  std::string root_frame_;
  MotionControlConfig config_;
  InputChecks checks_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;

  ros::Publisher joint_command_pub_;
  ros::Publisher walk_request_pub_;
  ros::Publisher marker_pub_;
  std::vector<ros::Subscriber> subscribers_;
  ros::Timer control_timer_;
  ros::Timer marker_timer_;
  ros::Timer diagnostic_timer_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  bool cycle_on_joint_state_ = false;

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
  bool topic_stop_ = false;   // emergency_stop topic
  bool guard_stop_ = false;   // task_intervals.emergency_stop
  bool guard_hold_ = false;   // task_intervals.hold: the avoidance refused its input
  std::string guard_reason_;  // task_intervals.reason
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
  // Unloaded from a running manager (unload_nodelet, issue 8): stop every callback source first.
  // Each shutdown waits for its callback in flight, so none runs while the members it uses are
  // destroyed (members go in reverse order of declaration, the state before the handles).
  target_listener_.reset();  // its thread first: it calls into the members below
  control_timer_.stop();
  marker_timer_.stop();
  diagnostic_timer_.stop();
  for (ros::Subscriber& s : subscribers_)
    s.shutdown();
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
    const std::string path = names::kConfigParam + std::string(".motion_control");
    const YAML::Node& root = robot.yaml;
    YAML::Node section = root["motion_control"];
    double rate = 0.0;
    if (readRateOverride(pnh, names::kControlRateParam, rate))
    {
      if (!section.IsMap())
        throw ConfigError(path + ": missing");
      section = YAML::Clone(section);
      std::ostringstream value;  // all digits: yaml-cpp would keep six
      value.precision(17);
      value << rate;
      section["control_rate"] = value.str();  // validated with the rest below
    }
    config_ = parseMotionControlConfig(section, *model_, path);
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
  pnh.param("cycle_on_joint_state", cycle_on_joint_state_, false);
  checks_ = robot_config.input_checks;
  joint_state_map_ = makeJointStateMap(*model_, checks_);
  joint_center_map_ = std::make_unique<JointNameMap>(*model_);
  joint_state_q_ = input_.q;
  joint_center_q_ = input_.joint_center;
  tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);

  // --- Advertise. ------------------------------------------------------------------------------
  joint_command_pub_ = nh.advertise<sensor_msgs::JointState>(names::kJointCommand, names::kRecordedQueueSize);
  walk_request_pub_ = nh.advertise<geometry_msgs::TwistStamped>(names::kWalkRequest, names::kRecordedQueueSize);
  marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>(names::kMarkers, names::kLatestOnlyQueueSize);

  // --- Subscribe. ------------------------------------------------------------------------------
  subscribers_.push_back(nh.subscribe<sensor_msgs::JointState>(
      names::kJointStates, 1, boost::function<void(const sensor_msgs::JointState::ConstPtr&)>(
                                  [this](const sensor_msgs::JointState::ConstPtr& m) { jointStateCallback(m); }),
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
  subscribers_.push_back(nh.subscribe<sensor_msgs::JointState>(
      names::kJointCenter, 1, boost::function<void(const sensor_msgs::JointState::ConstPtr&)>(
                                  [this](const sensor_msgs::JointState::ConstPtr& m) { jointCenterCallback(m); })));
  subscribers_.push_back(nh.subscribe<TaskIntervals>(
      names::kTaskIntervals, 1,
      boost::function<void(const TaskIntervals::ConstPtr&)>([this](const TaskIntervals::ConstPtr& m) {
        taskIntervalsCallback(m);
      })));
  subscribers_.push_back(nh.subscribe<std_msgs::Bool>(
      names::kEmergencyStop, 1,
      boost::function<void(const std_msgs::Bool::ConstPtr&)>([this](const std_msgs::Bool::ConstPtr& m) {
        emergencyStopCallback(m);
      })));
  // Targets, on a thread of their own: one waiting up to tf_timeout for its transform never
  // holds up the control cycle (include/self_collision_avoidance/ros/target_listener.h).
  for (int e = 0; e < controller_->effectorCount(); ++e)
    effector_names_.push_back(controller_->effector(e).name);
  target_listener_ = std::make_unique<TargetListener>(
      nh, effector_names_, root_frame_, *tf_buffer_, config_.tf_timeout, checks_,
      [this](int e, const Eigen::Vector3d& target) { acceptTarget(e, target); },
      [this](const std::string& topic, const std::string& reason) {
        SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "%s refused: %s; keeping the last valid target",
            topic.c_str(), reason.c_str());
      },
      [this](int e) { clearTarget(e); });

  // ros::Timer (not WallTimer): runs on simulated time too. Lockstep: no timer, the trigger.
  // Cycling on joint states, the timer only has to notice that they stopped: twice per
  // joint_state_timeout (a stop is held within 1.5 timeouts), not at the control rate.
  if (!lockstep_)
  {
    const double timer_period = cycle_on_joint_state_
                                    ? std::max(1.0 / config_.control_rate, 0.5 * config_.joint_state_timeout)
                                    : 1.0 / config_.control_rate;
    control_timer_ = nh.createTimer(ros::Duration(timer_period),
                                    [this](const ros::TimerEvent& ev) { controlCallback(ev); });
  }
  marker_timer_ = nh.createTimer(ros::Duration(1.0 / config_.marker_rate),
                                 [this](const ros::TimerEvent& ev) { markerCallback(ev); });
  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  diagnostics_->setHardwareID(root_frame_);
  diagnostics_->add("motion control",
                    boost::function<void(diagnostic_updater::DiagnosticStatusWrapper&)>(
                        [this](diagnostic_updater::DiagnosticStatusWrapper& status) { diagnose(status); }));
  // ros::Timer: follows simulated time (the updater itself limits to its ~diagnostic_period).
  diagnostic_timer_ = nh.createTimer(ros::Duration(diagnostics_->getPeriod()),
                                     [this](const ros::TimerEvent&) { diagnostics_->update(); });
  if (!require_guard)
    NODELET_WARN("MotionControlNodelet: ~require_guard false: moving without the self-collision guard (for testing "
                 "the motion control alone)");
  NODELET_INFO("MotionControlNodelet: %d DOF, %d effectors, %.0f Hz, root frame '%s', walking %s, %s, guard %s",
               model_->dofCount(), controller_->effectorCount(), config_.control_rate, root_frame_.c_str(),
               config_.walking.enabled ? "enabled" : "disabled",
               lockstep_ ? "lockstep (one cycle per joint state and its avoidance outputs)" : "timer",
               require_guard ? "required" : "NOT required");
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
  {
    std::lock_guard<std::mutex> lock(mutex_);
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
  else if (cycle_on_joint_state_)
    controlCycle(ros::Time::now(), true);
}

// trigger_ is used by the joint state, joint center and task interval callbacks only, which
// share the nodelet's single-threaded queue.
void MotionControlNodelet::lockstepAction(LockstepTrigger::Action action)
{
  if (action != LockstepTrigger::Action::Step)
    return;
  ros::Time stamp;
  stamp.fromNSec(static_cast<std::uint64_t>(trigger_.lastStepped()));
  controlCycle(stamp, true);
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
    for (const EffectorTaskInterval& m : msg->intervals)
    {
      const int e = controller_->effectorIndex(m.effector);
      EffectorInput& in = input_.effectors[static_cast<std::size_t>(e)];
      in.interval.lower = toEigen(m.lower);
      in.interval.upper = toEigen(m.upper);
      in.interval.displacement = toEigen(m.displacement);
      // Lockstep: the step takes the target this interval was computed for, and drops it with
      // the interval (the target listener's own accepts and clears are ignored). The target
      // listeners of the avoidance and of this nodelet are two threads, and simulated time runs
      // as fast as the pipeline computes: a target taken by one before the other would leave
      // the arm standing still for simulated time. In recovery the avoidance reports no target,
      // so the arm follows the joint center without a task.
      if (lockstep_)
      {
        in.has_target = m.has_target;
        if (m.has_target)
          in.target = toEigen(m.target);
      }
    }
    // The stop and the hold travel with the intervals, under the same guard: the control knows
    // the stop state whenever it may move.
    guard_stop_ = msg->emergency_stop;
    guard_hold_ = msg->hold;
    guard_reason_ = msg->reason;
    updateStopInput();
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

void MotionControlNodelet::updateStopInput()
{
  input_.emergency_stop = topic_stop_ || guard_stop_ || guard_hold_;
}

void MotionControlNodelet::emergencyStopCallback(const std_msgs::Bool::ConstPtr& msg)
{
  // A second source of the stop (e.g. an operator's): either one stops.
  std::lock_guard<std::mutex> lock(mutex_);
  topic_stop_ = msg->data;
  updateStopInput();
}

void MotionControlNodelet::reportRefusals(const MotionControlOutput& out)
{
  if (out.refused == 0)
    return;
  std::string what;
  const std::string effector =
      out.refused_effector >= 0 ? controller_->effector(out.refused_effector).name : std::string();
  if (out.refused & kRefusedJointState)
    what += " joint_states (not finite);";
  if (out.refused & kRefusedDt)
    what += " control period;";
  if (out.refused & kRefusedJointCenter)
    what += " joint_center (not finite);";
  if (out.refused & kRefusedTarget)
    what += " " + effector + "/target (not finite);";
  if (out.refused & kRefusedTargetDistance)
    what += " " + effector + "/target (further than input_checks.max_target_distance from the effector);";
  if (out.refused & kRefusedInterval)
    what += " task_intervals of " + effector + " (not finite, or not lower <= 0 <= upper);";
  SCA_WALL_THROTTLE(NODELET_ERROR, kRepeatedLogPeriod, "refused:%s keeping the last valid values", what.c_str());
}

void MotionControlNodelet::reportHold(const HoldState& hold)
{
  if (!hold.changed())
    return;
  if (hold.cause == HoldCause::JointStates)
    NODELET_ERROR("%s: no joint state for %.3f s (joint_state_timeout %.3f s): holding the last command",
                  names::kJointStates, hold.age, hold.timeout);
  else if (hold.cause == HoldCause::Guard && std::isinf(hold.age))
    NODELET_INFO("waiting for the first avoidance output (%s, %s) before moving (no motion without the "
                 "self-collision guard; the diagnostics say ERROR until it comes)",
                 names::kTaskIntervals, names::kJointCenter);
  else if (hold.cause == HoldCause::Guard)
    NODELET_ERROR("guard stale: the newest avoidance output (%s, %s) is %.3f s old (guard_timeout %.3f s): holding "
                  "the last command (no motion without a working self-collision guard)",
                  names::kTaskIntervals, names::kJointCenter, hold.age, hold.timeout);
  else if (hold.cause == HoldCause::ClockSkew)
    NODELET_ERROR("clock skew: the avoidance outputs (%s, %s) are stamped %.3f s %s this host's clock, more than "
                  "guard_timeout %.3f s: holding. The stamps are the joint state publisher's: synchronise the "
                  "clocks of the hosts (chrony or NTP), or find what delays the joint states",
                  names::kTaskIntervals, names::kJointCenter, std::abs(hold.skew),
                  hold.skew > 0.0 ? "ahead of" : "behind", hold.timeout);
  if (hold.previous == HoldCause::JointStates && hold.cause != HoldCause::JointStates)
    NODELET_INFO("%s: joint states back%s", names::kJointStates,
                 hold.cause == HoldCause::None ? ", resuming from the measured state" : "");
  else if ((hold.previous == HoldCause::Guard || hold.previous == HoldCause::ClockSkew) &&
           hold.cause == HoldCause::None)
    NODELET_INFO("guard up (%s, %s): moving from the measured state", names::kTaskIntervals, names::kJointCenter);
}

void MotionControlNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = (lockstep_ && !joint_state_stamp_.isZero() ? joint_state_stamp_ : ros::Time::now()).toSec();
  // The state the control cycle last acted on; before any cycle (no joint state yet) the
  // decision at this moment.
  const HoldState hold = monitor_->haveJointState() ? monitor_->state() : monitor_->evaluate(now);
  const char* mode = last_status_ == MotionControlStatus::Ok ? (last_walking_ ? "walking" : "tracking")
                     : last_status_ == MotionControlStatus::EmergencyStop ? "emergency stop"
                                                                           : "holding";
  if (hold.cause == HoldCause::JointStates)
    status.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR,
                    "holding: joint states stale (%s: none for %.3f s, joint_state_timeout %.3f s)",
                    names::kJointStates, hold.age, hold.timeout);
  else if (hold.cause == HoldCause::Guard && guard_hold_)
    status.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR,
                    "holding: the avoidance refused its input (%s); its outputs are %.3f s old", guard_reason_.c_str(),
                    hold.age);
  else if (hold.cause == HoldCause::Guard)
    status.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR,
                    "holding: guard stale (avoidance output %s, %s %.3f s old, guard_timeout %.3f s)",
                    names::kTaskIntervals, names::kJointCenter, hold.age, hold.timeout);
  else if (hold.cause == HoldCause::ClockSkew)
    status.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR,
                    "holding: clock skew (avoidance outputs stamped %.3f s %s this host's clock, guard_timeout "
                    "%.3f s): synchronise the hosts' clocks",
                    std::abs(hold.skew), hold.skew > 0.0 ? "ahead of" : "behind", hold.timeout);
  else if (guard_hold_)
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "holding: the avoidance refused its input: " + guard_reason_);
  else if (last_status_ == MotionControlStatus::EmergencyStop)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "emergency stop: every DOF holds");
  else
    status.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%s", mode);
  status.add("mode", mode);
  status.add("hold cause", holdCauseName(hold.cause));
  status.add("guard required", monitor_->requireGuard());
  status.add("guard age (s)", monitor_->guardAge(now));
  status.add("guard_timeout (s)", monitor_->guardTimeout());
  status.add("joint_state_timeout (s)", monitor_->jointStateTimeout());
  status.add("emergency stop", input_.emergency_stop);
  status.add("clock skew (s)", hold.skew);
  status.add("avoidance hold", guard_hold_);
}

void MotionControlNodelet::controlCallback(const ros::TimerEvent&)
{
  controlCycle(ros::Time::now(), false);
}

void MotionControlNodelet::controlCycle(const ros::Time& now, bool on_joint_state)
{
  sensor_msgs::JointStatePtr command;
  geometry_msgs::TwistStampedPtr walk(new geometry_msgs::TwistStamped);
  ros::Time stamp = now;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!monitor_->haveJointState())
      return;  // nothing to command from yet
    const HoldState& hold = monitor_->update(now.toSec());
    reportHold(hold);
    const bool stale = hold.cause != HoldCause::None;
    if (cycle_on_joint_state_ && !on_joint_state && hold.cause != HoldCause::JointStates)
      return;  // the joint-state callback runs the cycle; the timer only holds
    if (input_.emergency_stop != was_stopped_)
    {
      if (guard_hold_ && !guard_stop_ && !topic_stop_)
        NODELET_ERROR("holding every DOF at the measured posture: the avoidance refused its input (%s)",
                      guard_reason_.c_str());
      else if (input_.emergency_stop)
        NODELET_WARN("emergency stop: every DOF holds at the measured posture%s%s", guard_reason_.empty() ? "" : ": ",
                     guard_reason_.c_str());
      else
        NODELET_INFO("emergency stop released");
      was_stopped_ = input_.emergency_stop;
    }
    const MotionControlOutput& out = stale ? controller_->hold() : controller_->step(input_);
    last_status_ = out.status;
    last_walking_ = out.walking;
    // A command computed from a joint state carries that state's stamp (latency from measurement
    // to command can be read off the messages); a hold carries the current time.
    if (!stale && !joint_state_stamp_.isZero())
      stamp = joint_state_stamp_;
    reportRefusals(out);
    if (out.status == MotionControlStatus::NoState)
      return;
    command.reset(new sensor_msgs::JointState);
    toJointStateMsg(*model_, out.q_cmd, out.qdot_cmd, *command);
    walk->twist.linear.x = out.walk_velocity.x();
    walk->twist.linear.y = out.walk_velocity.y();
    walk->twist.angular.z = out.walk_velocity.z();
  }
  command->header.stamp = stamp;
  walk->header.stamp = stamp;
  walk->header.frame_id = root_frame_;
  if (lockstep_)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_command_ = command;
    last_walk_ = walk;
  }
  const sensor_msgs::JointStateConstPtr published(command);
  publish_hook::published(names::kJointCommand, published);  // zero-copy evidence, when scripts/bench is on
  joint_command_pub_.publish(published);
  walk_request_pub_.publish(geometry_msgs::TwistStampedConstPtr(walk));
}

void MotionControlNodelet::markerCallback(const ros::TimerEvent&)
{
  if (marker_pub_.getNumSubscribers() == 0)
    return;
  visualization_msgs::MarkerArrayPtr markers(new visualization_msgs::MarkerArray);
  const ros::Time now = ros::Time::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const MotionControlOutput& out = controller_->output();
    for (int e = 0; e < controller_->effectorCount(); ++e)
    {
      const EffectorInput& in = input_.effectors[static_cast<std::size_t>(e)];
      // The user's target (yellow, as in Fig. 7) and the target actually tracked, moved by the
      // task interval (orange, smaller; where it differs the avoidance holds the hand off).
      for (int kind = 0; kind < 2; ++kind)
      {
        visualization_msgs::Marker m;
        m.header.frame_id = root_frame_;
        m.header.stamp = now;
        m.ns = kind == 0 ? "targets" : "commanded_targets";
        m.id = e;
        m.type = visualization_msgs::Marker::SPHERE;
        const bool shown = in.has_target && (kind == 0 || out.effectors[static_cast<std::size_t>(e)].has_target);
        m.action = shown ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
        const Eigen::Vector3d p =
            kind == 0 ? in.target : out.effectors[static_cast<std::size_t>(e)].commanded_target;
        m.pose.position = toPointMsg(p);
        m.pose.orientation.w = 1.0;
        const double scale = kind == 0 ? config_.marker_scale : kCommandedMarkerRatio * config_.marker_scale;
        m.scale.x = m.scale.y = m.scale.z = scale;
        m.color.r = 1.0f;
        m.color.g = kind == 0 ? 0.9f : 0.5f;
        m.color.b = 0.0f;
        m.color.a = kind == 0 ? 0.8f : 0.6f;
        markers->markers.push_back(m);
      }
    }
  }
  marker_pub_.publish(visualization_msgs::MarkerArrayConstPtr(markers));
}

}  // namespace self_collision_avoidance

PLUGINLIB_EXPORT_CLASS(self_collision_avoidance::MotionControlNodelet, nodelet::Nodelet)
