// One collision-avoidance cycle (paper eqs. 5-10) on the shipped humanoid with a pair inside the
// yellow zone and both effectors holding a target: eq. 5, the two closest-point Jacobians (J_p),
// eq. 9, the joint center, and per effector its Jacobian, eq. 10 and the filtered interval.
// The forward kinematics and the self distance are inputs of the cycle and are not timed here
// (they have their own benchmarks).
#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/self_distance.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
namespace sca = self_collision_avoidance;

struct AvoidanceFixture
{
  AvoidanceFixture()
    : model(sca::KinematicModel::fromUrdfFile(std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf"))
    , yaml(sca::loadYamlFile(std::string(SCA_SOURCE_DIR) + "/config/humanoid.yaml"))
    , robot(sca::parseRobotConfig(yaml, model))
    , params(sca::parseCollisionAvoidanceParams(yaml, model, robot))
    , state(model.makeState())
  {
    sca::SelfDistanceCalculator calculator(model, robot.capsules, robot.zones);
    result = calculator.makeResult();
    // Random arm postures (fixed seed) until the smallest pair is inside the yellow zone and
    // outside the red zone: the cycle then computes the whole virtual force and interval.
    std::mt19937 rng(2006);
    for (int attempt = 0; attempt < 100000; ++attempt)
    {
      Eigen::VectorXd q = robot.rest_posture;
      for (int i = 0; i < model.dofCount(); ++i)
      {
        const std::string& name = model.dofs()[i].name;
        if (name.find("shoulder") == std::string::npos && name.find("elbow") == std::string::npos)
          continue;
        q[i] = std::uniform_real_distribution<double>(model.dofs()[i].lower, model.dofs()[i].upper)(rng);
      }
      model.forwardKinematics(q, state);
      calculator.compute(state, result);
      if (result.minimum.distance > robot.zones.red_zone && result.minimum.distance < robot.zones.yellow_zone)
        break;
    }
    if (!(result.minimum.distance < robot.zones.yellow_zone))
      throw std::runtime_error("no posture inside the yellow zone found");
    targets.resize(robot.effectors.size());
    for (std::size_t e = 0; e < targets.size(); ++e)
    {
      // A target 0.1 m from the effector, so that the approach-distance term is active too.
      targets[e].active = true;
      targets[e].position =
          state.link_poses[robot.effectors[e].link_index].translation() + Eigen::Vector3d(0.1, 0.0, -0.05);
    }
  }

  sca::KinematicModel model;
  YAML::Node yaml;
  sca::RobotConfig robot;
  sca::CollisionAvoidanceParams params;
  sca::KinematicState state;
  sca::SelfDistanceResult result;
  std::vector<sca::EffectorTarget> targets;
};

void BM_AvoidanceStep(benchmark::State& bench)
{
  static const AvoidanceFixture fixture;
  sca::CollisionAvoidance avoidance(fixture.model, fixture.robot, fixture.params);
  sca::AvoidanceOutput out = avoidance.makeOutput();
  for (auto _ : bench)
  {
    avoidance.step(fixture.state, fixture.result, fixture.targets, 0.001, out);
    benchmark::DoNotOptimize(out.joint_center.data());
    benchmark::DoNotOptimize(out.intervals.data());
  }
  if (out.pushing_pairs < 1 || out.emergency_stop)
    bench.SkipWithError("the benchmark posture is not inside the yellow zone");
  bench.counters["min_distance_mm"] = 1000.0 * fixture.result.minimum.distance;
  // The shipped `pairs: all` pushes with every pair inside the yellow zone: each costs two point
  // Jacobians (the paper's `smallest`: always one pair).
  bench.counters["pushing_pairs"] = out.pushing_pairs;
}
BENCHMARK(BM_AvoidanceStep);

}  // namespace
