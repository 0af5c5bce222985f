#include <self_collision_avoidance/ros/self_distance_conversions.h>

#include <self_collision_avoidance/ros/conversions.h>

namespace self_collision_avoidance
{
static_assert(static_cast<int>(Zone::Free) == SelfDistance::FREE && static_cast<int>(Zone::Warning) == SelfDistance::WARNING &&
                  static_cast<int>(Zone::Yellow) == SelfDistance::YELLOW && static_cast<int>(Zone::Red) == SelfDistance::RED,
              "zones.h and msg/SelfDistance.msg disagree on the zone values");

void toSegmentPairDistanceMsg(const KinematicModel& model, const PairDistance& pair, SegmentPairDistance& msg)
{
  msg.link_a = pair.link_a >= 0 ? model.linkName(pair.link_a) : std::string();
  msg.link_b = pair.link_b >= 0 ? model.linkName(pair.link_b) : std::string();
  msg.primitive_a = pair.primitive_a;
  msg.primitive_b = pair.primitive_b;
  msg.point_a = toPointMsg(pair.point_a);
  msg.point_b = toPointMsg(pair.point_b);
  msg.point_a_local = toPointMsg(pair.point_a_local);
  msg.point_b_local = toPointMsg(pair.point_b_local);
  msg.normal = toVector3Msg(pair.normal);
  msg.distance = pair.distance;
  msg.layer = pair.layer == Layer::Fine ? SegmentPairDistance::FINE : SegmentPairDistance::COARSE;
}

void toSelfDistanceMsg(const KinematicModel& model, const SelfDistanceResult& result, SelfDistance& msg)
{
  msg.min_distance = result.minimum.distance;
  msg.zone = static_cast<std::uint8_t>(result.zone);  // zones.h: same values as the constants
  toSegmentPairDistanceMsg(model, result.minimum, msg.minimum);
  msg.min_link_a = msg.minimum.link_a;
  msg.min_link_b = msg.minimum.link_b;
  msg.min_vector = toVector3Msg(result.minimum.p());
  msg.pairs.resize(result.pairs.size());
  for (std::size_t i = 0; i < result.pairs.size(); ++i)
    toSegmentPairDistanceMsg(model, result.pairs[i], msg.pairs[i]);
  msg.coarse_evaluations = static_cast<std::uint32_t>(result.coarse_evaluations);
  msg.fine_evaluations = static_cast<std::uint32_t>(result.fine_evaluations);
}

}  // namespace self_collision_avoidance
