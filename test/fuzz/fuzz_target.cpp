// libFuzzer target: <effector>/target message -> core (checkTargetMsg and checkTargetDistance,
// the checks of the motion control and collision avoidance nodelets), then control cycles of
// the motion control with the target. Properties: nothing crashes; an accepted target is
// finite and within input_checks.max_target_distance; the command is finite, inside the limits
// and does not jump.
#include "fuzz_common.h"

#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/message_checks.h>

#include <geometry_msgs/PointStamped.h>

using namespace self_collision_avoidance;
using namespace self_collision_avoidance::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size)
{
  const Humanoid& h = humanoid();
  static MotionController controller(h.model, h.robot, h.control);
  static KinematicState state = h.model->makeState();
  controller.reset();
  MotionControlInput input = controller.makeInput();
  FuzzedDataProvider data(bytes, size);
  const InputChecks& checks = h.robot.input_checks;
  const std::string root = h.model->linkName(h.model->rootLink());
  const double now = 1000.0;
  const int cycles = data.ConsumeIntegralInRange<int>(1, 8);
  for (int k = 0; k < cycles && data.remaining_bytes() > 0; ++k)
  {
    geometry_msgs::PointStamped msg;
    msg.header.frame_id = data.ConsumeBool() ? root : data.ConsumeRandomLengthString(12);
    const double stamp = data.ConsumeBool() ? 0.0 : now + fuzzedDouble(data, -20.0, 20.0);
    if (std::isfinite(stamp) && stamp >= 0.0 && stamp < 4e9)
      msg.header.stamp.fromSec(stamp);
    msg.point.x = fuzzedDouble(data, -8.0, 8.0);
    msg.point.y = fuzzedDouble(data, -8.0, 8.0);
    msg.point.z = fuzzedDouble(data, -8.0, 8.0);
    const int e = data.ConsumeIntegralInRange<int>(0, controller.effectorCount() - 1);
    std::string error;
    if (checkTargetMsg(msg, checks, now, error) && msg.header.frame_id == root)
    {
      SCA_FUZZ_ASSERT(toEigen(msg.point).allFinite(), "accepted target finite");
      h.model->forwardKinematics(input.q, state);
      const Eigen::Vector3d effector =
          state.link_poses[static_cast<std::size_t>(controller.effector(e).link_index)].translation();
      if (checkTargetDistance(toEigen(msg.point), effector, checks.max_target_distance, error))
        SCA_FUZZ_ASSERT((toEigen(msg.point) - effector).norm() <= checks.max_target_distance, "near");
    }
    // The core gets the raw point too: it must refuse what the nodelet would have refused.
    input.effectors[static_cast<std::size_t>(e)].has_target = data.ConsumeIntegralInRange<int>(0, 7) != 0;
    input.effectors[static_cast<std::size_t>(e)].target = toEigen(msg.point);
    const int steps = data.ConsumeIntegralInRange<int>(1, 50);
    for (int s = 0; s < steps; ++s)
    {
      const MotionControlOutput& out = controller.step(input);
      checkCommand(*h.model, out, input.q, input.dt, controller.config().command_lead);
      for (const EffectorOutput& o : out.effectors)
        SCA_FUZZ_ASSERT(!o.has_target || o.target.allFinite(), "target in use finite");
      if (out.status == MotionControlStatus::Ok)
        input.q = out.q_cmd;
    }
  }
  return 0;
}
