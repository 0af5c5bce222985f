#include <self_collision_avoidance/ros/self_distance_conversions.h>

#include <self_collision_avoidance/ros/conversions.h>

#include <cmath>
#include <string>

namespace self_collision_avoidance
{
static_assert(static_cast<int>(Zone::Free) == SelfDistance::FREE && static_cast<int>(Zone::Warning) == SelfDistance::WARNING &&
                  static_cast<int>(Zone::Yellow) == SelfDistance::YELLOW && static_cast<int>(Zone::Red) == SelfDistance::RED,
              "zones.h and msg/SelfDistance.msg disagree on the zone values");

void toSegmentPairDistanceMsg(const KinematicModel& model, const SelfDistanceResult& result, const PairDistance& pair,
                              SegmentPairDistance& msg)
{
  msg.link_a = pair.link_a >= 0 ? model.linkName(pair.link_a) : std::string();
  msg.link_b = pairNameB(model, result, pair);
  msg.obstacle = pair.isObstaclePair();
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
  msg.zone = static_cast<std::uint8_t>(result.zone);  // zones.h: same values as the constants
  toSegmentPairDistanceMsg(model, result, result.minimum, msg.minimum);
  toSegmentPairDistanceMsg(model, result, result.obstacle_minimum, msg.obstacle_minimum);
  const PairDistance& zone_pair = result.zone_from_obstacle ? result.obstacle_minimum : result.minimum;
  const SegmentPairDistance& zone_msg = result.zone_from_obstacle ? msg.obstacle_minimum : msg.minimum;
  msg.min_obstacle = result.zone_from_obstacle;
  msg.min_distance = zone_pair.distance;
  msg.min_link_a = zone_msg.link_a;
  msg.min_link_b = zone_msg.link_b;
  msg.min_vector = toVector3Msg(zone_pair.p());
  msg.pairs.resize(result.pairs.size());
  for (std::size_t i = 0; i < result.pairs.size(); ++i)
    toSegmentPairDistanceMsg(model, result, result.pairs[i], msg.pairs[i]);
  msg.coarse_evaluations = static_cast<std::uint32_t>(result.coarse_evaluations);
  msg.fine_evaluations = static_cast<std::uint32_t>(result.fine_evaluations);
}

namespace
{
// `index` >= 0: the entry of `field` (built only for an error: nothing allocates on the way).
// The index of obstacle `id` in result.obstacle_names (appended if new); kCloudObstacle for the
// cloud's name.
int obstacleIndex(const std::string& id, SelfDistanceResult& result)
{
  if (id == kCloudObstacleName)
    return kCloudObstacle;
  for (std::size_t i = 0; i < result.obstacle_names.size(); ++i)
    if (result.obstacle_names[i] == id)
      return static_cast<int>(i);
  result.obstacle_names.push_back(id);
  return static_cast<int>(result.obstacle_names.size()) - 1;
}

bool fromSegmentPairDistanceMsg(const KinematicModel& model, const SegmentPairDistance& m, const char* name,
                                long index, PairDistance& pair, SelfDistanceResult& result, std::string& error)
{
  const auto field = [&] { return std::string(name) + (index >= 0 ? "[" + std::to_string(index) + "]" : ""); };
  pair = PairDistance();
  pair.link_a = model.linkIndex(m.link_a);
  if (m.obstacle)
  {
    if (m.link_b.empty())
    {
      error = field() + ".link_b: empty, the id of the obstacle of a robot-obstacle pair";
      return false;
    }
    pair.link_b = -1;
    pair.obstacle = obstacleIndex(m.link_b, result);
  }
  else
  {
    pair.link_b = model.linkIndex(m.link_b);
  }
  if (pair.link_a < 0 || (pair.link_b < 0 && !m.obstacle))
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
                         std::size_t max_obstacle_pairs, SelfDistanceResult& result, std::string& error)
{
  std::size_t obstacle_pairs = 0;
  for (const SegmentPairDistance& pair : msg.pairs)
    obstacle_pairs += pair.obstacle ? 1 : 0;
  if (msg.pairs.size() - obstacle_pairs > max_pairs)
  {
    error = "pairs: " + std::to_string(msg.pairs.size() - obstacle_pairs) + " self pairs, the model has " +
            std::to_string(max_pairs) + " pairs";
    return false;
  }
  if (obstacle_pairs > max_obstacle_pairs)
  {
    error = "pairs: " + std::to_string(obstacle_pairs) + " robot-obstacle pairs, more than segments x (max_count + 1) = " +
            std::to_string(max_obstacle_pairs);
    return false;
  }
  if (msg.zone > SelfDistance::RED)
  {
    error = "zone: must be FREE, WARNING, YELLOW or RED (0-3), got " + std::to_string(msg.zone);
    return false;
  }
  result.pairs.clear();
  result.obstacle_names.clear();
  for (std::size_t k = 0; k < msg.pairs.size(); ++k)
  {
    result.pairs.emplace_back();
    if (!fromSegmentPairDistanceMsg(model, msg.pairs[k], "pairs", static_cast<long>(k), result.pairs.back(), result,
                                    error))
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
  else if (!fromSegmentPairDistanceMsg(model, msg.minimum, "minimum", -1, result.minimum, result, error))
  {
    return false;
  }
  if (msg.minimum.obstacle)
  {
    error = "minimum.obstacle: the nearest self pair cannot be a robot-obstacle pair";
    return false;
  }
  if (msg.obstacle_minimum.link_a.empty() && msg.obstacle_minimum.link_b.empty())
  {
    result.obstacle_minimum = PairDistance();  // no obstacle
  }
  else
  {
    if (!msg.obstacle_minimum.obstacle)
    {
      error = "obstacle_minimum.obstacle: false, but obstacle_minimum names a pair";
      return false;
    }
    if (!fromSegmentPairDistanceMsg(model, msg.obstacle_minimum, "obstacle_minimum", -1, result.obstacle_minimum, result,
                                    error))
      return false;
  }
  // min_distance is what the zone was judged on: it must be the own distance of minimum or of
  // obstacle_minimum (a NaN in either is the core's to refuse, so only numbers that differ are
  // refused here).
  const bool has_obstacle = result.obstacle_minimum.isObstaclePair();
  if (msg.min_obstacle && !has_obstacle)
  {
    error = "min_obstacle: true, but obstacle_minimum names no pair";
    return false;
  }
  result.zone_from_obstacle = msg.min_obstacle;
  PairDistance& zone_pair = result.zone_from_obstacle ? result.obstacle_minimum : result.minimum;
  if (msg.min_distance != zone_pair.distance && !(std::isnan(msg.min_distance) || std::isnan(zone_pair.distance)))
  {
    error = "min_distance: " + std::to_string(msg.min_distance) + " is not " +
            (result.zone_from_obstacle ? "obstacle_minimum" : "minimum") + ".distance " +
            std::to_string(zone_pair.distance);
    return false;
  }
  if (std::isnan(msg.min_distance))
    zone_pair.distance = msg.min_distance;
  result.zone = static_cast<Zone>(msg.zone);
  return true;
}

}  // namespace self_collision_avoidance
