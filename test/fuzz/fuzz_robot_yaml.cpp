// libFuzzer target: the robot YAML loaders (parseRobotConfig, the sections of the motion
// control, collision avoidance, simulation, input checks) against the humanoid URDF, and the
// components built from an accepted config. Property: a bad document is refused with a
// ConfigError (or a YAML parse error), never a crash or another exception.
#include "fuzz_common.h"

#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/simulation/kinematic_sim.h>

#include <stdexcept>

using namespace self_collision_avoidance;
using namespace self_collision_avoidance::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size)
{
  const Humanoid& h = humanoid();
  const std::string text(reinterpret_cast<const char*>(bytes), size);
  try
  {
    const YAML::Node root = YAML::Load(text);
    const RobotConfig robot = parseRobotConfig(root, *h.model);
    const MotionControlConfig control = parseMotionControlConfig(root["motion_control"], *h.model, "motion_control");
    const CollisionAvoidanceParams params = parseCollisionAvoidanceParams(root, *h.model, robot);
    parseKinematicSimConfig(root["simulation"], "simulation");
    // Accepted: the components must take it.
    MotionController controller(h.model, robot, control);
    CollisionAvoidance avoidance(*h.model, robot, params);
    MotionControlInput input = controller.makeInput();
    checkCommand(*h.model, controller.step(input), input.q, input.dt, controller.config().command_lead);
  }
  catch (const ConfigError&)
  {
  }
  catch (const YAML::Exception&)
  {
  }
  return 0;
}
