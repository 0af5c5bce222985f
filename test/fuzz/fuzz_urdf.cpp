// libFuzzer target: the URDF loader (KinematicModel::fromUrdfString). Property: a bad URDF is
// refused with a ModelError, never a crash or another exception; an accepted model has finite
// forward kinematics inside its limits.
#include "fuzz_common.h"

using namespace self_collision_avoidance;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size)
{
  const std::string text(reinterpret_cast<const char*>(bytes), size);
  try
  {
    const KinematicModel model = KinematicModel::fromUrdfString(text);
    KinematicState state = model.makeState();
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());
    for (int i = 0; i < q.size(); ++i)
      q[i] = std::min(std::max(0.0, model.dofs()[i].lower), model.dofs()[i].upper);
    model.forwardKinematics(q, state);
    for (const auto& pose : state.link_poses)
      SCA_FUZZ_ASSERT(pose.matrix().allFinite(), "finite link poses");
  }
  catch (const ModelError&)
  {
  }
  return 0;
}
