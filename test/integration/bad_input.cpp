// rostest of bad joint states, nodes of bad_input.test (mode pipeline: self distance,
// collision avoidance and motion control get joint_states) and bad_input_avoidance.test (mode
// avoidance: the collision avoidance alone gets self_distance messages whose joint_state field
// carries the bad cases). This node is the robot: it publishes valid joint states at 500 Hz
// (following joint_command, as the simulator would) and, between them, each bad case for 1.2 s
// (longer than the nodelets' 1 s message throttle, so each case's message shows).
//
// Checked on every output: computed only from valid joint states (the stamp of a joint_command,
// self_distance and avoidance_state is one of a valid state; a self_distance's joint_state is
// that state's q), finite, velocities within the limits, and |joint_command - q| <= velocity
// limit x control period for the q it was computed from (no jump); and on /rosout: per case, a
// message from each nodelet naming the problem.
#include <self_collision_avoidance/AvoidanceState.h>
#include <self_collision_avoidance/SelfDistance.h>
#include <self_collision_avoidance/TaskIntervals.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/ros/avoidance_parameters.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/self_distance_conversions.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/self_distance.h>

#include <dynamic_reconfigure/BoolParameter.h>
#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/DoubleParameter.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <dynamic_reconfigure/StrParameter.h>
#include <geometry_msgs/PointStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/JointState.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
namespace
{
constexpr double kPublishRate = 500.0;  // Hz, valid joint states
constexpr double kCaseTime = 1.5;       // s per bad case (> the 1 s message throttle)
constexpr double kBadPeriod = 0.02;     // s between the bad messages of a case (all through it)
constexpr double kJump = 0.3;           // rad: a bad state's l_elbow differs this much from the valid one

struct BadCase
{
  std::string name;
  std::string message;  // what the refusal must say
  // Makes the bad message from a valid one (names, positions in model order, valid stamp) and the
  // stamp of a valid state every nodelet under test has demonstrably accepted (an output carries
  // it): a repeat of it is a duplicate for each of them, whichever messages their queues dropped.
  std::function<void(sensor_msgs::JointState&, const ros::Time& accepted)> make;
};

class Harness
{
public:
  explicit Harness(bool pipeline) : pipeline_(pipeline)
  {
    LoadedRobot robot = loadRobot(nh_);
    model_ = robot.model;
    config_ = robot.config;
    control_ = parseMotionControlConfig(robot.yaml["motion_control"], *model_, "motion_control");
    calculator_ = std::make_unique<SelfDistanceCalculator>(*model_, config_.capsules, config_.zones);
    result_ = calculator_->makeResult();
    state_ = model_->makeState();
    q_ = config_.rest_posture;
    lower_ = model_->lowerLimits();
    upper_ = model_->upperLimits();
    vmax_ = model_->velocityLimits();
    if (pipeline_)
    {
      joint_states_pub_ = nh_.advertise<sensor_msgs::JointState>(names::kJointStates, 100);
      command_sub_ = nh_.subscribe(names::kJointCommand, 1000, &Harness::commandCallback, this,
                                   ros::TransportHints().tcpNoDelay());
      distance_sub_ = nh_.subscribe(names::kSelfDistance, 1000, &Harness::distanceCallback, this,
                                    ros::TransportHints().tcpNoDelay());
      target_pub_ = nh_.advertise<geometry_msgs::PointStamped>(config_.effectors[0].name + "/" + names::kTargetSuffix,
                                                               1, true);
    }
    else
    {
      distance_pub_ = nh_.advertise<SelfDistance>(names::kSelfDistance, 100);
    }
    state_sub_ = nh_.subscribe(names::kAvoidanceState, 1000, &Harness::avoidanceCallback, this,
                               ros::TransportHints().tcpNoDelay());
    intervals_sub_ = nh_.subscribe(names::kTaskIntervals, 100, &Harness::intervalsCallback, this);
    rosout_sub_ = nh_.subscribe("/rosout", 1000, &Harness::rosoutCallback, this);
    timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / kPublishRate),
                                 [this](const ros::WallTimerEvent&) { publishValid(); });
  }

  const KinematicModel& model() const { return *model_; }
  const RobotConfig& config() const { return config_; }
  bool pipeline() const { return pipeline_; }

  bool waitFor(const std::function<bool()>& done, double timeout)
  {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::ok() && ros::WallTime::now() < end)
    {
      if (done())
        return true;
      ros::WallDuration(0.01).sleep();
    }
    return done();
  }

  void publishTarget(const Eigen::Vector3d& p)
  {
    geometry_msgs::PointStamped msg;
    msg.header.frame_id = model_->linkName(model_->rootLink());
    msg.point = toPointMsg(p);
    target_pub_.publish(msg);
  }
  Eigen::Vector3d wrist(const Eigen::VectorXd& q)
  {
    model_->forwardKinematics(q, state_);
    return state_.link_poses[static_cast<std::size_t>(config_.effectors[0].link_index)].translation();
  }

  // Publishes the bad case (built from the current valid state) now.
  void publishBad(const BadCase& c)
  {
    // Stamped and published with no valid state in between: else a valid state stamped later but
    // published first (the valid timer runs on another thread, and building the bad message takes
    // a self-distance computation here) gets this one refused for its stamp instead of for the
    // field the case makes bad.
    std::lock_guard<std::mutex> order(publish_order_mutex_);
    sensor_msgs::JointState js;
    ros::Time last;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      toJointStateMsg(*model_, q_, js);
      last = pipeline_ ? std::min(last_command_stamp_, last_distance_stamp_) : last_state_stamp_;
      case_ = c.name;
    }
    js.header.stamp = ros::Time::now();
    c.make(js, last);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      bad_stamps_[js.header.stamp] = c.name;
    }
    publish(js);
  }

  struct Counts
  {
    long commands = 0, distances = 0, states = 0, violations = 0;
    std::string first_violation;
  };
  Counts counts()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return {commands_, distances_, states_, violations_, first_violation_};
  }
  // /rosout messages received so far.
  std::size_t logSize()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_.size();
  }
  // A /rosout message from `file` (a nodelet's source file) containing `text`, among those
  // received after the first `from`.
  bool logged(const std::string& file, const std::string& text, std::size_t from = 0)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = from; i < log_.size(); ++i)
      if (log_[i].file.find(file) != std::string::npos && log_[i].msg.find(text) != std::string::npos)
        return true;
    return false;
  }

private:
  void publish(const sensor_msgs::JointState& js)
  {
    if (pipeline_)
    {
      joint_states_pub_.publish(js);
      return;
    }
    // As the self distance nodelet would publish it, computed at the valid q (a bad joint_state
    // field must be refused by the avoidance itself).
    SelfDistancePtr msg(new SelfDistance);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      model_->forwardKinematics(q_, state_);
      calculator_->compute(state_, result_);
      toSelfDistanceMsg(*model_, result_, *msg);
    }
    msg->header.stamp = js.header.stamp;
    msg->header.frame_id = model_->linkName(model_->rootLink());
    msg->joint_state = js;
    distance_pub_.publish(SelfDistanceConstPtr(msg));
  }

  void publishValid()
  {
    std::lock_guard<std::mutex> order(publish_order_mutex_);  // see publishBad
    sensor_msgs::JointState js;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      toJointStateMsg(*model_, q_, js);
      js.header.stamp = ros::Time::now();
      if (js.header.stamp <= last_valid_)
        return;
      last_valid_ = js.header.stamp;
      valid_[js.header.stamp] = q_;
      while (valid_.size() > 5000)
        valid_.erase(valid_.begin());
    }
    publish(js);
  }

  // Under mutex_: the valid q published with `stamp`, or null.
  const Eigen::VectorXd* validAt(const ros::Time& stamp) const
  {
    const auto found = valid_.find(stamp);
    return found == valid_.end() ? nullptr : &found->second;
  }
  void violation(const std::string& what)
  {
    if (violations_++ == 0)
      first_violation_ = "[" + case_ + "] " + what;
  }
  void checkFromValid(const std::string& topic, const ros::Time& stamp)
  {
    const auto bad = bad_stamps_.find(stamp);
    if (bad != bad_stamps_.end() && !validAt(stamp))
      violation(topic + " computed from the refused joint state '" + bad->second + "'");
  }

  void commandCallback(const sensor_msgs::JointState::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++commands_;
    const int n = model_->dofCount();
    if (msg->position.size() != static_cast<std::size_t>(n) || msg->velocity.size() != static_cast<std::size_t>(n))
    {
      violation("joint_command of the wrong size");
      return;
    }
    const Eigen::Map<const Eigen::VectorXd> position(msg->position.data(), n);
    const Eigen::Map<const Eigen::VectorXd> velocity(msg->velocity.data(), n);
    if (!position.allFinite() || !velocity.allFinite())
    {
      violation("joint_command not finite");
      return;
    }
    if ((velocity.cwiseAbs().array() > vmax_.array() * (1 + 1e-9)).any())
      violation("joint_command velocity above its limit");
    checkFromValid(names::kJointCommand, msg->header.stamp);
    const Eigen::VectorXd* q = validAt(msg->header.stamp);
    if (q && msg->header.stamp > last_command_stamp_)
      last_command_stamp_ = msg->header.stamp;
    const double period = 1.0 / control_.control_rate;
    if (q)
    {
      const Eigen::VectorXd q_ref = q->cwiseMax(lower_).cwiseMin(upper_);
      // A step starts at most command_lead velocity steps ahead of its measurement
      // (include/self_collision_avoidance/motion_control.h, step 1), then moves one.
      const double steps = 1.0 + control_.command_lead;
      if (((position - q_ref).cwiseAbs().array() > vmax_.array() * steps * period * (1 + 1e-6) + 1e-12).any())
        violation("joint_command jumps: more than (1 + command_lead) x velocity limit x period from the joint "
                  "state it was computed at");
    }
    else if (!velocity.isZero(0.0))
    {
      violation("joint_command not from a published joint state and not a hold");
    }
    // The robot executes the command (as the kinematic simulator does).
    q_ = position.cwiseMax(lower_).cwiseMin(upper_);
  }

  void distanceCallback(const SelfDistance::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++distances_;
    checkFromValid(names::kSelfDistance, msg->header.stamp);
    if (validAt(msg->header.stamp) && msg->header.stamp > last_distance_stamp_)
      last_distance_stamp_ = msg->header.stamp;
    if (!std::isfinite(msg->min_distance))
      violation("self_distance.min_distance not finite");
    const Eigen::VectorXd* q = validAt(msg->header.stamp);
    const std::vector<double>& p = msg->joint_state.position;
    if (q && (p.size() != static_cast<std::size_t>(q->size()) ||
              !(Eigen::Map<const Eigen::VectorXd>(p.data(), q->size()).array() == q->array()).all()))
      violation("self_distance.joint_state is not the valid joint state of its stamp");
  }

  void avoidanceCallback(const AvoidanceState::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++states_;
    checkFromValid(names::kAvoidanceState, msg->header.stamp);
    if (validAt(msg->header.stamp) && msg->header.stamp > last_state_stamp_)
      last_state_stamp_ = msg->header.stamp;
    if (!std::isfinite(msg->min_distance) || !toEigen(msg->delta_x).allFinite() ||
        !toEigen(msg->virtual_force).allFinite() || !std::isfinite(msg->delta_q_norm))
      violation("avoidance_state not finite");
    if (msg->emergency_stop)
      violation("emergency stop at the valid postures: " + msg->reason);
  }

  void intervalsCallback(const TaskIntervals::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const EffectorTaskInterval& i : msg->intervals)
      if (!toEigen(i.lower).allFinite() || !toEigen(i.upper).allFinite() || !toEigen(i.displacement).allFinite())
        violation("task_intervals not finite");
  }

  void rosoutCallback(const rosgraph_msgs::Log::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    log_.push_back(*msg);
  }

  const bool pipeline_;
  ros::NodeHandle nh_;
  std::shared_ptr<const KinematicModel> model_;
  RobotConfig config_;
  MotionControlConfig control_;
  std::unique_ptr<SelfDistanceCalculator> calculator_;
  SelfDistanceResult result_;
  KinematicState state_;
  Eigen::VectorXd lower_, upper_, vmax_;
  ros::Publisher joint_states_pub_, distance_pub_, target_pub_;
  ros::Subscriber command_sub_, distance_sub_, state_sub_, intervals_sub_, rosout_sub_;
  ros::WallTimer timer_;

  std::mutex publish_order_mutex_;  // stamp order = publish order (publishBad, publishValid); taken before mutex_
  std::mutex mutex_;
  Eigen::VectorXd q_;
  ros::Time last_valid_;
  ros::Time last_command_stamp_, last_distance_stamp_, last_state_stamp_;  // of outputs from valid states
  std::map<ros::Time, Eigen::VectorXd> valid_;
  std::map<ros::Time, std::string> bad_stamps_;
  std::string case_ = "valid";
  long commands_ = 0, distances_ = 0, states_ = 0, violations_ = 0;
  std::string first_violation_;
  std::vector<rosgraph_msgs::Log> log_;
};

Harness* harness = nullptr;

std::vector<BadCase> badCases(const KinematicModel& model)
{
  const int elbow = model.dofIndex("l_elbow");
  const double upper = model.dofs()[static_cast<std::size_t>(elbow)].upper;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto jump = [elbow](sensor_msgs::JointState& js) { js.position[static_cast<std::size_t>(elbow)] -= kJump; };
  return {
      {"missing joint", "'l_elbow' is missing",
       [elbow](sensor_msgs::JointState& js, const ros::Time&) {
         js.name.erase(js.name.begin() + elbow);
         js.position.erase(js.position.begin() + elbow);
       }},
      {"unknown name", "'l_elbow' is missing",
       [elbow](sensor_msgs::JointState& js, const ros::Time&) { js.name[static_cast<std::size_t>(elbow)] = "l_elbw"; }},
      {"NaN position", "non-finite position",
       [elbow, nan](sensor_msgs::JointState& js, const ros::Time&) { js.position[static_cast<std::size_t>(elbow)] = nan; }},
      {"inf position", "non-finite position",
       [elbow, inf](sensor_msgs::JointState& js, const ros::Time&) { js.position[static_cast<std::size_t>(elbow)] = inf; }},
      {"-inf position", "non-finite position",
       [elbow, inf](sensor_msgs::JointState& js, const ros::Time&) { js.position[static_cast<std::size_t>(elbow)] = -inf; }},
      {"outside the limits", "outside its limits",
       [elbow, upper](sensor_msgs::JointState& js, const ros::Time&) {
         js.position[static_cast<std::size_t>(elbow)] = upper + 0.5;
       }},
      {"fewer positions", "joint names but",
       [](sensor_msgs::JointState& js, const ros::Time&) { js.position.pop_back(); }},
      {"more positions", "joint names but",
       [](sensor_msgs::JointState& js, const ros::Time&) { js.position.push_back(0.0); }},
      {"out-of-order stamp", "is before the last accepted",
       [jump](sensor_msgs::JointState& js, const ros::Time& last) {
         jump(js);
         js.header.stamp = last - ros::Duration(0.1);
       }},
      // "repeats" or, where newer states were accepted meanwhile, "is before"
      {"duplicate stamp", "the last accepted",
       [jump](sensor_msgs::JointState& js, const ros::Time& last) {
         jump(js);
         js.header.stamp = last;
       }},
      {"stamp far in the future", "after now",
       [jump](sensor_msgs::JointState& js, const ros::Time&) {
         jump(js);
         js.header.stamp += ros::Duration(3600.0);
       }},
      {"stamp far in the past", "before now",
       [jump](sensor_msgs::JointState& js, const ros::Time&) {
         jump(js);
         js.header.stamp -= ros::Duration(3600.0);
       }},
  };
}

TEST(BadInput, EveryBadJointStateIsRefusedWithoutAJumpOrNaN)
{
  Harness& h = *harness;
  ASSERT_TRUE(h.waitFor([&] { return h.counts().states > 100; }, 60.0)) << "no avoidance_state";
  if (h.pipeline())
  {
    ASSERT_TRUE(h.waitFor([&] { return h.counts().commands > 100 && h.counts().distances > 100; }, 30.0))
        << "no joint_command or self_distance";
    // Something to do while the bad states come: the left wrist moves toward a target.
    Eigen::VectorXd q = h.config().rest_posture;
    q[h.model().dofIndex("l_shoulder_pitch")] = -0.9;
    q[h.model().dofIndex("l_elbow")] = -1.0;
    h.publishTarget(h.wrist(q));
  }
  ASSERT_EQ(h.counts().violations, 0) << h.counts().first_violation;

  const std::string nodelet_files[] = {"self_distance_nodelet.cpp", "collision_avoidance_nodelet.cpp",
                                       "motion_control_nodelet.cpp"};
  for (const BadCase& c : badCases(h.model()))
  {
    const Harness::Counts before = h.counts();
    const std::size_t log_from = h.logSize();
    // Bad messages all through the case, so that one reaches each nodelet after its message
    // throttle has opened again.
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(kCaseTime);
    while (ros::WallTime::now() < end)
    {
      h.publishBad(c);
      ros::WallDuration(kBadPeriod).sleep();
    }
    const Harness::Counts after = h.counts();
    EXPECT_EQ(after.violations, before.violations) << c.name << ": " << after.first_violation;
    // The pipeline keeps running on the valid states.
    EXPECT_GT(after.states, before.states) << c.name << ": avoidance_state stopped";
    if (h.pipeline())
    {
      EXPECT_GT(after.commands, before.commands) << c.name << ": joint_command stopped";
      EXPECT_GT(after.distances, before.distances) << c.name << ": self_distance stopped";
    }
    for (const std::string& file : nodelet_files)
    {
      // In the pipeline the avoidance sees only what the self distance accepted.
      if (h.pipeline() == (file == "collision_avoidance_nodelet.cpp"))
        continue;
      EXPECT_TRUE(h.waitFor([&] { return h.logged(file, c.message, log_from); }, 2.0))
          << c.name << ": no message containing \"" << c.message << "\" from " << file;
    }
  }
}

// dynamic_reconfigure of the avoidance: sets the parameter `name` of one type (the Config field
// `list`, e.g. doubles) to `value`; the parameters of that type in force afterwards (none: no service).
template <typename Parameter>
std::map<std::string, decltype(Parameter::value)> reconfigureParameter(
    std::vector<Parameter> dynamic_reconfigure::Config::*list, const std::string& name,
    const decltype(Parameter::value)& value)
{
  dynamic_reconfigure::Reconfigure srv;
  Parameter p;
  p.name = name;
  p.value = value;
  (srv.request.config.*list).push_back(p);
  std::map<std::string, decltype(Parameter::value)> in_force;
  if (!ros::service::waitForService("collision_avoidance/set_parameters", ros::Duration(10.0)) ||
      !ros::service::call("collision_avoidance/set_parameters", srv))
    return in_force;
  for (const Parameter& q : srv.response.config.*list)
    in_force[q.name] = q.value;
  return in_force;
}

std::map<std::string, double> reconfigure(const std::string& name, double value)
{
  return reconfigureParameter(&dynamic_reconfigure::Config::doubles, name, value);
}

std::map<std::string, std::string> reconfigureString(const std::string& name, const std::string& value)
{
  return reconfigureParameter(&dynamic_reconfigure::Config::strs, name, value);
}

TEST(BadInput, ReconfigureWithBadValuesIsRefusedAndTheOldValuesKept)
{
  Harness& h = *harness;
  // A valid change first (so that "old values" are not just the start-up ones), then bad sets.
  std::map<std::string, double> start = reconfigure("spring_constant", 1000.0);
  ASSERT_FALSE(start.empty()) << "no collision_avoidance/set_parameters";
  const double spring = start["spring_constant"] + 100.0;
  std::map<std::string, double> good = reconfigure("spring_constant", spring);
  ASSERT_DOUBLE_EQ(good["spring_constant"], spring);
  // The zones and the red-zone stop are start-up values only: the self distance and the
  // avoidance judge by the same zones, and nothing at run time switches the stop off.
  for (const char* name : {"warning_zone", "yellow_zone", "red_zone", "red_zone_stop"})
    EXPECT_EQ(good.count(name), 0u) << name << " must not be reconfigurable";
  const auto bools =
      reconfigureParameter(&dynamic_reconfigure::Config::bools, "red_zone_stop", false);
  EXPECT_EQ(bools.count("red_zone_stop"), 0u) << "red_zone_stop must not be reconfigurable";
  const struct
  {
    const char* name;
    double value;
    const char* why;
  } bad[] = {{"spring_constant", 0.0, "no spring"},
             {"step_width", 0.0, "no step"},
             {"compliance_scale", 0.0, "no compliance"},
             {"max_displacement", 0.0, "no displacement"}};
  const std::size_t log_from = h.logSize();
  for (const auto& b : bad)
  {
    const std::map<std::string, double> after = reconfigure(b.name, b.value);
    EXPECT_EQ(after, good) << b.why << ": not refused, or the old values changed";
  }
  EXPECT_TRUE(h.waitFor([&] { return h.logged("collision_avoidance_nodelet.cpp", "dynamic_reconfigure refused", log_from); }, 2.0));
  // The avoidance runs on with the old values.
  const long states = h.counts().states;
  EXPECT_TRUE(h.waitFor([&] { return h.counts().states > states + 50; }, 5.0));
  EXPECT_DOUBLE_EQ(reconfigure("spring_constant", start["spring_constant"])["spring_constant"],
                   start["spring_constant"]);
}

// The two enums (pairs, approach_limit) take every name the core knows and refuse any other,
// keeping the value in force (dynamic_reconfigure itself does not check a string's enum).
TEST(BadInput, ReconfigureEnumsTakeTheirNamesAndRefuseOthers)
{
  Harness& h = *harness;
  const std::map<std::string, std::string> start = reconfigureString("approach_limit", "separate");
  ASSERT_EQ(start.count("approach_limit"), 1u) << "no collision_avoidance/set_parameters";
  ASSERT_EQ(start.at("approach_limit"), "separate");
  for (const char* limit : {"all", "against", "separate"})
    EXPECT_EQ(reconfigureString("approach_limit", limit)["approach_limit"], limit);
  for (const char* pairs : {"smallest", "all"})
    EXPECT_EQ(reconfigureString("pairs", pairs)["pairs"], pairs);
  const std::map<std::string, std::string> good = reconfigureString("approach_limit", "against");
  const std::size_t log_from = h.logSize();
  EXPECT_EQ(reconfigureString("approach_limit", "sideways"), good);
  EXPECT_EQ(reconfigureString("pairs", "largest"), good);
  for (const char* message : {"approach_limit: must be 'all', 'against' or 'separate', got 'sideways'",
                              "pairs: must be 'smallest' or 'all', got 'largest'"})
    EXPECT_TRUE(h.waitFor([&] { return h.logged("collision_avoidance_nodelet.cpp", message, log_from); }, 2.0))
        << "no message containing \"" << message << "\"";
  // Back to the values of the start.
  for (const char* name : {"approach_limit", "pairs"})
    EXPECT_EQ(reconfigureString(name, start.at(name))[name], start.at(name)) << name;
}

// The parameter table (ros/avoidance_parameters.h) has a row for every reconfigure entry, and
// each row maps its entry to its own member: a set of values unlike the defaults comes back the
// same through the core's parameters.
TEST(BadInput, EveryReconfigureEntryIsOneRowOfTheParameterTable)
{
  std::vector<std::string> entries;
  for (const auto& description : CollisionAvoidanceConfig::__getParamDescriptions__())
    entries.push_back(description->name);
  std::vector<std::string> rows = avoidanceParameterNames(true);
  std::sort(entries.begin(), entries.end());
  std::sort(rows.begin(), rows.end());
  EXPECT_EQ(rows, entries);

  CollisionAvoidanceConfig config = CollisionAvoidanceConfig::__getDefault__();
  dynamic_reconfigure::Config values;
  config.__toMessage__(values);
  for (std::size_t i = 0; i < values.doubles.size(); ++i)
    values.doubles[i].value = 0.125 * static_cast<double>(i + 1);  // each its own value
  for (dynamic_reconfigure::BoolParameter& b : values.bools)
    b.value = !b.value;
  for (dynamic_reconfigure::StrParameter& s : values.strs)
    s.value = s.name == "pairs" ? (s.value == "all" ? "smallest" : "all") : (s.value == "against" ? "all" : "against");
  ASSERT_TRUE(config.__fromMessage__(values));
  CollisionAvoidanceParams params;
  fromReconfigureConfig(config, params);
  CollisionAvoidanceConfig back = CollisionAvoidanceConfig::__getDefault__();
  toReconfigureConfig(params, back);
  dynamic_reconfigure::Config round_trip;
  back.__toMessage__(round_trip);
  EXPECT_EQ(round_trip.doubles, values.doubles);
  EXPECT_EQ(round_trip.bools, values.bools);
  EXPECT_EQ(round_trip.strs, values.strs);
}

}  // namespace
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "bad_input_test");
  ros::NodeHandle pnh("~");
  std::string mode;
  pnh.param<std::string>("mode", mode, "pipeline");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  // Never destroyed: the spinner threads may still call back into it at exit.
  self_collision_avoidance::harness = new self_collision_avoidance::Harness(mode == "pipeline");
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
