// rostest of MotionControlNodelet + KinematicSimNodelet over real topics. The wrist
// positions are computed here from the published joint states with the core's forward
// kinematics. The tests run in order on one robot; each starts from wherever the last left it.
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/experiment/target_run.h>

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Empty.h>
#include <geometry_msgs/TransformStamped.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
namespace
{
constexpr double kReachTolerance = 1e-3;  // m: reached within 1 mm

class Harness
{
public:
  Harness() : tf_listener_(tf_buffer_)
  {
    LoadedRobot robot = loadRobot(nh_);
    model_ = robot.model;
    config_ = robot.config;
    control_ = parseMotionControlConfig(robot.yaml["motion_control"], *model_, "motion_control");
    state_ = model_->makeState();
    lower_ = model_->lowerLimits();
    upper_ = model_->upperLimits();
    vmax_ = model_->velocityLimits();
    for (const Effector& e : config_.effectors)
    {
      target_pubs_.push_back(nh_.advertise<geometry_msgs::PointStamped>(e.name + "/" + names::kTargetSuffix, 1, true));
      clear_pubs_.push_back(nh_.advertise<std_msgs::Empty>(e.name + "/" + names::kClearTargetSuffix, 1));
    }
    stop_pub_ = nh_.advertise<std_msgs::Bool>(names::kEmergencyStop, 1, true);
    joint_states_sub_ = nh_.subscribe(names::kJointStates, 100, &Harness::jointStateCallback, this,
                                      ros::TransportHints().tcpNoDelay());
    walk_sub_ = nh_.subscribe(names::kWalkRequest, 100, &Harness::walkCallback, this);
    command_sub_ = nh_.subscribe(names::kJointCommand, 100, &Harness::commandCallback, this);
  }

  const KinematicModel& model() const { return *model_; }
  const RobotConfig& config() const { return config_; }
  const MotionControlConfig& control() const { return control_; }
  tf2_ros::Buffer& tf() { return tf_buffer_; }

  // A frame fixed in the world (what static_transform_publisher would publish; Debian's tf2_ros
  // package ships no such executable): odom <- child.
  void publishStaticFrame(const std::string& child, const Eigen::Isometry3d& pose)
  {
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = "odom";
    t.child_frame_id = child;
    t.transform.translation.x = pose.translation().x();
    t.transform.translation.y = pose.translation().y();
    t.transform.translation.z = pose.translation().z();
    const Eigen::Quaterniond r(pose.linear());
    t.transform.rotation.x = r.x();
    t.transform.rotation.y = r.y();
    t.transform.rotation.z = r.z();
    t.transform.rotation.w = r.w();
    static_broadcaster_.sendTransform(t);
  }
  int dof(const std::string& name) const { return model_->dofIndex(name); }
  int effector(const std::string& name) const
  {
    for (std::size_t i = 0; i < config_.effectors.size(); ++i)
      if (config_.effectors[i].name == name)
        return static_cast<int>(i);
    return -1;
  }

  bool waitForJointStates(double timeout)
  {
    return waitUntil([&] { return messages() > 10; }, timeout);
  }
  long messages()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  Eigen::VectorXd q()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return q_;
  }
  Eigen::Vector3d wrist(int effector, const Eigen::VectorXd& q)
  {
    model_->forwardKinematics(q, state_);
    return state_.link_poses[static_cast<std::size_t>(config_.effectors[effector].link_index)].translation();
  }
  Eigen::Vector3d wrist(int effector) { return wrist(effector, q()); }
  Eigen::Isometry3d linkPose(const std::string& link, const Eigen::VectorXd& q)
  {
    model_->forwardKinematics(q, state_);
    return state_.link_poses[static_cast<std::size_t>(model_->linkIndex(link))];
  }

  // Polls `done` every 10 ms until it holds or `timeout` seconds (ROS time) pass.
  bool waitUntil(const std::function<bool()>& done, double timeout)
  {
    const ros::Time end = ros::Time::now() + ros::Duration(timeout);
    while (ros::ok() && ros::Time::now() < end)
    {
      if (done())
        return true;
      ros::Duration(0.01).sleep();
    }
    return done();
  }

  // The wrist speed (m/s) over the last `window` seconds of joint states.
  double wristSpeed(int effector, double window)
  {
    const Eigen::Vector3d a = wrist(effector);
    const ros::Time t0 = ros::Time::now();
    ros::Duration(window).sleep();
    const Eigen::Vector3d b = wrist(effector);
    return (b - a).norm() / (ros::Time::now() - t0).toSec();
  }

  // Waits until every DOF has moved less than `tolerance` over 0.2 s.
  bool waitForStillness(double tolerance, double timeout)
  {
    return waitUntil(
        [&] {
          const Eigen::VectorXd a = q();
          ros::Duration(0.2).sleep();
          return (q() - a).cwiseAbs().maxCoeff() < tolerance;
        },
        timeout);
  }

  void publishTarget(int effector, const Eigen::Vector3d& p, const std::string& frame,
                     const ros::Time& stamp = ros::Time())
  {
    geometry_msgs::PointStamped msg;
    msg.header.frame_id = frame;  // stamp 0: the latest transform, as `rostopic pub` sends it
    msg.header.stamp = stamp;
    msg.point.x = p.x();
    msg.point.y = p.y();
    msg.point.z = p.z();
    target_pubs_[static_cast<std::size_t>(effector)].publish(msg);
  }
  void clearTargets()
  {
    for (auto& pub : clear_pubs_)
      pub.publish(std_msgs::Empty());
  }
  void setEmergencyStop(bool stop)
  {
    std_msgs::Bool msg;
    msg.data = stop;
    stop_pub_.publish(msg);
  }
  // Waits until the nodelet subscribes to our publishers.
  bool waitForSubscribers(double timeout)
  {
    return waitUntil(
        [&] {
          for (auto& pub : target_pubs_)
            if (pub.getNumSubscribers() == 0)
              return false;
          for (auto& pub : clear_pubs_)
            if (pub.getNumSubscribers() == 0)
              return false;
          return stop_pub_.getNumSubscribers() >= 1;  // the manager (one connection per process)
        },
        timeout);
  }

  // Walk requests seen since the last reset.
  void resetWalkRecord()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    walk_max_speed_ = 0.0;
    walk_last_speed_ = 0.0;
  }
  double walkMaxSpeed()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return walk_max_speed_;
  }
  double walkLastSpeed()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return walk_last_speed_;
  }

  // joint_command since the last reset: the largest position change from the first one and the
  // largest |velocity|.
  void resetCommandRecord()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    first_command_.resize(0);
    command_motion_ = 0.0;
    command_speed_ = 0.0;
    commands_ = 0;
  }
  void commandRecord(double& motion, double& speed, long& count)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    motion = command_motion_;
    speed = command_speed_;
    count = commands_;
  }

  long limitViolations(std::string& first)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    first = first_violation_;
    return violations_;
  }

private:
  void jointStateCallback(const sensor_msgs::JointState::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++messages_;
    if (msg->name.size() != static_cast<std::size_t>(model_->dofCount()) || msg->position.size() != msg->name.size())
    {
      recordViolation("joint state of the wrong size");
      return;
    }
    Eigen::VectorXd q(model_->dofCount());
    for (std::size_t i = 0; i < msg->name.size(); ++i)
    {
      const int d = model_->dofIndex(msg->name[i]);
      if (d < 0)
      {
        recordViolation("unknown joint " + msg->name[i]);
        return;
      }
      q[d] = msg->position[i];
      const double v = i < msg->velocity.size() ? msg->velocity[i] : 0.0;
      if (!std::isfinite(q[d]) || q[d] < lower_[d] || q[d] > upper_[d] || !std::isfinite(v) ||
          std::abs(v) > vmax_[d] * (1 + 1e-9))
      {
        std::ostringstream out;
        out << msg->name[i] << " = " << q[d] << " (limits [" << lower_[d] << ", " << upper_[d] << "]), velocity " << v
            << " (limit " << vmax_[d] << ")";
        recordViolation(out.str());
      }
    }
    q_ = q;
  }
  void walkCallback(const geometry_msgs::TwistStamped::ConstPtr& msg)
  {
    // Per walking DOF (x, y in m/s, yaw in rad/s): the largest magnitude.
    const double speed = std::max({std::abs(msg->twist.linear.x), std::abs(msg->twist.linear.y),
                                   std::abs(msg->twist.angular.z)});
    std::lock_guard<std::mutex> lock(mutex_);
    walk_max_speed_ = std::max(walk_max_speed_, speed);
    walk_last_speed_ = speed;
  }
  void commandCallback(const sensor_msgs::JointState::ConstPtr& msg)
  {
    const Eigen::Map<const Eigen::VectorXd> position(msg->position.data(), static_cast<Eigen::Index>(msg->position.size()));
    const Eigen::Map<const Eigen::VectorXd> velocity(msg->velocity.data(), static_cast<Eigen::Index>(msg->velocity.size()));
    std::lock_guard<std::mutex> lock(mutex_);
    ++commands_;
    if (first_command_.size() == 0)
      first_command_ = position;
    if (position.size() == first_command_.size())
      command_motion_ = std::max(command_motion_, (position - first_command_).cwiseAbs().maxCoeff());
    if (velocity.size() > 0)
      command_speed_ = std::max(command_speed_, velocity.cwiseAbs().maxCoeff());
  }
  void recordViolation(const std::string& what)
  {
    if (violations_++ == 0)
      first_violation_ = what;
  }

  ros::NodeHandle nh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  std::shared_ptr<const KinematicModel> model_;
  RobotConfig config_;
  MotionControlConfig control_;
  KinematicState state_;
  Eigen::VectorXd lower_, upper_, vmax_;
  std::vector<ros::Publisher> target_pubs_;
  std::vector<ros::Publisher> clear_pubs_;
  ros::Publisher stop_pub_;
  ros::Subscriber joint_states_sub_;
  ros::Subscriber walk_sub_;
  ros::Subscriber command_sub_;

  std::mutex mutex_;
  long messages_ = 0;
  Eigen::VectorXd q_;
  long violations_ = 0;
  std::string first_violation_;
  double walk_max_speed_ = 0.0;
  double walk_last_speed_ = 0.0;
  Eigen::VectorXd first_command_;
  double command_motion_ = 0.0;
  double command_speed_ = 0.0;
  long commands_ = 0;
};

Harness* harness = nullptr;

// A wrist position the arm reaches without walking: the rest posture, arm raised forward, in
// the robot's current place.
Eigen::Vector3d reachablePoint(int effector, double shoulder_pitch, double elbow)
{
  Harness& h = *harness;
  Eigen::VectorXd q = h.q();
  const Eigen::VectorXd& rest = h.config().rest_posture;
  for (int i = 0; i < q.size(); ++i)
    if (h.model().dofs()[i].name.rfind("walk_", 0) != 0)
      q[i] = rest[i];
  const std::string side = h.config().effectors[effector].name == "left_arm" ? "l_" : "r_";
  q[h.dof(side + "shoulder_pitch")] = shoulder_pitch;
  q[h.dof(side + "elbow")] = elbow;
  return h.wrist(effector, q);
}

bool reached(int effector, const Eigen::Vector3d& p) { return (harness->wrist(effector) - p).norm() < kReachTolerance; }

void backToRest()
{
  harness->clearTargets();
  ASSERT_TRUE(harness->waitForStillness(1e-6, 30.0)) << "the robot does not come to rest";
}

// ---------------------------------------------------------------------------------------------
TEST(MotionControl, StartsAtTheRestPostureAndHolds)
{
  Harness& h = *harness;
  ASSERT_TRUE(h.waitForJointStates(30.0)) << "no joint_states from the simulator";
  ASSERT_TRUE(h.waitForSubscribers(30.0)) << "the nodelets do not subscribe";
  ASSERT_TRUE(h.waitForStillness(1e-9, 10.0));
  EXPECT_LT((h.q() - h.config().rest_posture).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(MotionControl, ReachesReachableTargetsWithinOneMillimetre)
{
  Harness& h = *harness;
  const int left = h.effector("left_arm");
  const int right = h.effector("right_arm");
  const Eigen::Vector3d p_left = reachablePoint(left, -1.0, -0.7);
  const Eigen::Vector3d p_right = reachablePoint(right, -0.6, -1.2);
  const double d_left = (p_left - h.wrist(left)).norm();
  const double d_right = (p_right - h.wrist(right)).norm();
  ASSERT_GT(d_left, 0.1);
  const ros::Time start = ros::Time::now();
  h.publishTarget(left, p_left, "odom");
  h.publishTarget(right, p_right, "odom");
  EXPECT_TRUE(h.waitUntil([&] { return reached(left, p_left) && reached(right, p_right); }, 20.0))
      << "left error " << (h.wrist(left) - p_left).norm() << " m, right " << (h.wrist(right) - p_right).norm();
  std::printf("reached both targets (%.3f m, %.3f m away) in %.2f s\n", d_left, d_right,
              (ros::Time::now() - start).toSec());
  ASSERT_TRUE(h.waitForStillness(1e-7, 10.0));
  EXPECT_LT((h.wrist(left) - p_left).norm(), 1e-5);
  EXPECT_LT((h.wrist(right) - p_right).norm(), 1e-5);
  EXPECT_LT(std::abs(h.q()[h.dof("walk_x")]), 1e-12) << "a reachable target needs no walking";
}

TEST(MotionControl, TargetInAStaticFrameLandsInTheRightPlace)
{
  Harness& h = *harness;
  ros::NodeHandle pnh("~");
  double x = 0, y = 0, z = 0, yaw = 0;
  ASSERT_TRUE(pnh.getParam("frame_x", x) && pnh.getParam("frame_y", y) && pnh.getParam("frame_z", z) &&
              pnh.getParam("frame_yaw", yaw));
  // odom <- sca_test_frame, from the numbers given to static_transform_publisher.
  const Eigen::Isometry3d frame = Eigen::Translation3d(x, y, z) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  const int left = h.effector("left_arm");
  const Eigen::Vector3d p = reachablePoint(left, -0.8, -1.1);
  const Eigen::Vector3d in_frame = frame.inverse() * p;
  ASSERT_GT((in_frame - p).norm(), 0.1) << "the frames must differ for the test to mean anything";
  h.publishStaticFrame("sca_test_frame", frame);
  ASSERT_TRUE(h.waitUntil([&] { return h.tf().canTransform("odom", "sca_test_frame", ros::Time(0)); }, 10.0));
  h.publishTarget(left, in_frame, "sca_test_frame");
  EXPECT_TRUE(h.waitUntil([&] { return reached(left, p); }, 20.0)) << "error " << (h.wrist(left) - p).norm();
}

TEST(MotionControl, TargetInTheRobotsBaseFrameLandsInTheRightPlace)
{
  Harness& h = *harness;
  ASSERT_TRUE(h.waitForStillness(1e-7, 10.0));
  const int right = h.effector("right_arm");
  const Eigen::Vector3d p = reachablePoint(right, -1.1, -0.5);
  // The base pose from our own forward kinematics of the latest joint states; tf
  // (robot_state_publisher) must agree with it before the nodelet can use it. Compared with the
  // joint states of each poll, not of one moment: the body DOFs may still settle after the
  // previous reach below waitForStillness's tolerance, and a pose taken once could then never
  // match again (and the wait would time out, e.g. on a slow sanitizer build).
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d tf_base = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const bool agreed = h.waitUntil(
      [&] {
        base = h.linkPose("base_link", h.q());
        try
        {
          const auto t = h.tf().lookupTransform("odom", "base_link", ros::Time(0));
          tf_base = Eigen::Vector3d(t.transform.translation.x, t.transform.translation.y, t.transform.translation.z);
          return (tf_base - base.translation()).cwiseAbs().maxCoeff() < 1e-6;
        }
        catch (const tf2::TransformException&)
        {
          return false;
        }
      },
      10.0);
  ASSERT_TRUE(agreed) << "tf odom -> base_link (" << tf_base.transpose() << ") against the joint states' ("
                      << base.translation().transpose() << ")";
  const Eigen::Vector3d in_base = base.inverse() * p;
  h.publishTarget(right, in_base, "base_link");
  EXPECT_TRUE(h.waitUntil([&] { return reached(right, p); }, 20.0)) << "error " << (h.wrist(right) - p).norm();
}

TEST(MotionControl, NonFiniteAndUntransformableTargetsAreRefused)
{
  Harness& h = *harness;
  ASSERT_TRUE(h.waitForStillness(1e-7, 10.0));
  const int left = h.effector("left_arm");
  const Eigen::Vector3d before = h.wrist(left);
  h.publishTarget(left, Eigen::Vector3d(std::nan(""), 0.0, 1.0), "odom");
  ros::Duration(0.3).sleep();
  h.publishTarget(left, Eigen::Vector3d(0.3, 0.2, 1.0), "no_such_frame");
  ros::Duration(0.3).sleep();
  h.publishTarget(left, Eigen::Vector3d(0.3, 0.2, 1.0), "");
  ros::Duration(0.5).sleep();
  EXPECT_LT((h.wrist(left) - before).norm(), 1e-6) << "the last valid target stays";
  EXPECT_TRUE(h.q().allFinite());
}

TEST(MotionControl, InfiniteFarAndBadlyStampedTargetsAreRefused)
{
  // Bad targets: +-inf coordinates, a point 100 m away (the robot would walk off), stamps an hour in
  // the past or future (in the root frame, where no transform would catch them): each refused,
  // the last valid target stays, the robot neither moves nor walks.
  Harness& h = *harness;
  ASSERT_TRUE(h.waitForStillness(1e-7, 10.0));
  const int left = h.effector("left_arm");
  const Eigen::Vector3d before = h.wrist(left);
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d elsewhere = reachablePoint(left, -1.1, -0.7);
  ASSERT_GT((elsewhere - before).norm(), 0.05) << "the refused targets must differ from the current one";
  h.resetWalkRecord();
  h.publishTarget(left, Eigen::Vector3d(inf, 0.0, 1.0), "odom");
  ros::Duration(0.3).sleep();
  h.publishTarget(left, Eigen::Vector3d(0.3, -inf, 1.0), "odom");
  ros::Duration(0.3).sleep();
  h.publishTarget(left, before + Eigen::Vector3d(100.0, 0.0, 0.0), "odom");
  ros::Duration(0.3).sleep();
  h.publishTarget(left, elsewhere, "odom", ros::Time::now() - ros::Duration(3600.0));
  ros::Duration(0.3).sleep();
  h.publishTarget(left, elsewhere, "odom", ros::Time::now() + ros::Duration(3600.0));
  ros::Duration(0.8).sleep();
  EXPECT_LT((h.wrist(left) - before).norm(), 1e-6) << "the last valid target stays";
  EXPECT_EQ(h.walkMaxSpeed(), 0.0) << "it walked";
  EXPECT_TRUE(h.q().allFinite());
}

TEST(MotionControl, TargetFloodAt10kHzIsHarmless)
{
  // A flood: 10000 targets in about a second, alternating between two points: the nodelet keeps
  // up (queue of one), the command stays within the velocity limits (NoPublishedJointState-
  // ViolatedALimit checks every state) and the last target is reached.
  Harness& h = *harness;
  backToRest();
  const int left = h.effector("left_arm");
  const Eigen::Vector3d a = reachablePoint(left, -0.8, -1.0);
  const Eigen::Vector3d b = reachablePoint(left, -1.0, -0.8);
  h.resetCommandRecord();
  const ros::WallTime start = ros::WallTime::now();
  constexpr int kFlood = 10000;
  for (int k = 0; k < kFlood; ++k)
  {
    h.publishTarget(left, k % 2 == 0 ? a : b, "odom");
    const ros::WallTime next = start + ros::WallDuration(1e-4 * (k + 1));
    const ros::WallDuration wait = next - ros::WallTime::now();
    if (wait > ros::WallDuration(0))
      wait.sleep();
  }
  std::printf("%d targets in %.2f s\n", kFlood, (ros::WallTime::now() - start).toSec());
  const Eigen::Vector3d last = (kFlood - 1) % 2 == 0 ? a : b;
  EXPECT_TRUE(h.waitUntil([&] { return reached(left, last); }, 30.0)) << "error " << (h.wrist(left) - last).norm();
  double motion = 0.0, speed = 0.0;
  long commands = 0;
  h.commandRecord(motion, speed, commands);
  EXPECT_GT(commands, 100) << "joint_command stopped during the flood";
  EXPECT_LE(speed, h.model().velocityLimits().maxCoeff() * (1 + 1e-9));
  EXPECT_TRUE(h.q().allFinite());
}

TEST(MotionControl, EmergencyStopHoldsEveryJointUntilReleased)
{
  Harness& h = *harness;
  const int left = h.effector("left_arm");
  const Eigen::Vector3d p = reachablePoint(left, -1.3, -0.4);
  h.setEmergencyStop(true);
  ros::Duration(0.3).sleep();
  const Eigen::VectorXd held = h.q();
  h.resetCommandRecord();
  h.publishTarget(left, p, "odom");
  ros::Duration(1.0).sleep();
  // The controller itself holds (the simulator would hold anyway): constant commands, zero
  // velocity, while the new target waits.
  double motion = 0.0, speed = 0.0;
  long commands = 0;
  h.commandRecord(motion, speed, commands);
  EXPECT_GT(commands, 100) << "the controller keeps commanding during the stop";
  EXPECT_EQ(motion, 0.0) << "a commanded position changed during the emergency stop";
  EXPECT_EQ(speed, 0.0) << "a commanded velocity was not zero during the emergency stop";
  EXPECT_EQ((h.q() - held).cwiseAbs().maxCoeff(), 0.0) << "a joint moved during the emergency stop";
  h.setEmergencyStop(false);
  EXPECT_TRUE(h.waitUntil([&] { return reached(left, p); }, 20.0)) << "error " << (h.wrist(left) - p).norm();
}

// Out of reach (2 m above the shoulder): the wrist ends at the nearest point it can reach (the
// walking DOFs included if it walked), approaching it monotonically unless it walked (no
// oscillation), and the motion dies out.
TEST(MotionControl, OutOfReachTargetEndsAtTheNearestPointWithoutOscillation)
{
  Harness& h = *harness;
  backToRest();
  const int left = h.effector("left_arm");
  const Eigen::Vector3d shoulder = h.linkPose("l_shoulder_pitch_link", h.q()).translation();
  const Eigen::Vector3d target = shoulder + Eigen::Vector3d(0.0, 0.0, 2.0);
  h.resetWalkRecord();
  h.publishTarget(left, target, "odom");
  // Sample the distance every 20 ms for the experiment's time limit (config/experiment.yaml,
  // target_run.time_limit): the last millimetres toward the nearest point of a target this far
  // out of reach take a time constant of about 3 s (the unit test of the same name explains why),
  // and a walk on the way delays them; 25 s were not always enough under the sanitizers.
  const TargetRunConfig judge =
      parseTargetRunConfig(loadYamlFile(std::string(SCA_SOURCE_DIR) + "/config/experiment.yaml")["target_run"],
                           "target_run");
  std::vector<double> distance;
  const ros::Time end = ros::Time::now() + ros::Duration(judge.time_limit);
  while (ros::ok() && ros::Time::now() < end)
  {
    distance.push_back((h.wrist(left) - target).norm());
    ros::Duration(0.02).sleep();
  }
  ASSERT_GT(distance.size(), 100u);
  double max_increase = 0.0;
  for (std::size_t k = 1; k < distance.size(); ++k)
    max_increase = std::max(max_increase, distance[k] - distance[k - 1]);
  h.resetCommandRecord();
  const double speed = h.wristSpeed(left, 1.0);
  double motion = 0.0, joint_speed = 0.0;
  long commands = 0;
  h.commandRecord(motion, joint_speed, commands);
  EXPECT_LT(joint_speed, 1e-3) << "commanded joint velocities still up to this (rad/s, m/s): chatter";
  std::printf("out of reach: distance %.4f m (from %.4f), final speed %.3g m/s, max increase %.3g m\n",
              distance.back(), distance.front(), speed, max_increase);
  if (h.walkMaxSpeed() > 0.0)
  {
    // A walk that does not help releases the hand once to reach again from elsewhere
    // (motion_control.h, Walking): the distance may grow meanwhile, but it ends at the nearest
    // it has been, and settles there (no oscillation).
    EXPECT_LT(distance.back(), *std::min_element(distance.begin(), distance.end()) + 1e-6)
        << "it ended further than it had been";
  }
  else
  {
    EXPECT_LT(max_increase, 1e-6) << "the distance to the target grew: oscillation";
  }
  EXPECT_LT(speed, judge.settle_speed) << "not settled within the experiment's time limit";
  EXPECT_LT(distance.back(), distance.front() - 0.3) << "it did reach up";
  // Nearest reachable point: no DOF that is free to move brings the wrist closer (first-order
  // optimality of the distance over the whole body, the walking DOFs included).
  const Eigen::VectorXd q = h.q();
  const Eigen::Vector3d x = h.wrist(left, q);
  const Eigen::Vector3d direction = (target - x).normalized();
  KinematicState state = h.model().makeState();
  h.model().forwardKinematics(q, state);
  Eigen::MatrixXd J(3, h.model().dofCount());
  h.model().pointJacobian(state, h.config().effectors[left].link_index, x, J);
  // A hand that stalls more than the threshold off horizontally walks under the target: then
  // walking must have ended, and walking on (the base carrying the rest of the horizontal error
  // h, the distance d becoming sqrt(d^2 - h^2)) brings it no closer than the experiment's
  // reach_tolerance, its out_of_reach criterion (docs/method.md, departure 4).
  EXPECT_EQ(h.walkLastSpeed(), 0.0) << "still walking";
  const double h_off = (target - x).head<2>().norm(), d_off = (target - x).norm();
  EXPECT_LT(d_off - std::sqrt(d_off * d_off - h_off * h_off), judge.reach_tolerance)
      << "the wrist is not below the target";
  for (int i = 0; i < J.cols(); ++i)
  {
    const Dof& d = h.model().dofs()[i];
    if (d.name.rfind("walk_", 0) == 0)
      continue;  // what walking on would gain is checked above
    const double rate = direction.dot(J.col(i));
    const bool blocked = (rate > 0 && q[i] >= d.upper - 1e-9) || (rate < 0 && q[i] <= d.lower + 1e-9);
    if (!blocked)
    {
      EXPECT_LT(std::abs(rate), 2e-3) << d.name << " could still bring the wrist closer";
    }
  }
}

// Section IV, walking beyond reach (the paper's Fig. 7, a target inside the body, is
// avoidance_fig7.test): a target 0.5 m in front of what the arm reaches: the robot walks, stops
// walking and reaches it within 1 mm.
TEST(MotionControl, WalksToATargetBeyondReachAndReachesIt)
{
  Harness& h = *harness;
  backToRest();
  const int left = h.effector("left_arm");
  const Eigen::VectorXd q0 = h.q();
  const Eigen::Isometry3d feet = h.linkPose("feet", q0);
  const Eigen::Vector3d forward = feet.linear().col(0);
  const Eigen::Vector3d target = reachablePoint(left, -1.2, -0.6) + 0.5 * forward;
  h.resetWalkRecord();
  h.publishTarget(left, target, "odom");
  const bool ok = h.waitUntil([&] { return reached(left, target) && h.walkLastSpeed() == 0.0; }, 60.0);
  const Eigen::VectorXd q = h.q();
  const Eigen::Vector2d walked(q[h.dof("walk_x")] - q0[h.dof("walk_x")], q[h.dof("walk_y")] - q0[h.dof("walk_y")]);
  std::printf("walked %.3f m, max walk request %.3f, final error %.3g m\n", walked.norm(), h.walkMaxSpeed(),
              (h.wrist(left) - target).norm());
  EXPECT_TRUE(ok) << "error " << (h.wrist(left) - target).norm() << " m, walk request " << h.walkLastSpeed();
  EXPECT_GT(h.walkMaxSpeed(), 0.0) << "it never walked";
  EXPECT_LE(h.walkMaxSpeed(), std::max(h.control().walking.max_speed, h.control().walking.max_yaw_rate) + 1e-12)
      << "walking faster than configured";
  EXPECT_GT(walked.dot(forward.head<2>()), 0.2) << "it did not walk toward the target";
  // Walking has stopped: the base stands still while the arm holds the target.
  ros::Duration(0.5).sleep();
  EXPECT_EQ(h.walkLastSpeed(), 0.0);
  EXPECT_LT((h.wrist(left) - target).norm(), kReachTolerance);
  backToRest();
}

TEST(MotionControl, NoPublishedJointStateViolatedALimit)
{
  std::string first;
  const long violations = harness->limitViolations(first);
  std::printf("%ld joint states checked\n", harness->messages());
  EXPECT_GT(harness->messages(), 10000);
  EXPECT_EQ(violations, 0) << "first: " << first;
}

}  // namespace
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "motion_control_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  auto harness = std::make_unique<self_collision_avoidance::Harness>();
  self_collision_avoidance::harness = harness.get();
  const int result = RUN_ALL_TESTS();
  // No callback may run into a destroyed harness.
  spinner.stop();
  ros::shutdown();
  self_collision_avoidance::harness = nullptr;
  harness.reset();
  return result;
}
