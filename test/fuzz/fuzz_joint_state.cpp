// libFuzzer target: joint_states message -> core (readJointState, the check every nodelet that
// subscribes joint_states runs), then a control cycle of the motion control on what was
// accepted. Properties: nothing crashes; an accepted q is finite and within the limits plus
// input_checks.joint_limit_tolerance; a refusal names the problem and leaves q unchanged; the
// command is finite, inside the limits and does not jump.
#include "fuzz_common.h"

#include <self_collision_avoidance/ros/message_checks.h>

#include <sensor_msgs/JointState.h>

using namespace self_collision_avoidance;
using namespace self_collision_avoidance::fuzz;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size)
{
  const Humanoid& h = humanoid();
  static MotionController controller(h.model, h.robot, h.control);
  controller.reset();
  MotionControlInput input = controller.makeInput();
  FuzzedDataProvider data(bytes, size);
  const KinematicModel& model = *h.model;
  const InputChecks& checks = h.robot.input_checks;
  std::unique_ptr<JointNameMap> map = makeJointStateMap(model, checks);
  const double now = 1000.0;
  Eigen::VectorXd q = h.robot.rest_posture;
  const int messages = data.ConsumeIntegralInRange<int>(1, 4);
  for (int m = 0; m < messages && data.remaining_bytes() > 0; ++m)
  {
    sensor_msgs::JointState msg;
    const int names = data.ConsumeIntegralInRange<int>(0, model.dofCount() + 3);
    for (int i = 0; i < names; ++i)
    {
      // mostly real names (any order, repeats possible), sometimes unknown ones
      if (data.ConsumeIntegralInRange<int>(0, 9) == 0)
        msg.name.push_back(data.ConsumeRandomLengthString(16));
      else
        msg.name.push_back(model.dofs()[data.ConsumeIntegralInRange<int>(0, model.dofCount() - 1)].name);
    }
    const int positions = data.ConsumeBool() ? names : data.ConsumeIntegralInRange<int>(0, model.dofCount() + 3);
    for (int i = 0; i < positions; ++i)
      msg.position.push_back(fuzzedDouble(data, -4.0, 4.0));
    const double stamp = data.ConsumeBool() ? 0.0 : now + fuzzedDouble(data, -20.0, 20.0);
    if (std::isfinite(stamp) && stamp >= 0.0 && stamp < 4e9)
      msg.header.stamp.fromSec(stamp);
    const Eigen::VectorXd before = q;
    std::string error;
    if (readJointState(*map, msg, checks, now, q, error))
    {
      SCA_FUZZ_ASSERT(q.size() == model.dofCount(), "accepted q has every DOF");
      SCA_FUZZ_ASSERT(q.allFinite(), "accepted q finite");
      for (int i = 0; i < q.size(); ++i)
        SCA_FUZZ_ASSERT(q[i] >= model.dofs()[i].lower - checks.joint_limit_tolerance &&
                            q[i] <= model.dofs()[i].upper + checks.joint_limit_tolerance,
                        "accepted q within the limits + tolerance");
      input.q = q;
    }
    else
    {
      SCA_FUZZ_ASSERT(!error.empty(), "a refusal says why");
      SCA_FUZZ_ASSERT(q.size() == before.size() && (q.array() == before.array()).all(), "refused: q unchanged");
    }
    checkCommand(model, controller.step(input), input.q, input.dt, controller.config().command_lead);
  }
  return 0;
}
