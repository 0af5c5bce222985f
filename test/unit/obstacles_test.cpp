// External obstacles (obstacles.h): robot-obstacle pairs in the self distance, against oracles
// written here (the closed form of a swept line and a point; FCL's generic fcl::distance with its
// libccd solver for boxes, cylinders and the cloud's voxels, a different path from the one under
// test); the cloud's self filter; the obstacle zones; and the avoidance's force on the robot
// segment alone (eqs. 5-9 with J_B = 0).
#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/obstacles.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/segment_distance.h>
#include <self_collision_avoidance/segment_zones.h>
#include <self_collision_avoidance/self_distance.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;
using Eigen::Vector3d;

namespace
{
const std::string kUrdf = std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf";
const std::string kYaml = std::string(SCA_SOURCE_DIR) + "/config/humanoid.yaml";

class ObstacleTest : public ::testing::Test
{
protected:
  ObstacleTest()
    : model(sca::KinematicModel::fromUrdfFile(kUrdf))
    , yaml(sca::loadYamlFile(kYaml))
    , robot(sca::parseRobotConfig(yaml, model))
    , obstacle_config(sca::parseObstacleConfig(yaml, robot.zones))
    , distance(model, robot.capsules, robot.zones, obstacle_config)
    , state(model.makeState())
    , result(distance.makeResult())
  {
    model.forwardKinematics(robot.rest_posture, state);
  }

  Vector3d linkPosition(const std::string& name) const
  {
    const int i = model.linkIndex(name);
    EXPECT_GE(i, 0) << name;
    return state.link_poses[static_cast<std::size_t>(i)].translation();
  }

  // Oracle: the distance of every fine primitive of every segment to a sphere, closed form.
  double sphereOracle(const Vector3d& centre, double radius) const
  {
    double best = std::numeric_limits<double>::infinity();
    for (const sca::Segment& segment : robot.capsules.segments)
    {
      const Eigen::Isometry3d& pose = state.link_poses[static_cast<std::size_t>(segment.link_index)];
      for (const sca::Primitive& p : segment.fine)
        best = std::min(best, sca::sweptLineDistance(pose * p.a, pose * p.b, p.radius, centre, centre, radius).distance);
    }
    return best;
  }

  // Oracle: fcl::distance (libccd GJK) of every fine primitive against `geometry` at `pose`.
  double fclOracle(const fcl::CollisionGeometryd& geometry, const fcl::Transform3d& pose) const
  {
    double best = std::numeric_limits<double>::infinity();
    for (const sca::Segment& segment : robot.capsules.segments)
    {
      const Eigen::Isometry3d& link = state.link_poses[static_cast<std::size_t>(segment.link_index)];
      for (const sca::Primitive& p : segment.fine)
      {
        fcl::DistanceRequestd request;
        fcl::DistanceResultd out;
        const Vector3d a = link * p.a;
        const Vector3d b = link * p.b;
        fcl::Transform3d frame = fcl::Transform3d::Identity();
        frame.translation() = 0.5 * (a + b);
        if ((b - a).norm() > 0.0)
          frame.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), b - a).toRotationMatrix();
        if (p.is_sphere)
        {
          fcl::Sphered shape(p.radius);
          fcl::distance(&shape, frame, &geometry, pose, request, out);
        }
        else
        {
          fcl::Capsuled shape(p.radius, (b - a).norm());
          fcl::distance(&shape, frame, &geometry, pose, request, out);
        }
        best = std::min(best, out.min_distance);
      }
    }
    return best;
  }

  // Moves `ball` by `step` per try, at most `tries` times, until the nearest robot-obstacle pair
  // of `calculator` is nearer than `until`; `out` is the result at the ball's last pose.
  void approach(sca::SelfDistanceCalculator& calculator, sca::SelfDistanceResult& out, sca::PrimitiveObstacle& ball,
                const Vector3d& step, int tries, double until) const
  {
    for (int i = 0; i < tries; ++i)
    {
      calculator.setObstacles({ball});
      calculator.compute(state, out);
      if (out.obstacle_minimum.distance < until)
        break;
      ball.pose.translation() += step;
    }
  }

  sca::PrimitiveObstacle sphereAt(const std::string& id, const Vector3d& centre, double radius) const
  {
    sca::PrimitiveObstacle o;
    o.id = id;
    o.shape = sca::ObstacleShape::Sphere;
    o.size = Vector3d(radius, 0, 0);
    o.pose.translation() = centre;
    return o;
  }

  sca::KinematicModel model;
  YAML::Node yaml;
  sca::RobotConfig robot;
  sca::ObstacleConfig obstacle_config;
  sca::SelfDistanceCalculator distance;
  sca::KinematicState state;
  sca::SelfDistanceResult result;
};

TEST_F(ObstacleTest, ConfigDefaultsToTheSelfZonesAndNamesABadEntry)
{
  YAML::Node none = YAML::Clone(yaml);
  none.remove("obstacles");
  const sca::ObstacleConfig defaults = sca::parseObstacleConfig(none, robot.zones);
  EXPECT_EQ(defaults.zones.yellow_zone, robot.zones.yellow_zone);
  EXPECT_EQ(defaults.zones.red_zone, robot.zones.red_zone);
  EXPECT_EQ(defaults.zones.warning_zone, robot.zones.warning_zone);

  const auto error = [&](const std::string& text) {
    YAML::Node bad = YAML::Clone(yaml);
    bad["obstacles"] = YAML::Load(text);
    try
    {
      sca::parseObstacleConfig(bad, robot.zones);
    }
    catch (const sca::ConfigError& e)
    {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("{zones: {warning: 0.1, yellow: 0.2, red: 0.01}}").find("obstacles.zones"), std::string::npos);
  EXPECT_NE(error("{timeout: -1}").find("obstacles.timeout"), std::string::npos);
  EXPECT_NE(error("{cloud: {resolution: 0}}").find("obstacles.cloud.resolution"), std::string::npos);
  EXPECT_NE(error("{cloud: {resolutoin: 0.02}}").find("obstacles.cloud.resolutoin"), std::string::npos);
  EXPECT_NE(error("{max_count: 2.5}").find("obstacles.max_count"), std::string::npos);
  EXPECT_EQ(error("{zones: {warning: 0.2, yellow: 0.1, red: 0.01}, timeout: 0.5}"), "");
}

TEST_F(ObstacleTest, SpherePairsMatchTheClosedFormAndNameTheObstacle)
{
  // Spheres around the left hand at random offsets, near and far.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-0.3, 0.3);
  const Vector3d hand = linkPosition("l_wrist");
  for (int trial = 0; trial < 50; ++trial)
  {
    const Vector3d centre = hand + Vector3d(offset(rng), offset(rng), offset(rng));
    distance.setObstacles({sphereAt("ball", centre, 0.05)});
    distance.compute(state, result);
    ASSERT_TRUE(result.obstacle_minimum.isObstaclePair());
    EXPECT_EQ(result.obstacle_minimum.obstacle, 0);
    EXPECT_EQ(sca::pairNameB(model, result, result.obstacle_minimum), "ball");
    EXPECT_EQ(result.obstacle_minimum.link_b, -1);
    const double oracle = sphereOracle(centre, 0.05);
    if (oracle < obstacle_config.zones.warning_zone)
    {
      // Inside the warning zone the fine model answers: the closed form's minimum.
      EXPECT_NEAR(result.obstacle_minimum.distance, oracle, 1e-9) << trial;
      EXPECT_EQ(result.obstacle_minimum.layer, sca::Layer::Fine);
    }
    else
    {
      EXPECT_GE(result.obstacle_minimum.distance, obstacle_config.zones.warning_zone - 1e-9);
    }
    // The witness points are on the segment and the sphere: p = point_b - point_a = d n.
    const sca::PairDistance& pair = result.obstacle_minimum;
    if (pair.distance > 0.0)
    {
      EXPECT_NEAR((pair.point_b - pair.point_a).norm(), pair.distance, 1e-6);
      EXPECT_NEAR((pair.point_b - centre).norm(), 0.05, 1e-6);
    }
    EXPECT_NEAR(pair.normal.norm(), 1.0, 1e-9);
  }
}

TEST_F(ObstacleTest, BoxAndCylinderPairsMatchFclsGenericDistance)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> offset(-0.25, 0.25);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  const Vector3d hand = linkPosition("r_wrist");
  int inside_warning = 0;
  for (int trial = 0; trial < 40; ++trial)
  {
    sca::PrimitiveObstacle o;
    o.id = trial % 2 == 0 ? "box" : "cylinder";
    o.shape = trial % 2 == 0 ? sca::ObstacleShape::Box : sca::ObstacleShape::Cylinder;
    o.size = trial % 2 == 0 ? Vector3d(0.1, 0.2, 0.05) : Vector3d(0.04, 0.3, 0.0);
    o.pose.linear() = Eigen::AngleAxisd(angle(rng), Vector3d(offset(rng), offset(rng), 1.0).normalized()).toRotationMatrix();
    o.pose.translation() = hand + Vector3d(offset(rng), offset(rng) - 0.2, offset(rng));
    distance.setObstacles({o});
    distance.compute(state, result);
    double oracle;
    if (o.shape == sca::ObstacleShape::Box)
      oracle = fclOracle(fcl::Boxd(o.size.x(), o.size.y(), o.size.z()), o.pose);
    else
      oracle = fclOracle(fcl::Cylinderd(o.size.x(), o.size.y()), o.pose);
    if (oracle <= 0.0)
    {
      // In contact: reported at distance 0 (red), with a unit normal.
      EXPECT_LE(result.obstacle_minimum.distance, 0.0) << trial;
      EXPECT_EQ(result.zone, sca::Zone::Red);
    }
    else if (oracle < obstacle_config.zones.warning_zone)
    {
      ++inside_warning;
      EXPECT_NEAR(result.obstacle_minimum.distance, oracle, 1e-4) << trial;
    }
    else
    {
      EXPECT_GE(result.obstacle_minimum.distance, obstacle_config.zones.warning_zone - 1e-4) << trial;
    }
    EXPECT_NEAR(result.obstacle_minimum.normal.norm(), 1.0, 1e-9);
  }
  EXPECT_GT(inside_warning, 5);  // the oracle was met inside the warning zone, not only far away
}

TEST_F(ObstacleTest, TheCullKeepsTheMinimumExact)
{
  // 100 spheres: the minimum with the bounding-sphere cull equals the closed form over all.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  std::vector<sca::PrimitiveObstacle> obstacles;
  double oracle = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 100; ++i)
  {
    const Vector3d centre(coordinate(rng) + 0.8, coordinate(rng), 1.0 + coordinate(rng));
    obstacles.push_back(sphereAt("s" + std::to_string(i), centre, 0.03));
    oracle = std::min(oracle, sphereOracle(centre, 0.03));
  }
  distance.setObstacles(obstacles);
  distance.compute(state, result);
  if (oracle < obstacle_config.zones.warning_zone)
    EXPECT_NEAR(result.obstacle_minimum.distance, oracle, 1e-9);
  else
    EXPECT_LE(result.obstacle_minimum.distance, oracle + 1e-9);  // the coarse model, which encloses the fine
  EXPECT_LT(result.obstacle_evaluations, 100 * static_cast<int>(robot.capsules.segments.size()));
}

TEST_F(ObstacleTest, ObstacleZonesJudgeObstaclePairs)
{
  // A sphere 0.08 m from the hand: free under the self zones' yellow 0.05, yellow under
  // obstacle zones of yellow 0.1.
  YAML::Node wide = YAML::Clone(yaml);
  wide["obstacles"] = YAML::Load("{zones: {warning: 0.15, yellow: 0.10, red: 0.01}}");
  const sca::ObstacleConfig config = sca::parseObstacleConfig(wide, robot.zones);
  sca::SelfDistanceCalculator wide_distance(model, robot.capsules, robot.zones, config);
  sca::SelfDistanceResult wide_result = wide_distance.makeResult();
  const Vector3d hand = linkPosition("l_wrist");
  // Straight out to the side of the hand, away from the body.
  sca::PrimitiveObstacle ball = sphereAt("ball", hand + Vector3d(0, 0.3, 0), 0.04);
  approach(wide_distance, wide_result, ball, Vector3d(0, -0.005, 0), 60, 0.08);
  const double d = wide_result.obstacle_minimum.distance;
  ASSERT_GT(d, robot.zones.yellow_zone);
  ASSERT_LT(d, 0.10);
  EXPECT_EQ(robot.zones.classify(d), sca::Zone::Warning);
  EXPECT_EQ(wide_result.zone, std::max(robot.zones.classify(wide_result.minimum.distance), sca::Zone::Yellow));
  EXPECT_TRUE(wide_result.zone_from_obstacle || robot.zones.classify(wide_result.minimum.distance) >= sca::Zone::Yellow);
  sca::SegmentZones zones;
  sca::segmentZones(robot.capsules, wide_result, robot.zones, config.zones, zones);
  ASSERT_EQ(zones.obstacle.size(), 1u);
  EXPECT_EQ(zones.obstacle[0], sca::Zone::Yellow);
}

TEST_F(ObstacleTest, CloudDistanceMatchesItsVoxelsAndDropsTheRobotsOwnPoints)
{
  // A wall of points 0.12 m beside the right hand, and points on the right forearm (as a head
  // camera sees its own arm).
  const Vector3d hand = linkPosition("r_wrist");
  const Vector3d elbow = linkPosition("r_forearm");  // its origin: the elbow joint
  std::vector<Vector3d> points;
  for (double u = -0.2; u <= 0.2; u += 0.01)
    for (double v = -0.2; v <= 0.2; v += 0.01)
      points.emplace_back(hand.x() + u, hand.y() - 0.12, hand.z() + v);
  const int wall = static_cast<int>(points.size());
  for (double s = 0.0; s <= 1.0; s += 0.05)
    points.push_back(elbow + s * (hand - elbow));
  points.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  const sca::ObstacleCloud cloud(points, state, robot.capsules, obstacle_config);
  EXPECT_EQ(cloud.inputPoints(), static_cast<int>(points.size()));
  EXPECT_EQ(cloud.selfPoints(), static_cast<int>(points.size()) - wall - 1);  // every forearm point
  EXPECT_EQ(cloud.droppedPoints(), 1);
  ASSERT_FALSE(cloud.voxels().empty());

  auto shared = std::make_shared<const sca::ObstacleCloud>(points, state, robot.capsules, obstacle_config);
  distance.setObstacleCloud(shared);
  distance.compute(state, result);
  ASSERT_EQ(result.obstacle_minimum.obstacle, sca::kCloudObstacle);
  EXPECT_EQ(sca::pairNameB(model, result, result.obstacle_minimum), "cloud");
  // Oracle: every occupied voxel as the sphere around its cube, closed form, over every fine
  // primitive.
  const double voxel_radius = 0.5 * std::sqrt(3.0) * cloud.resolution();
  double oracle = std::numeric_limits<double>::infinity();
  for (const Vector3d& centre : cloud.voxels())
    oracle = std::min(oracle, sphereOracle(centre, voxel_radius));
  ASSERT_LT(oracle, obstacle_config.zones.warning_zone);
  EXPECT_NEAR(result.obstacle_minimum.distance, oracle, 1e-9);
  // ... on the safe side of the voxels' cubes (fcl::distance), by less than the spheres' excess.
  double cubes = std::numeric_limits<double>::infinity();
  const fcl::Boxd voxel(cloud.resolution(), cloud.resolution(), cloud.resolution());
  for (const Vector3d& centre : cloud.voxels())
  {
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() = centre;
    cubes = std::min(cubes, fclOracle(voxel, pose));
  }
  EXPECT_LE(result.obstacle_minimum.distance, cubes + 1e-6);
  EXPECT_GE(result.obstacle_minimum.distance, cubes - (voxel_radius - 0.5 * cloud.resolution()) - 1e-6);
  // The witness points: A on the robot, B on a voxel's sphere, the normal from A to B (the force
  // pushes A away from B).
  const sca::PairDistance& pair = result.obstacle_minimum;
  EXPECT_NEAR((pair.point_b - pair.point_a).norm(), pair.distance, 1e-9);
  double nearest_voxel = std::numeric_limits<double>::infinity();
  for (const Vector3d& centre : cloud.voxels())
    nearest_voxel = std::min(nearest_voxel, (centre - pair.point_b).norm());
  EXPECT_NEAR(nearest_voxel, voxel_radius, 1e-9) << "point_b is not on a voxel's sphere";
  EXPECT_GT(pair.normal.dot(pair.point_b - linkPosition("r_wrist")), 0.0);

  // A voxel inside the warning zone of the torso's coarse primitive but farther from each of its
  // fine primitives: no pair (and none that is not finite).
  const int torso = robot.capsules.segmentIndex("torso");
  ASSERT_GE(torso, 0);
  {
    const sca::Segment& segment = robot.capsules.segments[static_cast<std::size_t>(torso)];
    const Eigen::Isometry3d& pose = state.link_poses[static_cast<std::size_t>(segment.link_index)];
    // Random points around the torso, until one lies in that gap (the voxel's sphere included).
    std::vector<Vector3d> gap;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> offset(-0.5, 0.5);
    const double voxel_radius = 0.5 * std::sqrt(3.0) * obstacle_config.cloud_resolution;
    const Vector3d centre = pose * (0.5 * (segment.coarse.a + segment.coarse.b));
    for (int i = 0; i < 200000 && gap.empty(); ++i)
    {
      const Vector3d p = centre + Vector3d(offset(rng), offset(rng), offset(rng));
      const double coarse = sca::sweptLineDistance(pose * segment.coarse.a, pose * segment.coarse.b,
                                                   segment.coarse.radius, p, p, voxel_radius).distance;
      if (coarse > 0.0 && coarse < obstacle_config.zones.warning_zone - 0.02 &&
          sphereOracle(p, voxel_radius) > obstacle_config.zones.warning_zone + 0.02)
        gap.push_back(p);
    }
    ASSERT_FALSE(gap.empty()) << "no point between the torso's coarse and fine models";
    {
      distance.setObstacleCloud(std::make_shared<const sca::ObstacleCloud>(gap, state, robot.capsules, obstacle_config));
      distance.compute(state, result);
      for (const sca::PairDistance& p : result.pairs)
        EXPECT_TRUE(std::isfinite(p.distance) && p.normal.allFinite()) << "a pair that is not finite";
      EXPECT_FALSE(result.obstacle_minimum.isObstaclePair());
    }
  }

  // A cloud farther than the warning zone from every segment makes no pair.
  distance.setObstacleCloud(std::make_shared<const sca::ObstacleCloud>(std::vector<Vector3d>{Vector3d(3.0, 0.0, 1.0)},
                                                                      state, robot.capsules, obstacle_config));
  distance.compute(state, result);
  EXPECT_FALSE(result.obstacle_minimum.isObstaclePair());
}

TEST_F(ObstacleTest, TheForceActsOnTheRobotSegmentAloneAndTheRedZoneStops)
{
  const sca::CollisionAvoidanceParams params = sca::parseCollisionAvoidanceParams(yaml, model, robot);
  sca::CollisionAvoidance avoidance(model, robot, params);
  sca::AvoidanceOutput out = avoidance.makeOutput();
  std::vector<sca::EffectorTarget> targets(robot.effectors.size());
  // A sphere 0.03 m outside the left hand (inside the yellow zone, outside the red).
  const Vector3d hand = linkPosition("l_wrist");
  sca::PrimitiveObstacle ball = sphereAt("ball", hand + Vector3d(0, 0.3, 0), 0.04);
  approach(distance, result, ball, Vector3d(0, -0.003, 0), 100, 0.03);
  const sca::PairDistance pair = result.obstacle_minimum;
  ASSERT_LT(pair.distance, params.obstacle_zones.yellow_zone);
  ASSERT_GT(pair.distance, params.obstacle_zones.red_zone);
  avoidance.step(state, result, targets, 0.001, out);
  ASSERT_TRUE(out.input_valid) << out.reason;
  EXPECT_GE(out.pushing_pairs, 1);
  // dq moves the closest point on the robot away from the obstacle: n^T J_a dq < 0.
  Eigen::MatrixXd jacobian(3, model.dofCount());
  model.pointJacobian(state, pair.link_a, pair.point_a, jacobian);
  EXPECT_LT(pair.normal.dot(jacobian * out.delta_q), 0.0);
  if (result.zone_from_obstacle)
  {
    EXPECT_EQ(out.obstacle_b, "ball");
    EXPECT_EQ(out.link_b, -1);
  }

  // Into the red zone: the stop latches and names the obstacle.
  sca::PrimitiveObstacle inside = sphereAt("ball", pair.point_a - 0.01 * pair.normal, 0.04);
  distance.setObstacles({inside});
  distance.compute(state, result);
  ASSERT_EQ(result.zone, sca::Zone::Red);
  avoidance.step(state, result, targets, 0.001, out);
  EXPECT_TRUE(out.emergency_stop);
  EXPECT_NE(avoidance.stopReason().find("ball"), std::string::npos) << avoidance.stopReason();
}

TEST_F(ObstacleTest, TheRecoveryForgivesOnlyThePairItStartedWith)
{
  const sca::CollisionAvoidanceParams params = sca::parseCollisionAvoidanceParams(yaml, model, robot);
  sca::CollisionAvoidance avoidance(model, robot, params);
  sca::AvoidanceOutput out = avoidance.makeOutput();
  std::vector<sca::EffectorTarget> targets(robot.effectors.size());
  const Vector3d hand = linkPosition("l_wrist");
  // A ball 1 cm deep in the left hand: the stop latches; a forced reset starts the recovery.
  sca::PrimitiveObstacle ball = sphereAt("ball", hand + Vector3d(0, 0.3, 0), 0.04);
  approach(distance, result, ball, Vector3d(0, -0.002, 0), 200, -0.01);
  ASSERT_LT(result.obstacle_minimum.distance, -0.01);
  avoidance.step(state, result, targets, 0.001, out);
  ASSERT_TRUE(out.emergency_stop);
  std::string message;
  ASSERT_TRUE(avoidance.resetEmergencyStop(true, "test", message)) << message;
  avoidance.step(state, result, targets, 0.001, out);
  EXPECT_FALSE(out.emergency_stop) << "the pair the recovery started with, no worse: no stop";
  EXPECT_EQ(out.mode, sca::AvoidanceMode::Recovery);
  // The ball leaves to the yellow zone; another obstacle is 5 mm deep in the right hand: less
  // deep than the ball was, but another pair, so the stop latches at once.
  const Vector3d right = linkPosition("r_wrist");
  sca::PrimitiveObstacle other = sphereAt("other", right - Vector3d(0, 0.3, 0), 0.04);
  ball.pose.translation().y() += 0.03;
  for (int i = 0; i < 200; ++i)
  {
    distance.setObstacles({ball, other});
    distance.compute(state, result);
    if (result.obstacle_minimum.distance < -0.005 && sca::pairNameB(model, result, result.obstacle_minimum) == "other")
      break;
    other.pose.translation().y() += 0.002;
  }
  ASSERT_EQ(sca::pairNameB(model, result, result.obstacle_minimum), "other");
  ASSERT_GT(result.obstacle_minimum.distance, -0.01);
  avoidance.step(state, result, targets, 0.001, out);
  EXPECT_TRUE(out.emergency_stop);
  EXPECT_NE(avoidance.stopReason().find("other"), std::string::npos) << avoidance.stopReason();
}

TEST_F(ObstacleTest, BadSizesAreRefusedNamingTheField)
{
  sca::PrimitiveObstacle box;
  box.id = "box";
  box.shape = sca::ObstacleShape::Box;
  box.size = Vector3d(0.1, -0.2, 0.1);
  EXPECT_NE(sca::checkObstacleSize(box).find("shape.dimensions[1]"), std::string::npos);
  box.size = Vector3d(0.1, 0.2, std::numeric_limits<double>::infinity());
  EXPECT_NE(sca::checkObstacleSize(box).find("shape.dimensions[2]"), std::string::npos);
  EXPECT_THROW(distance.setObstacles({box}), std::invalid_argument);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() *= 2.0;
  EXPECT_NE(sca::checkObstaclePose(pose).find("orientation"), std::string::npos);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
