// Self distance (paper Section II) on the shipped humanoid: the full cycle and its parts.
//
//   BM_SelfDistance/rest, /near          forward kinematics + SelfDistanceCalculator::compute (the cycle the
//                                        nodelet runs per joint state)
//   BM_SelfDistanceCompute/rest, /near   SelfDistanceCalculator::compute alone
//   BM_SelfDistanceNarrowPhase/rest, /near  only the FCL narrow-phase calls that cycle makes
//                                        (same pairs, primitives and poses; FCL's capsule/sphere
//                                        routines as the core calls them), back to back: the floor
//                                        the cycle is compared with (budget: cycle <= 1.5x this)
//   BM_SelfDistanceFclDispatch/rest, /near  the same calls through the generic fcl::distance()
//                                        (why the core calls the routines directly)
//   BM_FclCapsulePair                    one fcl::distance call, capsule-capsule
//   BM_FclCapsulePairNarrowPhase         FCL's capsuleCapsuleDistance called directly (no dispatch)
//   BM_ClosedFormCapsulePair             the core's closed form (segment_distance.h), same pair
//
//   BM_SelfDistanceObstacles/10, /100  FK + compute with 10 or 100 primitive obstacles (spheres, boxes,
//                                        cylinders around the robot, a few inside the warning zone)
//   BM_SelfDistanceCloud/10000           FK + compute with a 10 000-point cloud (a wall in front of
//                                        the hands and a table under them, the hands near both)
//   BM_ObstacleCloudBuild/10000          building that cloud's octree with the self filter (per
//                                        cloud message, off the cycle)
//   BM_SelfDistanceFitted/ROBOT_rest, _random  the BM_SelfDistance cycle on each fitted robot (biped7,
//                                        the Unitree H1 and G1 fixtures) at rest and over random postures
//
// rest = the YAML rest posture; near = the left forearm against the left thigh (the posture of
// the rostest, >= 3 pairs inside the warning zone). Counters per cycle: coarse/fine narrow-phase
// calls and the pairs inside the warning zone.
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/segment_distance.h>
#include <self_collision_avoidance/self_distance.h>

#include <benchmark/benchmark.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/capsule_capsule.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/sphere_capsule.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/sphere_sphere.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
using namespace self_collision_avoidance;

struct Humanoid
{
  KinematicModel model;
  RobotConfig config;
};

const Humanoid& humanoid()
{
  static const Humanoid robot = [] {
    const std::string source = SCA_SOURCE_DIR;
    KinematicModel model = KinematicModel::fromUrdfFile(source + "/urdf/humanoid.urdf");
    RobotConfig config = parseRobotConfig(loadYamlFile(source + "/config/humanoid.yaml"), model);
    return Humanoid{ std::move(model), std::move(config) };
  }();
  return robot;
}

void setDof(const KinematicModel& model, Eigen::VectorXd& q, const char* name, double value)
{
  const int dof = model.dofIndex(name);
  if (dof < 0)
    throw std::runtime_error(std::string("humanoid has no DOF ") + name);
  q[dof] = value;
}

Eigen::VectorXd posture(const std::string& name)
{
  const Humanoid& robot = humanoid();
  Eigen::VectorXd q = robot.config.rest_posture;
  if (name == "near")
  {
    // Left forearm against the left thigh, inside the yellow zone (found by a grid search over
    // l_shoulder_pitch/roll and l_elbow from the rest posture; checked by
    // test/unit/self_distance_test.cpp, HumanoidForearmAgainstThigh).
    setDof(robot.model, q, "l_shoulder_pitch", 0.1);
    setDof(robot.model, q, "l_shoulder_roll", 0.0);
    setDof(robot.model, q, "l_shoulder_yaw", 0.0);
    setDof(robot.model, q, "l_elbow", -0.4);
  }
  return q;
}

void setCounters(benchmark::State& bench, const SelfDistanceResult& result)
{
  bench.counters["coarse_calls"] = result.coarse_evaluations;
  bench.counters["fine_calls"] = result.fine_evaluations;
  bench.counters["narrow_phase_calls"] = result.coarse_evaluations + result.fine_evaluations;
  bench.counters["warning_pairs"] = static_cast<double>(result.pairs.size());
}

bool checkPosture(benchmark::State& bench, const std::string& name, const SelfDistanceResult& result)
{
  if (name == "near" && result.pairs.size() < 3)
  {
    bench.SkipWithError("the near posture has fewer than 3 pairs inside the warning zone");
    return false;
  }
  return true;
}

void BM_SelfDistance(benchmark::State& bench, const std::string& name)
{
  const Humanoid& robot = humanoid();
  SelfDistanceCalculator self_distance(robot.model, robot.config.capsules, robot.config.zones);
  SelfDistanceResult result = self_distance.makeResult();
  KinematicState state = robot.model.makeState();
  const Eigen::VectorXd q = posture(name);
  for (auto _ : bench)
  {
    robot.model.forwardKinematics(q, state);
    self_distance.compute(state, result);
    benchmark::DoNotOptimize(result.minimum.distance);
  }
  if (checkPosture(bench, name, result))
    setCounters(bench, result);
}
BENCHMARK_CAPTURE(BM_SelfDistance, rest, std::string("rest"));
BENCHMARK_CAPTURE(BM_SelfDistance, near, std::string("near"));

void BM_SelfDistanceCompute(benchmark::State& bench, const std::string& name)
{
  const Humanoid& robot = humanoid();
  SelfDistanceCalculator self_distance(robot.model, robot.config.capsules, robot.config.zones);
  SelfDistanceResult result = self_distance.makeResult();
  KinematicState state = robot.model.makeState();
  robot.model.forwardKinematics(posture(name), state);
  for (auto _ : bench)
  {
    self_distance.compute(state, result);
    benchmark::DoNotOptimize(result.minimum.distance);
  }
  if (checkPosture(bench, name, result))
    setCounters(bench, result);
}
BENCHMARK_CAPTURE(BM_SelfDistanceCompute, rest, std::string("rest"));
BENCHMARK_CAPTURE(BM_SelfDistanceCompute, near, std::string("near"));

// `count` primitive obstacles (a third each spheres, boxes, cylinders) at random in a box around
// the upper body (fixed seed), and one sphere beside each wrist inside the warning zone.
std::vector<PrimitiveObstacle> obstacles(int count, const KinematicState& state)
{
  const Humanoid& robot = humanoid();
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> x(-0.6, 1.0), y(-0.8, 0.8), z(0.2, 1.6), size(0.03, 0.15);
  std::vector<PrimitiveObstacle> out;
  // None touches the robot (each placement checked, the next one drawn otherwise).
  SelfDistanceCalculator check(robot.model, robot.config.capsules, robot.config.zones);
  SelfDistanceResult result = check.makeResult();
  for (const char* wrist : {"l_wrist", "r_wrist"})
  {
    PrimitiveObstacle o;
    o.id = std::string("near_") + wrist;
    o.size = Eigen::Vector3d(0.05, 0, 0);
    for (double ahead = 0.1; ahead < 0.5; ahead += 0.01)
    {
      o.pose.translation() = state.link_poses[robot.model.linkIndex(wrist)].translation() + Eigen::Vector3d(ahead, 0, 0);
      check.setObstacles({o});
      check.compute(state, result);
      if (result.obstacle_minimum.distance >= 0.02)
        break;
    }
    out.push_back(o);
  }
  for (int i = static_cast<int>(out.size()); i < count;)
  {
    PrimitiveObstacle o;
    o.id = "o" + std::to_string(i);
    o.shape = i % 3 == 0 ? ObstacleShape::Sphere : i % 3 == 1 ? ObstacleShape::Box : ObstacleShape::Cylinder;
    o.size = Eigen::Vector3d(size(rng), size(rng), size(rng));
    o.pose.linear() = Eigen::AngleAxisd(size(rng) * 20.0, Eigen::Vector3d(size(rng), size(rng), 1.0).normalized())
                          .toRotationMatrix();
    o.pose.translation() = Eigen::Vector3d(x(rng), y(rng), z(rng));
    check.setObstacles({o});
    check.compute(state, result);
    if (result.obstacle_minimum.distance < 0.02)
      continue;
    out.push_back(o);
    ++i;
  }
  return out;
}

void setObstacleCounters(benchmark::State& bench, const SelfDistanceResult& result)
{
  setCounters(bench, result);
  bench.counters["obstacle_calls"] = result.obstacle_evaluations;
  bench.counters["obstacle_min_m"] = result.obstacle_minimum.distance;
}

void BM_SelfDistanceObstacles(benchmark::State& bench)
{
  const Humanoid& robot = humanoid();
  SelfDistanceCalculator self_distance(robot.model, robot.config.capsules, robot.config.zones);
  SelfDistanceResult result = self_distance.makeResult();
  KinematicState state = robot.model.makeState();
  const Eigen::VectorXd q = posture("rest");
  robot.model.forwardKinematics(q, state);
  self_distance.setObstacles(obstacles(static_cast<int>(bench.range(0)), state));
  for (auto _ : bench)
  {
    robot.model.forwardKinematics(q, state);
    self_distance.compute(state, result);
    double distance = result.obstacle_minimum.distance;
    benchmark::DoNotOptimize(distance);
  }
  setObstacleCounters(bench, result);
}
BENCHMARK(BM_SelfDistanceObstacles)->Arg(10)->Arg(100);

// `count` points: a wall 0.15 m in front of the wrists (1.2 m square) and a table 0.1 m under
// them reaching from 0.13 m in front of the wrists, sampled on grids.
std::vector<Eigen::Vector3d> cloudPoints(int count, const KinematicState& state)
{
  const Humanoid& robot = humanoid();
  const Eigen::Vector3d wrist = state.link_poses[robot.model.linkIndex("l_wrist")].translation();
  const int per_surface = count / 2;
  const int side = static_cast<int>(std::sqrt(static_cast<double>(per_surface)));
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
    {
      const double u = -0.6 + 1.2 * i / (side - 1);
      const double v = -0.6 + 1.2 * j / (side - 1);
      points.emplace_back(wrist.x() + 0.15, u, wrist.z() + v);                    // the wall
      points.emplace_back(wrist.x() + 0.38 + 0.25 * v / 0.6, u, wrist.z() - 0.1);  // the table
    }
  while (static_cast<int>(points.size()) < count)
    points.push_back(points.back());
  return points;
}

void BM_SelfDistanceCloud(benchmark::State& bench)
{
  const Humanoid& robot = humanoid();
  ObstacleConfig config = parseObstacleConfig(loadYamlFile(std::string(SCA_SOURCE_DIR) + "/config/humanoid.yaml"),
                                              robot.config.zones);
  SelfDistanceCalculator self_distance(robot.model, robot.config.capsules, robot.config.zones, config);
  SelfDistanceResult result = self_distance.makeResult();
  KinematicState state = robot.model.makeState();
  const Eigen::VectorXd q = posture("rest");
  robot.model.forwardKinematics(q, state);
  auto cloud = std::make_shared<const ObstacleCloud>(cloudPoints(static_cast<int>(bench.range(0)), state), state,
                                                     robot.config.capsules, config);
  self_distance.setObstacleCloud(cloud);
  for (auto _ : bench)
  {
    robot.model.forwardKinematics(q, state);
    self_distance.compute(state, result);
    double distance = result.obstacle_minimum.distance;
    benchmark::DoNotOptimize(distance);
  }
  setObstacleCounters(bench, result);
  bench.counters["voxels"] = static_cast<double>(cloud->voxels().size());
}
BENCHMARK(BM_SelfDistanceCloud)->Arg(10000);

void BM_ObstacleCloudBuild(benchmark::State& bench)
{
  const Humanoid& robot = humanoid();
  ObstacleConfig config = parseObstacleConfig(loadYamlFile(std::string(SCA_SOURCE_DIR) + "/config/humanoid.yaml"),
                                              robot.config.zones);
  KinematicState state = robot.model.makeState();
  robot.model.forwardKinematics(posture("rest"), state);
  const std::vector<Eigen::Vector3d> points = cloudPoints(static_cast<int>(bench.range(0)), state);
  for (auto _ : bench)
  {
    ObstacleCloud cloud(points, state, robot.config.capsules, config);
    benchmark::DoNotOptimize(cloud.voxels().size());
  }
}
BENCHMARK(BM_ObstacleCloudBuild)->Arg(10000)->Unit(benchmark::kMillisecond);

// An FCL object posed like the core poses it (capsule centred on the midpoint along local z).
std::unique_ptr<fcl::CollisionObjectd> posedObject(const Primitive& p, const Eigen::Isometry3d& link_pose)
{
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  if (p.is_sphere)
  {
    frame.translation() = p.a;
    geometry = std::make_shared<fcl::Sphered>(p.radius);
  }
  else
  {
    frame.translation() = 0.5 * (p.a + p.b);
    if ((p.b - p.a).norm() > 0.0)
      frame.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), p.b - p.a).toRotationMatrix();
    geometry = std::make_shared<fcl::Capsuled>(p.radius, (p.b - p.a).norm());
  }
  return std::make_unique<fcl::CollisionObjectd>(geometry, link_pose * frame);
}

// The narrow-phase calls of one cycle, replayed outside SelfDistanceCalculator.
struct CycleCalls
{
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  std::vector<std::pair<const fcl::CollisionObjectd*, const fcl::CollisionObjectd*>> calls;
  SelfDistanceResult result;
};

bool cycleCalls(benchmark::State& bench, const std::string& name, CycleCalls& out)
{
  const Humanoid& robot = humanoid();
  const CapsuleModel& capsules = robot.config.capsules;
  SelfDistanceCalculator self_distance(robot.model, capsules, robot.config.zones);
  out.result = self_distance.makeResult();
  KinematicState state = robot.model.makeState();
  robot.model.forwardKinematics(posture(name), state);
  self_distance.compute(state, out.result);

  // Every pair on the coarse model, the warning-zone pairs fine x fine, in the cycle's order.
  auto add = [&](const Segment& a, const Primitive& pa, const Segment& b, const Primitive& pb) {
    out.objects.push_back(posedObject(pa, state.link_poses[a.link_index]));
    out.objects.push_back(posedObject(pb, state.link_poses[b.link_index]));
    out.calls.emplace_back(out.objects[out.objects.size() - 2].get(), out.objects.back().get());
  };
  std::size_t listed = 0;
  for (int k = 0; k < static_cast<int>(capsules.pairs.size()); ++k)
  {
    const Segment& a = capsules.segments[capsules.pairs[k].a];
    const Segment& b = capsules.segments[capsules.pairs[k].b];
    add(a, a.coarse, b, b.coarse);
    if (listed < out.result.pairs.size() && out.result.pairs[listed].pair == k)
    {
      ++listed;
      for (const Primitive& pa : a.fine)
        for (const Primitive& pb : b.fine)
          add(a, pa, b, pb);
    }
  }
  if (static_cast<int>(out.calls.size()) != out.result.coarse_evaluations + out.result.fine_evaluations)
  {
    bench.SkipWithError("the replay does not match the cycle's narrow-phase call count");
    return false;
  }
  return checkPosture(bench, name, out.result);
}

void BM_SelfDistanceNarrowPhase(benchmark::State& bench, const std::string& name)
{
  CycleCalls cycle;
  if (!cycleCalls(bench, name, cycle))
    return;
  for (auto _ : bench)
  {
    for (const auto& call : cycle.calls)
    {
      const fcl::CollisionObjectd& a = *call.first;
      const fcl::CollisionObjectd& b = *call.second;
      const bool sphere_a = a.getNodeType() == fcl::GEOM_SPHERE;
      const bool sphere_b = b.getNodeType() == fcl::GEOM_SPHERE;
      double distance;
      Eigen::Vector3d pa, pb;
      if (!sphere_a && !sphere_b)
        fcl::detail::capsuleCapsuleDistance(static_cast<const fcl::Capsuled&>(*a.collisionGeometry()),
                                            a.getTransform(),
                                            static_cast<const fcl::Capsuled&>(*b.collisionGeometry()),
                                            b.getTransform(), &distance, &pa, &pb);
      else if (sphere_a && !sphere_b)
        fcl::detail::sphereCapsuleDistance(static_cast<const fcl::Sphered&>(*a.collisionGeometry()),
                                           a.getTransform(),
                                           static_cast<const fcl::Capsuled&>(*b.collisionGeometry()),
                                           b.getTransform(), &distance, &pa, &pb);
      else if (!sphere_a && sphere_b)
        fcl::detail::sphereCapsuleDistance(static_cast<const fcl::Sphered&>(*b.collisionGeometry()),
                                           b.getTransform(),
                                           static_cast<const fcl::Capsuled&>(*a.collisionGeometry()),
                                           a.getTransform(), &distance, &pb, &pa);
      else
        fcl::detail::sphereSphereDistance(static_cast<const fcl::Sphered&>(*a.collisionGeometry()),
                                          a.getTransform(),
                                          static_cast<const fcl::Sphered&>(*b.collisionGeometry()),
                                          b.getTransform(), &distance, &pa, &pb);
      benchmark::DoNotOptimize(distance);
      benchmark::DoNotOptimize(pa);
      benchmark::DoNotOptimize(pb);
    }
  }
  setCounters(bench, cycle.result);
}
BENCHMARK_CAPTURE(BM_SelfDistanceNarrowPhase, rest, std::string("rest"));
BENCHMARK_CAPTURE(BM_SelfDistanceNarrowPhase, near, std::string("near"));

void BM_SelfDistanceFclDispatch(benchmark::State& bench, const std::string& name)
{
  CycleCalls cycle;
  if (!cycleCalls(bench, name, cycle))
    return;
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  for (auto _ : bench)
  {
    for (const auto& call : cycle.calls)
    {
      fcl::DistanceResultd fcl_result;
      fcl::distance(call.first, call.second, request, fcl_result);
      benchmark::DoNotOptimize(fcl_result.min_distance);
      benchmark::DoNotOptimize(fcl_result.nearest_points[0]);
    }
  }
  setCounters(bench, cycle.result);
}
BENCHMARK_CAPTURE(BM_SelfDistanceFclDispatch, rest, std::string("rest"));
BENCHMARK_CAPTURE(BM_SelfDistanceFclDispatch, near, std::string("near"));

// One pair for the three single-pair benchmarks: the coarse left forearm against the coarse
// torso at the rest posture (the nearest pair there).
struct OnePair
{
  Primitive a, b;
  Eigen::Isometry3d pose_a, pose_b;
};

OnePair forearmTorso()
{
  const Humanoid& robot = humanoid();
  const CapsuleModel& capsules = robot.config.capsules;
  KinematicState state = robot.model.makeState();
  robot.model.forwardKinematics(robot.config.rest_posture, state);
  const int forearm = capsules.segmentIndex("l_forearm");
  const int torso = capsules.segmentIndex("torso");
  if (forearm < 0 || torso < 0)
    throw std::runtime_error("humanoid has no l_forearm or torso segment");
  const Segment& a = capsules.segments[forearm];
  const Segment& b = capsules.segments[torso];
  return { a.coarse, b.coarse, state.link_poses[a.link_index], state.link_poses[b.link_index] };
}

void BM_FclCapsulePair(benchmark::State& bench)
{
  const OnePair pair = forearmTorso();
  const auto a = posedObject(pair.a, pair.pose_a);
  const auto b = posedObject(pair.b, pair.pose_b);
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  for (auto _ : bench)
  {
    fcl::DistanceResultd result;
    fcl::distance(a.get(), b.get(), request, result);
    benchmark::DoNotOptimize(result.min_distance);
    benchmark::DoNotOptimize(result.nearest_points[0]);
  }
}
BENCHMARK(BM_FclCapsulePair);

void BM_FclCapsulePairNarrowPhase(benchmark::State& bench)
{
  const OnePair pair = forearmTorso();
  const auto a = posedObject(pair.a, pair.pose_a);
  const auto b = posedObject(pair.b, pair.pose_b);
  const auto& ca = static_cast<const fcl::Capsuled&>(*a->collisionGeometry());
  const auto& cb = static_cast<const fcl::Capsuled&>(*b->collisionGeometry());
  for (auto _ : bench)
  {
    double distance;
    Eigen::Vector3d pa, pb;
    fcl::detail::capsuleCapsuleDistance(ca, a->getTransform(), cb, b->getTransform(), &distance, &pa, &pb);
    benchmark::DoNotOptimize(distance);
    benchmark::DoNotOptimize(pa);
    benchmark::DoNotOptimize(pb);
  }
}
BENCHMARK(BM_FclCapsulePairNarrowPhase);

void BM_ClosedFormCapsulePair(benchmark::State& bench)
{
  const OnePair pair = forearmTorso();
  const Eigen::Vector3d a0 = pair.pose_a * pair.a.a, a1 = pair.pose_a * pair.a.b;
  const Eigen::Vector3d b0 = pair.pose_b * pair.b.a, b1 = pair.pose_b * pair.b.b;
  for (auto _ : bench)
  {
    const SweptLineDistance d = sweptLineDistance(a0, a1, pair.a.radius, b0, b1, pair.b.radius);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_ClosedFormCapsulePair);

// The fitted robots (fit_capsules' output), each with its URDF: the cycle of BM_SelfDistance at
// the rest posture and over random postures within the joint limits (the walking DOFs at 0),
// one posture per iteration from a fixed set.
struct FittedRobot
{
  KinematicModel model;
  RobotConfig config;
  std::vector<Eigen::VectorXd> postures;
};

const FittedRobot& fitted(const std::string& urdf, const std::string& yaml)
{
  static std::map<std::string, std::unique_ptr<FittedRobot>> robots;
  std::unique_ptr<FittedRobot>& robot = robots[urdf];
  if (!robot)
  {
    const std::string source = SCA_SOURCE_DIR;
    std::ifstream file(source + "/" + urdf);
    std::stringstream text;
    text << file.rdbuf();
    const YAML::Node root = loadYamlFile(source + "/" + yaml);
    KinematicModel model = modelFromUrdf(text.str(), root);
    RobotConfig config = parseRobotConfig(root, model);
    robot.reset(new FittedRobot{std::move(model), std::move(config), {}});
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int k = 0; k < 64; ++k)
    {
      Eigen::VectorXd q = robot->config.rest_posture;
      for (int i = 0; i < robot->model.dofCount(); ++i)
      {
        const Dof& d = robot->model.dofs()[static_cast<std::size_t>(i)];
        if (std::isfinite(d.lower) && std::isfinite(d.upper) && d.upper - d.lower < 10.0)
          q[i] = d.lower + (d.upper - d.lower) * unit(rng);
      }
      robot->postures.push_back(q);
    }
  }
  return *robot;
}

void BM_SelfDistanceFitted(benchmark::State& bench, const std::string& urdf, const std::string& yaml, bool random)
{
  const FittedRobot& robot = fitted(urdf, yaml);
  SelfDistanceCalculator self_distance(robot.model, robot.config.capsules, robot.config.zones);
  SelfDistanceResult result = self_distance.makeResult();
  KinematicState state = robot.model.makeState();
  std::size_t k = 0;
  double calls = 0.0, pairs = 0.0, cycles = 0.0;
  for (auto _ : bench)
  {
    const Eigen::VectorXd& q = random ? robot.postures[k++ % robot.postures.size()] : robot.config.rest_posture;
    robot.model.forwardKinematics(q, state);
    self_distance.compute(state, result);
    benchmark::DoNotOptimize(result.minimum.distance);
    calls += result.coarse_evaluations + result.fine_evaluations;
    pairs += static_cast<double>(result.pairs.size());
    cycles += 1.0;
  }
  bench.counters["checked_pairs"] = static_cast<double>(robot.config.capsules.pairs.size());
  bench.counters["dofs"] = robot.model.dofCount();
  bench.counters["links"] = robot.model.linkCount();
  bench.counters["narrow_phase_calls"] = calls / std::max(cycles, 1.0);
  bench.counters["warning_pairs"] = pairs / std::max(cycles, 1.0);
}
BENCHMARK_CAPTURE(BM_SelfDistanceFitted, biped7_rest, std::string("urdf/biped7.urdf"), std::string("config/biped7.yaml"),
                  false);
BENCHMARK_CAPTURE(BM_SelfDistanceFitted, biped7_random, std::string("urdf/biped7.urdf"),
                  std::string("config/biped7.yaml"), true);
BENCHMARK_CAPTURE(BM_SelfDistanceFitted, h1_rest, std::string("test/data/h1/h1.urdf"),
                  std::string("test/data/h1/h1.yaml"), false);
BENCHMARK_CAPTURE(BM_SelfDistanceFitted, h1_random, std::string("test/data/h1/h1.urdf"),
                  std::string("test/data/h1/h1.yaml"), true);
BENCHMARK_CAPTURE(BM_SelfDistanceFitted, g1_rest, std::string("test/data/g1/g1_29dof_rev_1_0.urdf"),
                  std::string("test/data/g1/g1.yaml"), false);
BENCHMARK_CAPTURE(BM_SelfDistanceFitted, g1_random, std::string("test/data/g1/g1_29dof_rev_1_0.urdf"),
                  std::string("test/data/g1/g1.yaml"), true);

}  // namespace
