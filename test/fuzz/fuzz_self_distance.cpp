// libFuzzer target: a serialised self_distance message -> the collision avoidance's input path
// (ros::serialization, fromSelfDistanceMsg, CollisionAvoidance::step), as its nodelet runs it.
// The input drives the construction of a message near the humanoid's own (real link names and
// unknown ones, special doubles, too many pairs, bad layers and zones), which is serialised and
// read back. (Raw bytes would mostly test roscpp's deserializer, which sizes an array from its
// length prefix before reading it; the transport hands over whole messages.) Properties: nothing crashes; a refused message names the field;
// whenever a distance, normal or closest point the cycle reads is not finite, the cycle holds
// (out.hold) and its zone is never free; the outputs are always finite, whatever finite values
// (huge ones included) the message carries; a cycle that does not hold reports the zone of its
// min_distance.
#include "fuzz_common.h"

#include <self_collision_avoidance/SelfDistance.h>
#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/self_distance_conversions.h>
#include <self_collision_avoidance/self_distance.h>

#include <ros/serialization.h>

#include <vector>

using namespace self_collision_avoidance;
using namespace self_collision_avoidance::fuzz;

namespace
{
const std::string& linkName(FuzzedDataProvider& data, const KinematicModel& model)
{
  static const std::string unknown = "no_such_link";
  static const std::string none;  // "no pair"
  switch (data.ConsumeIntegralInRange<int>(0, 15))
  {
    case 0:
      return unknown;
    case 1:
      return none;
    default:
      break;
  }
  return model.linkName(data.ConsumeIntegralInRange<int>(0, model.linkCount() - 1));
}

void fuzzPair(FuzzedDataProvider& data, const KinematicModel& model, SegmentPairDistance& pair)
{
  pair.link_a = linkName(data, model);
  pair.link_b = linkName(data, model);
  pair.point_a.x = fuzzedDouble(data, -1.0, 1.0);
  pair.point_b.z = fuzzedDouble(data, 0.0, 1.5);
  pair.normal.x = fuzzedDouble(data, -1.0, 1.0);
  pair.normal.y = fuzzedDouble(data, -1.0, 1.0);
  pair.distance = fuzzedDouble(data, -0.01, 0.2);
  pair.layer = data.ConsumeIntegralInRange<std::uint8_t>(0, 2);
}

// A message built from the fuzzer's bytes around the humanoid's self distance at rest.
SelfDistance constructed(FuzzedDataProvider& data, const Humanoid& h, const SelfDistance& rest)
{
  SelfDistance msg = rest;
  const KinematicModel& model = *h.model;
  if (data.ConsumeBool())
    fuzzPair(data, model, msg.minimum);
  msg.min_distance = data.ConsumeBool() ? msg.minimum.distance : fuzzedDouble(data, -0.01, 0.2);
  const int pairs = data.ConsumeIntegralInRange<int>(0, static_cast<int>(h.robot.capsules.pairs.size()) + 2);
  msg.pairs.resize(static_cast<std::size_t>(pairs), msg.minimum);
  for (SegmentPairDistance& p : msg.pairs)
    if (data.ConsumeBool())
      fuzzPair(data, model, p);
  msg.zone = data.ConsumeIntegralInRange<std::uint8_t>(0, 4);
  return msg;
}

bool pairFinite(const PairDistance& p)
{
  return std::isfinite(p.distance) && p.normal.allFinite() && p.point_a.allFinite() && p.point_b.allFinite();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size)
{
  const Humanoid& h = humanoid();
  const KinematicModel& model = *h.model;
  static const CollisionAvoidanceParams params = parseCollisionAvoidanceParams(h.yaml, model, h.robot);
  static SelfDistanceCalculator calculator(model, h.robot.capsules, h.robot.zones);
  static KinematicState state = model.makeState();
  static SelfDistance rest = [] {
    SelfDistance msg;
    SelfDistanceResult result = calculator.makeResult();
    humanoid().model->forwardKinematics(humanoid().robot.rest_posture, state);
    calculator.compute(state, result);
    toSelfDistanceMsg(*humanoid().model, result, msg);
    return msg;
  }();
  if (size == 0)
    return 0;

  // Built from the bytes, then through the wire format, as the nodelet receives it.
  FuzzedDataProvider data(bytes, size);
  const SelfDistance built = constructed(data, h, rest);
  std::vector<uint8_t> buffer(ros::serialization::serializationLength(built));
  ros::serialization::OStream out_stream(buffer.data(), static_cast<uint32_t>(buffer.size()));
  ros::serialization::serialize(out_stream, built);
  SelfDistance msg;
  ros::serialization::IStream in_stream(buffer.data(), static_cast<uint32_t>(buffer.size()));
  ros::serialization::deserialize(in_stream, msg);

  CollisionAvoidance avoidance(model, h.robot, params);
  AvoidanceOutput out = avoidance.makeOutput();
  SelfDistanceResult result = calculator.makeResult();
  model.forwardKinematics(h.robot.rest_posture, state);
  std::vector<EffectorTarget> targets(h.robot.effectors.size());
  targets[0].active = true;
  targets[0].position = state.link_poses[static_cast<std::size_t>(h.robot.effectors[0].link_index)].translation();
  std::string error;
  if (!fromSelfDistanceMsg(model, msg, h.robot.capsules.pairs.size(), h.robot.capsules.segments.size() * 129, result, error))
  {
    SCA_FUZZ_ASSERT(!error.empty(), "a refusal names the field");
    avoidance.refuseCycle(error.c_str(), out);
    SCA_FUZZ_ASSERT(out.hold, "a refused message holds");
  }
  else
  {
    avoidance.step(state, result, targets, 0.001, out);
    const bool no_pair = result.minimum.link_a < 0 && result.minimum.link_b < 0;
    bool finite = no_pair || pairFinite(result.minimum);
    for (const PairDistance& p : result.pairs)
      finite = finite && pairFinite(p);
    if (!finite)
    {
      SCA_FUZZ_ASSERT(out.hold, "a non-finite distance, normal or point holds");
      SCA_FUZZ_ASSERT(out.zone != Zone::Free, "a non-finite distance is never free");
      SCA_FUZZ_ASSERT(!out.reason.empty(), "a hold names the field");
    }
    if (!out.hold)
      SCA_FUZZ_ASSERT(out.zone == h.robot.zones.classify(out.min_distance), "the zone of min_distance");
  }
  SCA_FUZZ_ASSERT(out.joint_center.allFinite(), "joint_center finite");
  SCA_FUZZ_ASSERT(out.delta_q.allFinite() && out.delta_x.allFinite() && out.virtual_force.allFinite(),
                  "avoidance outputs finite");
  for (const TaskInterval& i : out.intervals)
    SCA_FUZZ_ASSERT(isValidInterval(i), "task intervals finite, lower <= 0 <= upper");
  return 0;
}
