// rostest of the fail-safe guard (guard_input.test): the collision avoidance and the motion
// control in one manager, no self distance nodelet and no simulator. This node is the robot (it
// publishes joint_states at 500 Hz and executes every joint_command) and the self distance (it
// publishes the self_distance of each joint state, computed with the core), so it can replace
// that input with bad messages, and it publishes bad task_intervals and joint_center as a
// foreign node would.
//
// A self_distance the avoidance cannot trust (a distance, normal or point that is not finite, an
// unknown link, more pairs than the model has, a stamp that is not its joint state's) must stop
// all motion while it lasts: the motion control holds every DOF (zero velocity) although its
// guard keeps arriving fresh. Bad task_intervals and joint_center are refused with a message
// naming the field and never move the robot; a stamp from the future holds it (clock skew).
#include <self_collision_avoidance/SelfDistance.h>
#include <self_collision_avoidance/TaskIntervals.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/self_distance_conversions.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/self_distance.h>

#include <geometry_msgs/PointStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/JointState.h>

#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
namespace
{
constexpr double kPublishRate = 500.0;  // Hz
constexpr double kCaseTime = 1.2;       // s of bad input per case (> the 1 s message throttle)
constexpr double kSettle = 0.1;         // s: the hold may take this long to arrive
constexpr double kWaitTime = 20.0;      // s, generous (real time on a shared machine)
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

struct Command
{
  ros::WallTime received;
  Eigen::VectorXd position, velocity;
};

class Robot
{
public:
  Robot()
  {
    LoadedRobot robot = loadRobot(nh_);
    model_ = robot.model;
    config_ = robot.config;
    calculator_ = std::make_unique<SelfDistanceCalculator>(*model_, config_.capsules, config_.zones);
    result_ = calculator_->makeResult();
    state_ = model_->makeState();
    q_ = config_.rest_posture;
    joint_states_pub_ = nh_.advertise<sensor_msgs::JointState>(names::kJointStates, 100);
    distance_pub_ = nh_.advertise<SelfDistance>(names::kSelfDistance, 100);
    intervals_pub_ = nh_.advertise<TaskIntervals>(names::kTaskIntervals, 100);
    center_pub_ = nh_.advertise<sensor_msgs::JointState>(names::kJointCenter, 100);
    target_pub_ = nh_.advertise<geometry_msgs::PointStamped>(
        config_.effectors[0].name + "/" + names::kTargetSuffix, 1, true);
    command_sub_ = nh_.subscribe(names::kJointCommand, 1000, &Robot::commandCallback, this,
                                 ros::TransportHints().tcpNoDelay());
    intervals_sub_ = nh_.subscribe(names::kTaskIntervals, 100, &Robot::intervalsCallback, this);
    rosout_sub_ = nh_.subscribe("/rosout", 1000, &Robot::rosoutCallback, this);
    timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / kPublishRate), [this](const ros::WallTimerEvent&) { tick(); });
  }

  const KinematicModel& model() const { return *model_; }
  const RobotConfig& config() const { return config_; }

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

  // From now on each self_distance is spoiled by `spoil` (nullptr: valid again).
  void spoilDistances(std::function<void(SelfDistance&)> spoil)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    spoil_ = std::move(spoil);
  }
  // Stamps of joint states (and so of everything computed from them) `offset` s off this clock,
  // as from a driver on a host whose clock differs.
  void setClockOffset(double offset)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    clock_offset_ = ros::Duration(offset);
  }
  // true: no self_distance at all (the avoidance falls silent; joint states go on).
  void silenceDistances(bool silent)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    silent_ = silent;
  }

  // The left wrist's target, `offset` from where the wrist is now (root frame).
  void publishTargetOffset(const Eigen::Vector3d& offset)
  {
    Eigen::Vector3d wrist;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      model_->forwardKinematics(q_, state_);
      wrist = state_.link_poses[static_cast<std::size_t>(config_.effectors[0].link_index)].translation();
    }
    geometry_msgs::PointStamped msg;
    msg.header.frame_id = model_->linkName(model_->rootLink());
    msg.point = toPointMsg(wrist + offset);
    target_pub_.publish(msg);
  }

  // Commands received since `since`.
  std::vector<Command> commandsSince(const ros::WallTime& since)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Command> out;
    for (const Command& c : commands_)
      if (c.received >= since)
        out.push_back(c);
    return out;
  }
  bool moving(const ros::WallTime& since)
  {
    for (const Command& c : commandsSince(since))
      if (c.velocity.cwiseAbs().maxCoeff() > 1e-6)
        return true;
    return false;
  }

  std::size_t logSize()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_.size();
  }
  bool logged(const std::string& node, const std::string& text, std::size_t from)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = from; i < log_.size(); ++i)
      if (log_[i].file.find(node) != std::string::npos && log_[i].msg.find(text) != std::string::npos)
        return true;
    return false;
  }
  bool lastIntervalsHold()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_hold_;
  }

  // A valid task_intervals / joint_center as the avoidance would send for the newest joint state.
  TaskIntervals validIntervals()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    TaskIntervals msg;
    msg.header.stamp = last_stamp_;
    msg.header.frame_id = model_->linkName(model_->rootLink());
    for (const Effector& e : config_.effectors)
    {
      EffectorTaskInterval i;
      i.effector = e.name;
      msg.intervals.push_back(i);
    }
    return msg;
  }
  sensor_msgs::JointState validCenter()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sensor_msgs::JointState msg;
    toJointStateMsg(*model_, config_.rest_posture, msg);
    msg.header.stamp = last_stamp_;
    return msg;
  }
  void publish(const TaskIntervals& msg) { intervals_pub_.publish(msg); }
  void publish(const sensor_msgs::JointState& center) { center_pub_.publish(center); }

private:
  void tick()
  {
    sensor_msgs::JointState js;
    SelfDistancePtr distance(new SelfDistance);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      toJointStateMsg(*model_, q_, js);
      js.header.stamp = ros::Time::now() + clock_offset_;
      if (js.header.stamp <= last_stamp_)
        return;
      last_stamp_ = js.header.stamp;
      model_->forwardKinematics(q_, state_);
      calculator_->compute(state_, result_);
      toSelfDistanceMsg(*model_, result_, *distance);
      distance->header.stamp = js.header.stamp;
      distance->header.frame_id = model_->linkName(model_->rootLink());
      distance->joint_state = js;
      if (spoil_)
        spoil_(*distance);
      if (silent_)
        distance.reset();
    }
    joint_states_pub_.publish(js);
    if (distance)
      distance_pub_.publish(SelfDistanceConstPtr(distance));
  }

  void commandCallback(const sensor_msgs::JointState::ConstPtr& msg)
  {
    const int n = model_->dofCount();
    if (msg->position.size() != static_cast<std::size_t>(n) || msg->velocity.size() != static_cast<std::size_t>(n))
      return;
    Command c;
    c.received = ros::WallTime::now();
    c.position = Eigen::Map<const Eigen::VectorXd>(msg->position.data(), n);
    c.velocity = Eigen::Map<const Eigen::VectorXd>(msg->velocity.data(), n);
    std::lock_guard<std::mutex> lock(mutex_);
    if (c.position.allFinite())
      q_ = c.position.cwiseMax(model_->lowerLimits()).cwiseMin(model_->upperLimits());
    commands_.push_back(c);
    if (commands_.size() > 20000)
      commands_.erase(commands_.begin(), commands_.begin() + 10000);
  }
  void intervalsCallback(const TaskIntervals::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_hold_ = msg->hold;
  }
  void rosoutCallback(const rosgraph_msgs::Log::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    log_.push_back(*msg);
  }

  ros::NodeHandle nh_;
  std::shared_ptr<const KinematicModel> model_;
  RobotConfig config_;
  std::unique_ptr<SelfDistanceCalculator> calculator_;
  SelfDistanceResult result_;
  KinematicState state_;
  ros::Publisher joint_states_pub_, distance_pub_, intervals_pub_, center_pub_, target_pub_;
  ros::Subscriber command_sub_, intervals_sub_, rosout_sub_;
  ros::WallTimer timer_;

  std::mutex mutex_;
  Eigen::VectorXd q_;
  ros::Time last_stamp_;
  std::function<void(SelfDistance&)> spoil_;
  bool silent_ = false;
  ros::Duration clock_offset_;
  std::vector<Command> commands_;
  bool last_hold_ = false;
  std::vector<rosgraph_msgs::Log> log_;
};

Robot* robot = nullptr;

// Puts the arm in motion toward a new target `k` (alternating sides, so it always has a way to go).
void startMoving(int k)
{
  const double side = k % 2 == 0 ? 1.0 : -1.0;
  const ros::WallTime since = ros::WallTime::now();
  robot->publishTargetOffset(Eigen::Vector3d(0.15 * side, 0.0, 0.12 * side));
  ASSERT_TRUE(robot->waitFor([&] { return robot->moving(since); }, kWaitTime)) << "the arm does not move";
}

// For kCaseTime after kSettle: every joint_command holds (zero velocity, one position).
void expectHeld(const std::string& what, const ros::WallTime& start)
{
  ros::WallDuration(kCaseTime).sleep();
  const std::vector<Command> held = robot->commandsSince(start + ros::WallDuration(kSettle));
  ASSERT_GT(held.size(), 100u) << what << ": the motion control must keep commanding (a hold)";
  for (const Command& c : held)
  {
    ASSERT_TRUE(c.position.allFinite() && c.velocity.allFinite()) << what;
    EXPECT_EQ(c.velocity.cwiseAbs().maxCoeff(), 0.0) << what << ": moving on a bad input";
    EXPECT_EQ(c.position, held.front().position) << what << ": moving on a bad input";
  }
}

TEST(GuardInput, BadSelfDistanceHoldsEveryDof)
{
  const std::size_t pairs = robot->config().capsules.pairs.size();
  struct Case
  {
    std::string name;
    std::string message;  // what the avoidance's refusal must name
    std::function<void(SelfDistance&)> spoil;
  };
  const std::vector<Case> cases = {
      {"NaN min_distance", "min_distance", [](SelfDistance& m) { m.min_distance = kNan; }},
      {"NaN minimum.distance", "min_distance",
       [](SelfDistance& m) { m.min_distance = m.minimum.distance = kNan; }},
      {"inf min_distance", "min_distance", [](SelfDistance& m) { m.min_distance = m.minimum.distance = kInf; }},
      {"NaN normal", "min_distance", [](SelfDistance& m) { m.minimum.normal.x = kNan; }},
      {"inf closest point", "min_distance", [](SelfDistance& m) { m.minimum.point_b.z = -kInf; }},
      {"NaN pair distance", "pairs[0]",
       [](SelfDistance& m) {
         if (m.pairs.empty())
           m.pairs.push_back(m.minimum);
         m.pairs[0].distance = kNan;
       }},
      {"unknown link", "unknown link", [](SelfDistance& m) { m.minimum.link_b = "l_hnd"; }},
      {"too many pairs", "the model has",
       [pairs](SelfDistance& m) { m.pairs.assign(pairs + 1, m.minimum); }},
      {"stamp not the joint state's", "is not joint_state.header.stamp",
       [](SelfDistance& m) { m.header.stamp += ros::Duration(0.5); }},
      {"zone out of range", "zone", [](SelfDistance& m) { m.zone = 7; }},
  };
  int k = 0;
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.name);
    startMoving(k++);
    const std::size_t log_from = robot->logSize();
    const ros::WallTime start = ros::WallTime::now();
    robot->spoilDistances(c.spoil);
    expectHeld(c.name, start);
    EXPECT_TRUE(robot->lastIntervalsHold()) << c.name << ": task_intervals.hold not set";
    robot->spoilDistances(nullptr);
    EXPECT_TRUE(robot->waitFor([&] { return robot->logged("collision_avoidance", c.message, log_from); }, 2.0))
        << c.name << ": no refusal naming '" << c.message << "'";
    // Valid again: it moves again.
    const ros::WallTime after = ros::WallTime::now();
    EXPECT_TRUE(robot->waitFor([&] { return robot->moving(after); }, kWaitTime)) << c.name << ": no recovery";
  }
}

// While the arm moves (toward target k), `publish_one` sends a bad message as a foreign node
// would, 20 times: the motion control must refuse it with a message naming `message`, and every
// command stays finite.
void expectForeignRefused(int k, const std::string& name, const std::string& message,
                          const std::function<void()>& publish_one)
{
  SCOPED_TRACE(name);
  startMoving(k);
  const std::size_t log_from = robot->logSize();
  const ros::WallTime start = ros::WallTime::now();
  for (int i = 0; i < 20; ++i)
  {
    publish_one();
    ros::WallDuration(0.05).sleep();
  }
  EXPECT_TRUE(robot->waitFor([&] { return robot->logged("motion_control", message, log_from); }, 2.0))
      << name << ": no refusal naming '" << message << "'";
  for (const Command& cmd : robot->commandsSince(start))
    ASSERT_TRUE(cmd.position.allFinite() && cmd.velocity.allFinite()) << name;
}

TEST(GuardInput, ForeignTaskIntervalsAndJointCentersAreRefused)
{
  const std::string left = robot->config().effectors[0].name;
  struct IntervalCase
  {
    std::string name;
    std::string message;  // what the motion control's refusal must name
    std::function<void(TaskIntervals&)> spoil;
  };
  const std::vector<IntervalCase> interval_cases = {
      {"NaN lower", "intervals[0]", [](TaskIntervals& m) { m.intervals[0].lower.x = kNan; }},
      {"inf displacement", "intervals[0]", [](TaskIntervals& m) { m.intervals[0].displacement.y = kInf; }},
      {"upper below zero", "intervals[0]", [](TaskIntervals& m) { m.intervals[0].upper.z = -0.1; }},
      {"NaN target", "intervals[0].target",
       [](TaskIntervals& m) {
         m.intervals[0].has_target = true;
         m.intervals[0].target.x = kNan;
       }},
      {"missing effector", "one per effector", [](TaskIntervals& m) { m.intervals.pop_back(); }},
      {"extra entry", "one per effector", [](TaskIntervals& m) { m.intervals.push_back(m.intervals[0]); }},
      {"unknown effector", "unknown effector", [](TaskIntervals& m) { m.intervals[0].effector = "left_arn"; }},
      {"repeated effector", "repeated",
       [](TaskIntervals& m) { m.intervals[1].effector = m.intervals[0].effector; }},
      {"wrong frame", "header.frame_id", [](TaskIntervals& m) { m.header.frame_id = "elsewhere"; }},
      {"zero stamp", "zero", [](TaskIntervals& m) { m.header.stamp = ros::Time(); }},
      {"stamp far in the past", "before now", [](TaskIntervals& m) { m.header.stamp -= ros::Duration(3600.0); }},
      {"stamp far in the future", "after now", [](TaskIntervals& m) { m.header.stamp += ros::Duration(3600.0); }},
  };
  int k = 0;
  for (const IntervalCase& c : interval_cases)
    expectForeignRefused(k++, c.name, c.message, [&] {
      TaskIntervals msg = robot->validIntervals();
      c.spoil(msg);
      robot->publish(msg);
    });

  struct CenterCase
  {
    std::string name;
    std::string message;
    std::function<void(sensor_msgs::JointState&)> spoil;
  };
  const std::vector<CenterCase> center_cases = {
      {"NaN position", "non-finite", [](sensor_msgs::JointState& m) { m.position[0] = kNan; }},
      {"unknown name", "missing", [](sensor_msgs::JointState& m) { m.name[0] = "no_such_joint"; }},
      {"fewer positions", "joint names but", [](sensor_msgs::JointState& m) { m.position.pop_back(); }},
      {"zero stamp", "zero", [](sensor_msgs::JointState& m) { m.header.stamp = ros::Time(); }},
      {"stamp far in the future", "after now",
       [](sensor_msgs::JointState& m) { m.header.stamp += ros::Duration(3600.0); }},
  };
  for (const CenterCase& c : center_cases)
    expectForeignRefused(k++, c.name, c.message, [&] {
      sensor_msgs::JointState msg = robot->validCenter();
      c.spoil(msg);
      robot->publish(msg);
    });
}

// A driver whose clock runs ahead of this host's by more than guard_timeout (within the input
// checks' max_stamp_offset): its joint states, and the avoidance outputs computed from them, are
// stamped in the future. The control cannot age its guard, so it holds and says clock skew; it
// moves again once the clocks agree (after the stamps, which went back, are newer again).
TEST(GuardInput, FutureStampsHoldAsClockSkew)
{
  startMoving(0);
  const std::size_t log_from = robot->logSize();
  const ros::WallTime start = ros::WallTime::now();
  const double ahead = 1.0;
  robot->setClockOffset(ahead);
  ros::WallDuration(kSettle + kCaseTime).sleep();
  const std::vector<Command> held = robot->commandsSince(start + ros::WallDuration(kSettle));
  robot->setClockOffset(0.0);
  ASSERT_GT(held.size(), 100u);
  for (const Command& c : held)
    ASSERT_EQ(c.velocity.cwiseAbs().maxCoeff(), 0.0) << "moving on outputs stamped in the future";
  EXPECT_TRUE(robot->waitFor([&] { return robot->logged("motion_control", "clock skew", log_from); }, 2.0));
  const ros::WallTime after = ros::WallTime::now();
  EXPECT_TRUE(robot->waitFor([&] { return robot->moving(after); }, kWaitTime)) << "no recovery";
}

// A refused output never freshens the guard: with the avoidance silent, fresh-stamped but bad
// task_intervals (and valid joint centers) from a foreign node must not keep the robot moving.
TEST(GuardInput, RefusedOutputsDoNotKeepADeadGuardAlive)
{
  startMoving(1);
  const ros::WallTime start = ros::WallTime::now();
  robot->silenceDistances(true);
  while (ros::WallTime::now() < start + ros::WallDuration(kSettle + kCaseTime))
  {
    TaskIntervals intervals = robot->validIntervals();
    intervals.intervals[0].lower.x = kNan;
    robot->publish(intervals);
    robot->publish(robot->validCenter());
    ros::WallDuration(0.002).sleep();
  }
  const std::vector<Command> held = robot->commandsSince(start + ros::WallDuration(kSettle));
  robot->silenceDistances(false);
  ASSERT_GT(held.size(), 10u);
  for (const Command& c : held)
    ASSERT_EQ(c.velocity.cwiseAbs().maxCoeff(), 0.0) << "moving on refused guard outputs";
  const ros::WallTime after = ros::WallTime::now();
  EXPECT_TRUE(robot->waitFor([&] { return robot->moving(after); }, kWaitTime)) << "no recovery";
}

}  // namespace
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "guard_input_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  self_collision_avoidance::robot = new self_collision_avoidance::Robot();  // never destroyed: spinner threads
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
