#include <self_collision_avoidance/ros/self_distance_conversions.h>

#include <self_collision_avoidance/ros/conversions.h>

#include <cmath>
#include <string>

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

namespace
{
// `index` >= 0: the entry of `field` (built only for an error: nothing allocates on the way).
bool fromSegmentPairDistanceMsg(const KinematicModel& model, const SegmentPairDistance& m, const char* name,
                                long index, PairDistance& pair, std::string& error)
{
  const auto field = [&] { return std::string(name) + (index >= 0 ? "[" + std::to_string(index) + "]" : ""); };
  pair = PairDistance();
  pair.link_a = model.linkIndex(m.link_a);
  pair.link_b = model.linkIndex(m.link_b);
  if (pair.link_a < 0 || pair.link_b < 0)
  {
    error = field() + (pair.link_a < 0 ? ".link_a" : ".link_b") + ": unknown link '" +
            (pair.link_a < 0 ? m.link_a : m.link_b) + "'";
    return false;
  }
  if (m.layer != SegmentPairDistance::FINE && m.layer != SegmentPairDistance::COARSE)
  {
    error = field() + ".layer: must be COARSE (0) or FINE (1), got " + std::to_string(m.layer);
    return false;
  }
  pair.primitive_a = m.primitive_a;
  pair.primitive_b = m.primitive_b;
  pair.point_a = toEigen(m.point_a);
  pair.point_b = toEigen(m.point_b);
  pair.point_a_local = toEigen(m.point_a_local);
  pair.point_b_local = toEigen(m.point_b_local);
  pair.normal = toEigen(m.normal);
  pair.distance = m.distance;
  pair.layer = m.layer == SegmentPairDistance::FINE ? Layer::Fine : Layer::Coarse;
  return true;
}
}  // namespace

bool fromSelfDistanceMsg(const KinematicModel& model, const SelfDistance& msg, std::size_t max_pairs,
                         SelfDistanceResult& result, std::string& error)
{
  if (msg.pairs.size() > max_pairs)
  {
    error = "pairs: " + std::to_string(msg.pairs.size()) + " entries, the model has " + std::to_string(max_pairs) +
            " pairs";
    return false;
  }
  if (msg.zone > SelfDistance::RED)
  {
    error = "zone: must be FREE, WARNING, YELLOW or RED (0-3), got " + std::to_string(msg.zone);
    return false;
  }
  result.pairs.clear();
  for (std::size_t k = 0; k < msg.pairs.size(); ++k)
  {
    result.pairs.emplace_back();
    if (!fromSegmentPairDistanceMsg(model, msg.pairs[k], "pairs", static_cast<long>(k), result.pairs.back(), error))
      return false;
  }
  if (msg.minimum.link_a.empty() && msg.minimum.link_b.empty())
  {
    // No checked pair at all (min_distance +inf, as toSelfDistanceMsg writes): only for a model
    // without pairs; else the self distance always names its nearest pair.
    if (max_pairs > 0)
    {
      error = "minimum: no pair named, but the model has " + std::to_string(max_pairs) + " pairs";
      return false;
    }
    result.minimum = PairDistance();
  }
  else if (!fromSegmentPairDistanceMsg(model, msg.minimum, "minimum", -1, result.minimum, error))
  {
    return false;
  }
  // min_distance is what the zone was judged on: it must be the minimum's own distance (a NaN in
  // either is the core's to refuse, so only two numbers that differ are refused here).
  if (msg.min_distance != result.minimum.distance && !(std::isnan(msg.min_distance) || std::isnan(result.minimum.distance)))
  {
    error = "min_distance: " + std::to_string(msg.min_distance) + " is not minimum.distance " +
            std::to_string(result.minimum.distance);
    return false;
  }
  if (std::isnan(msg.min_distance))
    result.minimum.distance = msg.min_distance;
  result.zone = static_cast<Zone>(msg.zone);
  return true;
}

}  // namespace self_collision_avoidance
