// One full whole-body control cycle (MotionController::step: trajectories, FK, both effector
// Jacobians, the weighted damped pseudo-inverse and projector, limits, second-order
// correction) on the shipped humanoid, with both hands tracking moving targets and the command
// fed back as the next measurement (a perfect plant). Budget: under 20 us.
#include <self_collision_avoidance/motion_control.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>

namespace
{
using namespace self_collision_avoidance;

struct Setup
{
  std::shared_ptr<const KinematicModel> model;
  RobotConfig robot;
  MotionControlConfig config;
};

const Setup& humanoid()
{
  static const Setup setup = [] {
    Setup s;
    s.model = std::make_shared<const KinematicModel>(
        KinematicModel::fromUrdfFile(std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf"));
    const YAML::Node yaml = loadYamlFile(std::string(SCA_SOURCE_DIR) + "/config/humanoid.yaml");
    s.robot = parseRobotConfig(yaml, *s.model);
    s.config = parseMotionControlConfig(yaml["motion_control"], *s.model, "motion_control");
    return s;
  }();
  return setup;
}

// state.range(0) == 0: both targets reachable, circling in front of the shoulders (the common
// case). 1: the left target 0.5 m beyond reach, so the robot walks (walking DOFs in the IK, the
// arm at its reach boundary: more limit passes).
void BM_ControlStep(benchmark::State& state)
{
  const Setup& s = humanoid();
  MotionController controller(s.model, s.robot, s.config);
  MotionControlInput input = controller.makeInput();
  KinematicState kin = s.model->makeState();
  s.model->forwardKinematics(s.robot.rest_posture, kin);
  const int left = controller.effectorIndex("left_arm");
  const int right = controller.effectorIndex("right_arm");
  const Eigen::Vector3d left_center =
      kin.link_poses[controller.effector(left).link_index].translation() + Eigen::Vector3d(0.15, 0.0, 0.2);
  const Eigen::Vector3d right_center =
      kin.link_poses[controller.effector(right).link_index].translation() + Eigen::Vector3d(0.15, 0.0, 0.2);
  const bool walk = state.range(0) == 1;
  input.effectors[left].has_target = true;
  input.effectors[right].has_target = true;
  double t = 0.0;
  long passes = 0;
  long cycles = 0;
  for (auto _ : state)
  {
    t += input.dt;
    const Eigen::Vector3d circle(0.0, 0.08 * std::cos(2.0 * t), 0.08 * std::sin(2.0 * t));
    input.effectors[left].target = walk ? Eigen::Vector3d(left_center + Eigen::Vector3d(0.8, 0.0, 0.0))
                                        : Eigen::Vector3d(left_center + circle);
    input.effectors[right].target = right_center - circle;
    const MotionControlOutput& out = controller.step(input);
    input.q = out.q_cmd;
    passes += out.limit_passes;
    ++cycles;
    benchmark::DoNotOptimize(out.q_cmd.data());
  }
  state.counters["limit_passes"] = static_cast<double>(passes) / static_cast<double>(std::max(cycles, 1L));
  state.SetLabel(walk ? "left target beyond reach (walking)" : "both targets reachable");
}
BENCHMARK(BM_ControlStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
