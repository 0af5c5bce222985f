// rostest: external obstacles avoided by the same virtual forces as self pairs (the paper's
// outlook), over the real topics of the pipeline.
// - A sphere on the Fig. 6 crossing path: the hand goes around it, never enters the red zone and
//   reaches its target; with the avoidance disabled the hand heads straight in and the stop
//   latches at the red zone (disabling the avoidance never disables the stop).
// - A sphere moving at 0.3 m/s toward the resting arm, in a tf frame of its own: the arm gives
//   way and nothing enters the red zone; a sphere faster than the arm can move gets into the red
//   zone and the stop latches.
// - A point-cloud box on the path, seen from a camera frame, with the robot's own forearm in the
//   cloud: the box is avoided, the forearm's points do not push.
// - Bad obstacle messages: the rest of the set is kept; stale data and a frame that cannot be
//   placed hold the motion.
#include "avoidance_harness.h"

#include <self_collision_avoidance/Obstacles.h>
#include <self_collision_avoidance/SelfDistance.h>

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <tf2_eigen/tf2_eigen.h>
#include <shape_msgs/SolidPrimitive.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <cstdio>
#include <thread>

namespace self_collision_avoidance
{
namespace test
{
namespace
{
// Fig. 6 (avoidance_fig6.cpp): in the frame of the feet, start and target both outside the
// yellow zone, the straight path past the left thigh.
const Eigen::Vector3d kStart(0.22, 0.15, 0.55);
const Eigen::Vector3d kTarget(-0.20, 0.15, 0.55);
// On that path, half way, a little below it and outward of the thigh: the hand must go around
// (over) it.
const Eigen::Vector3d kSphereOnPath(0.01, 0.17, 0.53);
// A box beside the path, outward of the thigh, below the wrist: the hand must rise over it.
const Eigen::Vector3d kBoxOnPath(0.0, 0.21, 0.49);
const Eigen::Vector3d kBoxSize(0.06, 0.06, 0.06);
constexpr double kSphereRadius = 0.04;
constexpr double kReachTime = 40.0;  // s, generous (real time on a shared machine)
const std::string kFeet = "feet";

// The obstacle distances seen on self_distance.
class ObstacleWatch
{
public:
  explicit ObstacleWatch(ros::NodeHandle& nh)
  {
    sub_ = nh.subscribe(names::kSelfDistance, 100, &ObstacleWatch::callback, this, ros::TransportHints().tcpNoDelay());
    pub_ = nh.advertise<Obstacles>(names::kObstacles, 1, true);
    cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>(names::kObstacleCloud, 1, true);
  }
  void reset()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    min_ = std::numeric_limits<double>::infinity();
    names_.clear();
    holds_ = 0;
  }
  double min()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return min_;
  }
  SelfDistance last()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_;
  }
  std::set<std::string> names()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return names_;
  }
  int holds()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return holds_;
  }
  ros::Publisher& publisher() { return pub_; }
  ros::Publisher& cloudPublisher() { return cloud_pub_; }

private:
  void callback(const SelfDistance::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = *msg;
    if (msg->obstacle_minimum.obstacle)
    {
      min_ = std::min(min_, msg->obstacle_minimum.distance);
      names_.insert(msg->obstacle_minimum.link_b);
    }
    holds_ += msg->obstacle_hold.empty() ? 0 : 1;
  }
  ros::Subscriber sub_;
  ros::Publisher pub_, cloud_pub_;
  std::mutex mutex_;
  SelfDistance last_;
  double min_ = std::numeric_limits<double>::infinity();
  std::set<std::string> names_;
  int holds_ = 0;
};

Obstacle sphere(const std::string& id, const Eigen::Vector3d& centre, double radius)
{
  Obstacle o;
  o.id = id;
  o.shape.type = shape_msgs::SolidPrimitive::SPHERE;
  o.shape.dimensions = {radius};
  o.pose.position = toPointMsg(centre);
  o.pose.orientation.w = 1.0;
  return o;
}

Obstacles setIn(const std::string& frame, const std::vector<Obstacle>& obstacles)
{
  Obstacles msg;
  msg.header.stamp = ros::Time::now();
  msg.header.frame_id = frame;
  msg.obstacles = obstacles;
  return msg;
}

struct Fixture
{
  AvoidanceHarness& harness;
  ObstacleWatch& watch;
  int left;
  std::string root;
  // Made once: a new publisher's first messages are lost until /tf's subscribers connect.
  tf2_ros::TransformBroadcaster broadcaster;
  tf2_ros::StaticTransformBroadcaster static_broadcaster;
};

Fixture& fixture()
{
  static Fixture* f = [] {
    bool up = false;
    AvoidanceHarness& harness = pipelineHarness(up);  // never destroyed: spinner threads
    EXPECT_TRUE(up) << "no joint_states / avoidance_state: is the pipeline up?";
    auto* watch = new ObstacleWatch(harness.nh());
    const std::string root = harness.model().linkName(harness.model().rootLink());
    return new Fixture{harness, *watch, harness.effector("left_arm"), root, {}, {}};
  }();
  return *f;
}

void clearObstacles(Fixture& f)
{
  f.watch.publisher().publish(setIn(f.root, {}));
  sensor_msgs::PointCloud2 empty;
  empty.header.frame_id = f.root;
  empty.header.stamp = ros::Time::now();
  sensor_msgs::PointCloud2Modifier(empty).setPointCloud2FieldsByString(1, "xyz");
  f.watch.cloudPublisher().publish(empty);
  ros::WallDuration(0.3).sleep();
}

// Back to rest, then to the Fig. 6 start, settled.
void toStart(Fixture& f)
{
  AvoidanceHarness& h = f.harness;
  auto settled = [&] { return h.jointSpeed(0.5) < 1e-3; };
  const Eigen::Vector3d start = h.publishTargetIn(f.left, kFeet, kStart);
  EXPECT_TRUE(h.waitFor([&] { return (h.wrist(f.left) - start).norm() < kReachTolerance; }, kReachTime))
      << "start not reached: wrist " << h.wrist(f.left).transpose();
  EXPECT_TRUE(h.waitFor(settled, kReachTime));
}

void recover(Fixture& f, const std::string& why)
{
  AvoidanceHarness& h = f.harness;
  clearObstacles(f);
  h.clearTarget(f.left);
  ResetEmergencyStop::Response response;
  ASSERT_TRUE(h.setEnabled(true));
  if (h.emergencyStop())
  {
    ASSERT_TRUE(h.reset(true, why, response));
    EXPECT_TRUE(response.success) << response.message;
  }
  EXPECT_TRUE(h.waitFor([&] { return h.lastState().mode == AvoidanceState::NORMAL; }, kReachTime))
      << h.lastState().reason;
}

TEST(ObstacleTest, ASphereOnTheFig6PathIsGoneAround)
{
  Fixture& f = fixture();
  AvoidanceHarness& h = f.harness;
  ASSERT_GE(f.left, 0);
  const Zones& zones = h.config().zones;  // the shipped obstacle zones are the self zones
  ASSERT_TRUE(h.setEnabled(true));
  clearObstacles(f);
  toStart(f);
  const Eigen::Vector3d centre = h.inFrame(kFeet, kSphereOnPath);
  f.watch.publisher().publish(setIn(f.root, {sphere("ball", centre, kSphereRadius)}));
  ASSERT_TRUE(h.waitFor([&] { return f.watch.last().obstacle_minimum.link_b == "ball"; }, 5.0));
  const double at_start = f.watch.last().obstacle_minimum.distance;
  EXPECT_GT(at_start, zones.red_zone);
  f.watch.reset();
  h.resetTracking();
  const Eigen::Vector3d target = h.publishTargetIn(f.left, kFeet, kTarget);
  const bool reached = h.waitFor([&] { return (h.wrist(f.left) - target).norm() < kReachTolerance; }, kReachTime);
  const double on = f.watch.min();
  EXPECT_TRUE(reached) << "not reached around the ball: wrist " << h.wrist(f.left).transpose();
  EXPECT_FALSE(h.trackedStop()) << h.lastState().reason;
  EXPECT_GT(on, zones.red_zone);
  EXPECT_LT(on, zones.yellow_zone);  // the ball did push (else the test would prove nothing)
  EXPECT_GT(h.trackedMinDistance(), zones.red_zone);

  // Disabled: straight in, until the stop latches at the red zone, naming the ball.
  clearObstacles(f);
  toStart(f);
  ASSERT_TRUE(h.setEnabled(false));
  f.watch.publisher().publish(setIn(f.root, {sphere("ball", h.inFrame(kFeet, kSphereOnPath), kSphereRadius)}));
  ros::WallDuration(0.3).sleep();
  f.watch.reset();
  h.publishTargetIn(f.left, kFeet, kTarget);
  EXPECT_TRUE(h.waitFor([&] { return h.emergencyStop(); }, kReachTime))
      << "no stop with the avoidance disabled: obstacle distance " << f.watch.min();
  h.waitFor([&] { return h.lastState().mode == AvoidanceState::STOPPED; }, 2.0);
  const double off = f.watch.min();
  EXPECT_LT(off, zones.red_zone);
  EXPECT_NE(h.lastState().reason.find("ball"), std::string::npos) << h.lastState().reason;
  std::printf("[ obstacles ] ball on the Fig. 6 path: distance at the start %.4f m, minimum with avoidance %.4f m "
              "(reached %d), disabled %.4f m, stop: %s\n",
              at_start, on, reached, off, h.lastState().reason.c_str());
  recover(f, "rostest: the disabled crossing hit the ball");
}

// A sphere in a tf frame `ball` that the test moves toward the resting left forearm from the
// side; obstacles published once, in that frame.
struct MovingBall
{
  double approach(Fixture& f, double speed, double radius, const Eigen::Vector3d& from, const Eigen::Vector3d& to)
  {
    tf2_ros::TransformBroadcaster& broadcaster = f.broadcaster;
    const double length = (to - from).norm();
    // The frame first: a set in a frame tf does not know yet is refused.
    geometry_msgs::TransformStamped first;
    first.header.frame_id = f.root;
    first.child_frame_id = "ball";
    first.transform.translation.x = from.x();
    first.transform.translation.y = from.y();
    first.transform.translation.z = from.z();
    first.transform.rotation.w = 1.0;
    for (int i = 0; i < 20; ++i)
    {
      first.header.stamp = ros::Time::now();
      broadcaster.sendTransform(first);
      ros::WallDuration(0.005).sleep();
    }
    const ros::WallTime start = ros::WallTime::now();
    f.watch.publisher().publish(setIn("ball", {sphere("ball", Eigen::Vector3d::Zero(), radius)}));
    double travelled = 0.0;
    // Moves, then rests at `to` for a while (the arm keeps out of its way).
    while (ros::ok())
    {
      const double t = (ros::WallTime::now() - start).toSec();
      travelled = std::min(speed * t, length);
      geometry_msgs::TransformStamped tf;
      tf.header.stamp = ros::Time::now();
      tf.header.frame_id = f.root;
      tf.child_frame_id = "ball";
      tf.transform.translation.x = from.x() + (to.x() - from.x()) * travelled / length;
      tf.transform.translation.y = from.y() + (to.y() - from.y()) * travelled / length;
      tf.transform.translation.z = from.z() + (to.z() - from.z()) * travelled / length;
      tf.transform.rotation.w = 1.0;
      broadcaster.sendTransform(tf);
      if (t > length / speed + 3.0 || f.harness.emergencyStop())
        break;
      ros::WallDuration(0.005).sleep();
    }
    return travelled;
  }
};

TEST(ObstacleTest, AMovingSphereMakesTheRestingArmGiveWay)
{
  Fixture& f = fixture();
  AvoidanceHarness& h = f.harness;
  const Zones& zones = h.config().zones;
  clearObstacles(f);
  h.clearTarget(f.left);
  ASSERT_TRUE(h.waitFor([&] { return h.jointSpeed(0.5) < 1e-3; }, kReachTime));
  // From 0.5 m beside the wrist to a centre where, had the arm stayed, it would be 3 cm inside it.
  const Eigen::Vector3d wrist = h.wrist(f.left);
  const Eigen::Vector3d side = h.inFrame(kFeet, Eigen::Vector3d(0, 1, 0)) - h.inFrame(kFeet, Eigen::Vector3d::Zero());
  constexpr double radius = 0.05;
  const Eigen::Vector3d to = wrist + (radius + 0.01) * side;
  const Eigen::Vector3d from = to + 0.5 * side;
  f.watch.reset();
  h.resetTracking();
  MovingBall ball;
  ball.approach(f, 0.3, radius, from, to);
  const double slow = f.watch.min();
  EXPECT_FALSE(h.trackedStop()) << h.lastState().reason;
  EXPECT_GT(slow, zones.red_zone);
  EXPECT_LT(slow, zones.yellow_zone);
  EXPECT_GT((h.wrist(f.left) - wrist).norm(), 0.02) << "the arm did not give way";
  EXPECT_EQ(f.watch.names(), std::set<std::string>{"ball"});

  // Faster than the arm can move: into the red zone, the stop latches.
  clearObstacles(f);
  h.clearTarget(f.left);
  ASSERT_TRUE(h.waitFor([&] { return h.jointSpeed(0.5) < 1e-3; }, kReachTime));
  const Eigen::Vector3d wrist2 = h.wrist(f.left);
  f.watch.reset();
  ball.approach(f, 5.0, radius, wrist2 + (radius + 0.01) * side + 0.5 * side, wrist2 + (radius + 0.01) * side);
  EXPECT_TRUE(h.waitFor([&] { return h.emergencyStop(); }, 5.0)) << "no stop: " << f.watch.min();
  EXPECT_LT(f.watch.min(), zones.red_zone);
  std::printf("[ obstacles ] moving ball: minimum distance at 0.3 m/s %.4f m (wrist gave way %.3f m), at 5 m/s "
              "%.4f m, stop: %s\n",
              slow, (h.wrist(f.left) - wrist).norm(), f.watch.min(), h.lastState().reason.c_str());
  recover(f, "rostest: the fast ball");
}

// Points on the surface of a box (spacing ~1 cm), in the frame `camera`.
void addBox(const Eigen::Isometry3d& camera_from_root, const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
            std::vector<Eigen::Vector3d>& points)
{
  const double step = 0.01;
  for (double x = -0.5; x <= 0.5 + 1e-9; x += step / size.x())
    for (double y = -0.5; y <= 0.5 + 1e-9; y += step / size.y())
      for (double z = -0.5; z <= 0.5 + 1e-9; z += step / size.z())
      {
        const bool surface = std::abs(std::abs(x) - 0.5) < 1e-6 || std::abs(std::abs(y) - 0.5) < 1e-6 ||
                             std::abs(std::abs(z) - 0.5) < 1e-6;
        if (surface)
          points.push_back(camera_from_root * (centre + Eigen::Vector3d(x * size.x(), y * size.y(), z * size.z())));
      }
}

TEST(ObstacleTest, APointCloudBoxIsAvoidedAndTheOwnArmIsIgnored)
{
  Fixture& f = fixture();
  AvoidanceHarness& h = f.harness;
  const Zones& zones = h.config().zones;
  clearObstacles(f);
  ASSERT_TRUE(h.setEnabled(true));
  toStart(f);
  // A camera 1 m in front of the robot, at head height, looking back at it (a static transform).
  tf2_ros::StaticTransformBroadcaster& static_broadcaster = f.static_broadcaster;
  Eigen::Isometry3d root_from_camera = Eigen::Isometry3d::Identity();
  root_from_camera.translation() = h.inFrame(kFeet, Eigen::Vector3d(1.0, 0.0, 1.4));
  root_from_camera.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  geometry_msgs::TransformStamped camera = tf2::eigenToTransform(root_from_camera);
  camera.header.stamp = ros::Time::now();
  camera.header.frame_id = f.root;
  camera.child_frame_id = "camera";
  static_broadcaster.sendTransform(camera);
  ros::WallDuration(0.5).sleep();

  // The box on the path, and points along the left forearm where it is at each frame (the
  // camera sees the arm as it moves).
  std::vector<Eigen::Vector3d> box;
  const Eigen::Isometry3d camera_from_root = root_from_camera.inverse();
  addBox(camera_from_root, h.inFrame(kFeet, kBoxOnPath), kBoxSize, box);
  const auto frame = [&] {
    std::vector<Eigen::Vector3d> points = box;
    KinematicState state = h.model().makeState();
    h.model().forwardKinematics(h.q(), state);
    const Eigen::Vector3d wrist = state.link_poses[h.model().linkIndex("l_wrist")].translation();
    const Eigen::Vector3d elbow = state.link_poses[h.model().linkIndex("l_forearm")].translation();
    for (double s = 0.0; s <= 1.0; s += 0.02)
      points.push_back(camera_from_root * (elbow + s * (wrist - elbow)));
    sensor_msgs::PointCloud2 cloud;
    cloud.header.frame_id = "camera";
    cloud.header.stamp = ros::Time::now();
    sensor_msgs::PointCloud2Modifier modifier(cloud);
    modifier.setPointCloud2FieldsByString(1, "xyz");
    modifier.resize(points.size());
    sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
    for (const Eigen::Vector3d& p : points)
    {
      *x = static_cast<float>(p.x());
      *y = static_cast<float>(p.y());
      *z = static_cast<float>(p.z());
      ++x;
      ++y;
      ++z;
    }
    return cloud;
  };
  // Published at 10 Hz (a depth camera; the shipped cloud timeout is 0.5 s).
  std::atomic<bool> streaming{true};
  std::thread camera_thread([&] {
    while (streaming && ros::ok())
    {
      f.watch.cloudPublisher().publish(frame());
      ros::WallDuration(0.1).sleep();
    }
  });
  ASSERT_TRUE(h.waitFor([&] { return f.watch.last().obstacle_minimum.link_b == "cloud"; }, 5.0));
  ros::WallDuration(0.5).sleep();
  std::printf("[ obstacles ] cloud at the start: %s - cloud %.4f m\n", f.watch.last().obstacle_minimum.link_a.c_str(),
              f.watch.last().obstacle_minimum.distance);
  // At the start the forearm's own points are in the cloud, yet nothing pushes the arm: the
  // nearest cloud voxel is the box's, outside the yellow zone.
  const double at_start = f.watch.last().obstacle_minimum.distance;
  EXPECT_GE(at_start, zones.yellow_zone) << box.size() << " box points";
  EXPECT_LT(h.jointSpeed(0.3), 1e-3) << "the own arm in the cloud moved it";

  f.watch.reset();
  h.resetTracking();
  const Eigen::Vector3d target = h.publishTargetIn(f.left, kFeet, kTarget);
  const bool reached = h.waitFor([&] { return (h.wrist(f.left) - target).norm() < kReachTolerance; }, kReachTime);
  const double min = f.watch.min();
  streaming = false;
  camera_thread.join();
  EXPECT_TRUE(reached) << "not reached around the box: wrist " << h.wrist(f.left).transpose();
  EXPECT_FALSE(h.trackedStop()) << h.lastState().reason;
  EXPECT_GT(min, zones.red_zone);
  EXPECT_LT(min, zones.yellow_zone);  // the box pushed
  EXPECT_EQ(f.watch.holds(), 0) << "the cloud went stale while streaming";
  std::printf("[ obstacles ] point-cloud box: distance at the start %.4f m, minimum %.4f m (reached %d)\n", at_start,
              min, reached);

  // The camera stops: after the cloud timeout the avoidance holds, until the cloud is cleared.
  ASSERT_TRUE(h.waitFor([&] { return !f.watch.last().obstacle_hold.empty(); }, 5.0)) << "no hold on a stale cloud";
  EXPECT_TRUE(h.waitFor([&] { return h.lastState().reason.find("obstacle_cloud") != std::string::npos; }, 2.0))
      << h.lastState().reason;
  clearObstacles(f);
  EXPECT_TRUE(h.waitFor([&] { return f.watch.last().obstacle_hold.empty(); }, 5.0));
  h.clearTarget(f.left);
}

TEST(ObstacleTest, BadObstaclesAreLeftOutAndTheRestKept)
{
  Fixture& f = fixture();
  AvoidanceHarness& h = f.harness;
  clearObstacles(f);
  const Eigen::Vector3d far = h.inFrame(kFeet, Eigen::Vector3d(1.5, 0.0, 1.0));
  Obstacle negative = sphere("negative", far, -0.1);
  Obstacle nan = sphere("nan", far, 0.1);
  nan.pose.position.x = std::numeric_limits<double>::quiet_NaN();
  Obstacle unknown = sphere("unknown", far, 0.1);
  unknown.shape.type = 42;
  Obstacle box = sphere("box", far, 0.1);
  box.shape.type = shape_msgs::SolidPrimitive::BOX;
  box.shape.dimensions = {0.1, 0.2, 0.3};
  f.watch.publisher().publish(setIn(f.root, {negative, nan, unknown, box}));
  ASSERT_TRUE(h.waitFor([&] { return f.watch.last().obstacle_minimum.link_b == "box"; }, 5.0))
      << "the valid box was not kept: " << f.watch.last().obstacle_minimum.link_b;
  EXPECT_TRUE(f.watch.last().obstacle_hold.empty()) << f.watch.last().obstacle_hold;
  // A frame nobody knows: no motion until it can be placed (a latched set may come before its
  // frame), the hold naming the field.
  f.watch.publisher().publish(setIn("no_such_frame", {sphere("ghost", far, 0.1)}));
  ASSERT_TRUE(h.waitFor([&] { return !f.watch.last().obstacle_hold.empty(); }, 5.0));
  EXPECT_NE(f.watch.last().obstacle_hold.find("header.frame_id 'no_such_frame'"), std::string::npos)
      << f.watch.last().obstacle_hold;
  EXPECT_TRUE(h.waitFor([&] { return h.lastState().reason.find("obstacle_hold") != std::string::npos; }, 2.0))
      << h.lastState().reason;
  clearObstacles(f);
  EXPECT_TRUE(h.waitFor([&] { return f.watch.last().obstacle_hold.empty(); }, 5.0));
  EXPECT_TRUE(h.waitFor([&] { return !f.watch.last().obstacle_minimum.obstacle; }, 5.0));
}

}  // namespace
}  // namespace test
}  // namespace self_collision_avoidance

int main(int argc, char** argv)
{
  return self_collision_avoidance::test::runPipelineTests(argc, argv, "obstacles_test");
}
