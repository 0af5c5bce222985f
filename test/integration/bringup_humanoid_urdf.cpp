// rostest of a real humanoid URDF through the whole pipeline, as a user starts it:
// bringup.launch urdf:=URDF config:=FILE with the config fit_capsules wrote (Unitree H1 and G1
// fixtures, test/data/h1 and test/data/g1). Their root link floats: the model adds the virtual
// planar base (walk_x, walk_y, walk_yaw) from odom, and the legs are measured only.
// - self_distance publishes on the fitted segments, the rest posture outside the yellow zone,
//   and the simulator publishes odom -> the URDF's root on /tf;
// - joint_command names exactly the commanded DOFs (no leg joint);
// - a free hand target is reached while the legs stay where they are;
// - a hand target on the thigh (a leg segment, measured only) brings the hand into the yellow
//   zone (where the arm reaches the thigh) and the avoidance keeps it out of the red zone
//   without a stop;
// - a target far in front is reached by walking: walk_request moves the base, and the base's
//   transform follows.
#include "avoidance_harness.h"

#include <self_collision_avoidance/SelfDistance.h>

#include <geometry_msgs/TwistStamped.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <set>

namespace self_collision_avoidance
{
namespace test
{
namespace
{
constexpr double kTimeout = 60.0;  // s, generous: real time on a shared machine

// The last message on a topic, thread-safe.
template <typename Msg>
class Latest
{
public:
  Latest(ros::NodeHandle& nh, const std::string& topic) { sub_ = nh.subscribe(topic, 10, &Latest::callback, this); }
  bool have()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return have_;
  }
  Msg last()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_;
  }
  double maxWalkSpeed()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return max_walk_speed_;
  }

private:
  void callback(const typename Msg::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = *msg;
    have_ = true;
    record(*msg);
  }
  void record(const geometry_msgs::TwistStamped& m)
  {
    max_walk_speed_ = std::max(max_walk_speed_, std::hypot(m.twist.linear.x, m.twist.linear.y));
  }
  template <typename Other>
  void record(const Other&)
  {
  }
  ros::Subscriber sub_;
  std::mutex mutex_;
  Msg last_;
  bool have_ = false;
  double max_walk_speed_ = 0.0;
};

AvoidanceHarness& harness()
{
  // Never destroyed: the spinner threads may still call back into it at exit.
  static AvoidanceHarness& h = *new AvoidanceHarness();
  return h;
}

// The listener's callbacks run on the global queue, in the spinner's threads, which main() stops
// before it returns: a listener thread of its own would still copy transforms into freed memory
// while the process exits.
tf2_ros::Buffer& tfBuffer()
{
  static tf2_ros::Buffer& buffer = *new tf2_ros::Buffer();
  static tf2_ros::TransformListener& listener =
      *new tf2_ros::TransformListener(buffer, ros::NodeHandle(), /*spin_thread=*/false);
  (void)listener;
  return buffer;
}

// The commanded DOFs, from the loaded config's motion_control section.
std::vector<bool> commanded(AvoidanceHarness& h)
{
  XmlRpc::XmlRpcValue list;
  std::vector<bool> out(static_cast<std::size_t>(h.model().dofCount()), false);
  if (!h.nh().getParam(std::string(names::kConfigParam) + "/motion_control/commanded_joints", list))
    return out;
  for (int i = 0; i < list.size(); ++i)
  {
    const int dof = h.model().dofIndex(static_cast<std::string>(list[i]));
    if (dof >= 0)
      out[static_cast<std::size_t>(dof)] = true;
  }
  return out;
}

bool settle(AvoidanceHarness& h) { return h.waitFor([&] { return h.jointSpeed(0.5) < 1e-3; }, kTimeout); }
}  // namespace

TEST(BringupHumanoidUrdf, FloatingBaseModelPublishesSelfDistanceAndTheBaseTransform)
{
  AvoidanceHarness& h = harness();
  Latest<SelfDistance>& distance = *new Latest<SelfDistance>(h.nh(), names::kSelfDistance);
  ASSERT_TRUE(h.waitFor([&] { return distance.have() && h.haveJointState(); }, kTimeout))
      << "no self_distance / joint_states: did bringup.launch start?";
  const KinematicModel& model = h.model();
  ASSERT_TRUE(model.planarBase()) << "the fitted config has no floating_base";
  EXPECT_EQ(model.linkName(model.rootLink()), model.planarBase()->frame);
  ASSERT_TRUE(settle(h)) << "not settled at rest";
  ros::WallDuration(0.2).sleep();
  std::set<std::string> segment_links;
  for (const Segment& s : h.config().capsules.segments)
    segment_links.insert(s.link);
  const SelfDistance d = distance.last();
  EXPECT_TRUE(segment_links.count(d.min_link_a) && segment_links.count(d.min_link_b));
  EXPECT_GE(d.min_distance, h.config().zones.yellow_zone) << d.min_link_a << " - " << d.min_link_b;

  // odom -> the URDF's root as the base DOFs place it.
  const std::string root = model.linkName(model.urdfRootLink());
  geometry_msgs::TransformStamped tf;
  ASSERT_TRUE(h.waitFor([&] { return tfBuffer().canTransform(model.planarBase()->frame, root, ros::Time(0)); }, kTimeout))
      << "no transform " << model.planarBase()->frame << " -> " << root;
  tf = tfBuffer().lookupTransform(model.planarBase()->frame, root, ros::Time(0));
  KinematicState state = model.makeState();
  model.forwardKinematics(h.q(), state);
  const Eigen::Isometry3d expected = state.link_poses[static_cast<std::size_t>(model.urdfRootLink())];
  EXPECT_LT((tf2::transformToEigen(tf).matrix() - expected.matrix()).norm(), 1e-6);
  EXPECT_GT(expected.translation().z(), 0.5);  // the standing height
}

TEST(BringupHumanoidUrdf, JointCommandNamesOnlyTheCommandedDofs)
{
  AvoidanceHarness& h = harness();
  Latest<sensor_msgs::JointState>& command = *new Latest<sensor_msgs::JointState>(h.nh(), names::kJointCommand);
  ASSERT_TRUE(h.waitFor([&] { return command.have(); }, kTimeout)) << "no joint_command";
  const std::vector<bool> mask = commanded(h);
  std::set<std::string> expected, got;
  for (int i = 0; i < h.model().dofCount(); ++i)
    if (mask[static_cast<std::size_t>(i)])
      expected.insert(h.model().dofs()[static_cast<std::size_t>(i)].name);
  ASSERT_LT(expected.size(), static_cast<std::size_t>(h.model().dofCount())) << "every DOF commanded";
  for (const std::string& n : command.last().name)
    got.insert(n);
  EXPECT_EQ(got, expected);
}

TEST(BringupHumanoidUrdf, FreeTargetIsReachedAndTheLegsStay)
{
  AvoidanceHarness& h = harness();
  ASSERT_TRUE(h.waitFor([&] { return h.haveJointState() && h.haveState(); }, kTimeout));
  ASSERT_TRUE(settle(h)) << "not settled at rest";
  const int left = h.effector("left_arm");
  ASSERT_GE(left, 0);
  const std::vector<bool> mask = commanded(h);
  const Eigen::VectorXd before = h.q();
  h.resetTracking();
  const Eigen::Vector3d target = h.wrist(left) + Eigen::Vector3d(0.06, 0.0, 0.05);
  h.publishTarget(left, target);
  EXPECT_TRUE(h.waitFor([&] { return (h.wrist(left) - target).norm() < kReachTolerance; }, kTimeout))
      << "not reached: hand " << h.wrist(left).transpose() << ", target " << target.transpose();
  const Eigen::VectorXd after = h.q();
  for (int i = 0; i < h.model().dofCount(); ++i)
    if (!mask[static_cast<std::size_t>(i)])
      EXPECT_EQ(after[i], before[i]) << h.model().dofs()[static_cast<std::size_t>(i)].name << " moved";
  EXPECT_FALSE(h.trackedStop() || h.emergencyStop()) << h.lastState().reason;
  h.clearTarget(left);
}

TEST(BringupHumanoidUrdf, HandAtTheThighIsHeldOutsideTheRedZone)
{
  AvoidanceHarness& h = harness();
  ASSERT_TRUE(h.waitFor([&] { return h.haveJointState() && h.haveState(); }, kTimeout));
  const int left = h.effector("left_arm");
  ASSERT_GE(left, 0);
  h.clearTarget(left);
  ASSERT_TRUE(settle(h)) << "not settled at rest";
  // The thigh: the leg segment (moved by a measured-only DOF) whose axis passes nearest to the
  // left hand at rest; the target is just outside it on the side of the hand.
  const KinematicModel& model = h.model();
  KinematicState state = model.makeState();
  model.forwardKinematics(h.q(), state);
  const Eigen::Vector3d hand = h.wrist(left);
  const Segment* thigh = nullptr;
  Eigen::Vector3d on_axis = Eigen::Vector3d::Zero();
  double nearest = 1e9;
  const std::vector<bool> mask = commanded(h);
  for (const Segment& s : h.config().capsules.segments)
  {
    bool on_leg = false;
    for (int i = 0; i < model.dofCount(); ++i)
      on_leg = on_leg || (!mask[static_cast<std::size_t>(i)] && model.dofMovesLink(i, s.link_index));
    const Eigen::Isometry3d& pose = state.link_poses[static_cast<std::size_t>(s.link_index)];
    const Eigen::Vector3d a = pose * s.coarse.a, b = pose * s.coarse.b;
    const double t = (b - a).squaredNorm() > 0.0 ? std::clamp((hand - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0) : 0.0;
    const Eigen::Vector3d p = a + t * (b - a);
    if (on_leg && (p - hand).norm() < nearest)
    {
      nearest = (p - hand).norm();
      thigh = &s;
      // 1 cm out of the thigh's coarse capsule toward the hand: the hand's own capsule cuts in.
      on_axis = pose.inverse() * (p + (hand - p).normalized() * (s.coarse.radius + 0.01));
    }
  }
  ASSERT_NE(thigh, nullptr) << "no segment on a measured-only leg";
  h.resetTracking();
  const Eigen::Vector3d target = h.publishTargetIn(left, thigh->link, on_axis);
  ros::WallDuration(1.0).sleep();
  const bool settled = settle(h);
  const double min_distance = h.trackedMinDistance();
  // ~thigh_reachable (the .test file): false where the arm ends above the legs (the H1's hand
  // reaches down to its hips only), which then only must not come near.
  bool reachable = true;
  ros::NodeHandle("~").param("thigh_reachable", reachable, true);
  if (reachable)
    EXPECT_LT(min_distance, h.config().zones.yellow_zone) << "the hand never came near the thigh";
  EXPECT_GT(min_distance, h.config().zones.red_zone);
  EXPECT_FALSE(h.trackedStop() || h.emergencyStop()) << h.lastState().reason;
  std::printf("[ INFO     ] target in %s: minimum distance %.1f mm, hand %.1f mm from the target, %s\n",
              thigh->link.c_str(), min_distance * 1e3, (h.wrist(left) - target).norm() * 1e3,
              settled ? "settled" : "still moving");
  h.clearTarget(left);
}

TEST(BringupHumanoidUrdf, FarTargetIsReachedByWalking)
{
  AvoidanceHarness& h = harness();
  Latest<geometry_msgs::TwistStamped>& walk = *new Latest<geometry_msgs::TwistStamped>(h.nh(), names::kWalkRequest);
  ASSERT_TRUE(h.waitFor([&] { return h.haveJointState() && h.haveState() && walk.have(); }, kTimeout));
  const int right = h.effector("right_arm");
  ASSERT_GE(right, 0);
  ASSERT_TRUE(settle(h)) << "not settled at rest";
  const KinematicModel& model = h.model();
  const int x = model.dofIndex(model.planarBase()->x);
  const double base_before = h.q()[x];
  // 1 m in front of the hand: beyond the arm's reach by more than the walk asserted below, on
  // every robot tested (the arms of the G1 and the H1 add less than 0.5 m forward from rest).
  const Eigen::Vector3d target = h.wrist(right) + Eigen::Vector3d(1.0, 0.0, 0.0);
  h.publishTarget(right, target);
  EXPECT_TRUE(h.waitFor([&] { return (h.wrist(right) - target).norm() < kReachTolerance; }, 2 * kTimeout))
      << "not reached: hand " << h.wrist(right).transpose() << ", target " << target.transpose();
  EXPECT_GT(walk.maxWalkSpeed(), 0.0) << "walk_request never asked to walk";
  EXPECT_GT(h.q()[x] - base_before, 0.5) << "the base did not walk forward";
  std::printf("[ INFO     ] the base walked %.3f m forward\n", h.q()[x] - base_before);
  const std::string root = model.linkName(model.urdfRootLink());
  ros::WallDuration(0.2).sleep();
  const geometry_msgs::TransformStamped tf = tfBuffer().lookupTransform(model.planarBase()->frame, root, ros::Time(0));
  EXPECT_NEAR(tf.transform.translation.x, h.q()[x], 0.05);
  h.clearTarget(right);
}

}  // namespace test
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "bringup_humanoid_urdf_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  self_collision_avoidance::test::tfBuffer();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
