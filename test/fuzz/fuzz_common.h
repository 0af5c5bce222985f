// Shared by the libFuzzer targets (test/fuzz, scripts/fuzz): the humanoid, loaded once.
#pragma once

#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/robot_config.h>

#include <fuzzer/FuzzedDataProvider.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

namespace self_collision_avoidance
{
namespace fuzz
{
struct Humanoid
{
  Humanoid()
  {
    model = std::make_shared<const KinematicModel>(
        KinematicModel::fromUrdfFile(std::string(SCA_SOURCE_DIR) + "/urdf/humanoid.urdf"));
    yaml = loadYamlFile(std::string(SCA_SOURCE_DIR) + "/config/humanoid.yaml");
    robot = parseRobotConfig(yaml, *model);
    control = parseMotionControlConfig(yaml["motion_control"], *model, "motion_control");
  }
  std::shared_ptr<const KinematicModel> model;
  YAML::Node yaml;
  RobotConfig robot;
  MotionControlConfig control;
};

inline const Humanoid& humanoid()
{
  static const Humanoid h;
  return h;
}

// A violated property: print it and abort, which libFuzzer reports as a crash with the input.
#define SCA_FUZZ_ASSERT(condition, what)                                      \
  do                                                                          \
  {                                                                           \
    if (!(condition))                                                         \
    {                                                                         \
      std::fprintf(stderr, "property violated: %s (%s)\n", what, #condition); \
      std::abort();                                                           \
    }                                                                         \
  } while (0)

// A double that is often special: NaN, +-inf, huge, tiny, or an ordinary value in [lo, hi].
inline double fuzzedDouble(FuzzedDataProvider& data, double lo, double hi)
{
  switch (data.ConsumeIntegralInRange<int>(0, 7))
  {
    case 0:
      return data.ConsumeFloatingPoint<double>();  // anything, incl. NaN and inf
    case 1:
      return std::numeric_limits<double>::quiet_NaN();
    case 2:
      return (data.ConsumeBool() ? 1 : -1) * std::numeric_limits<double>::infinity();
    case 3:
      return (data.ConsumeBool() ? 1 : -1) * 1e300;
    default:
      return data.ConsumeFloatingPointInRange<double>(lo, hi);
  }
}

// The outputs of a control cycle: finite, inside the limits, within the velocity limits; after
// a cycle that computed (Ok) from measured q, |q_cmd - clamp(q)| <= (1 + command_lead) x velocity
// limit x dt (the step starts at most command_lead steps ahead of the measurement).
inline void checkCommand(const KinematicModel& model, const MotionControlOutput& out, const Eigen::VectorXd& q,
                         double dt, double command_lead)
{
  if (out.status == MotionControlStatus::NoState)
    return;
  SCA_FUZZ_ASSERT(out.q_cmd.allFinite(), "q_cmd finite");
  SCA_FUZZ_ASSERT(out.qdot_cmd.allFinite(), "qdot_cmd finite");
  SCA_FUZZ_ASSERT(out.walk_velocity.allFinite(), "walk_velocity finite");
  const Eigen::VectorXd lower = model.lowerLimits(), upper = model.upperLimits(), vmax = model.velocityLimits();
  for (int i = 0; i < out.q_cmd.size(); ++i)
  {
    SCA_FUZZ_ASSERT(out.q_cmd[i] >= lower[i] && out.q_cmd[i] <= upper[i], "q_cmd inside the limits");
    SCA_FUZZ_ASSERT(std::abs(out.qdot_cmd[i]) <= vmax[i] * (1 + 1e-9), "qdot_cmd within the velocity limit");
    if (out.status == MotionControlStatus::Ok)
    {
      // One velocity step from where the step starts, at most command_lead steps ahead of the
      // measurement (include/self_collision_avoidance/motion_control.h, step 1).
      const double q_ref = std::min(std::max(q[i], lower[i]), upper[i]);
      SCA_FUZZ_ASSERT(std::abs(out.q_cmd[i] - q_ref) <= (1.0 + command_lead) * vmax[i] * dt * (1 + 1e-9) + 1e-12,
                      "no command jump");
    }
  }
}

}  // namespace fuzz
}  // namespace self_collision_avoidance
