#include <self_collision_avoidance/segment_zones.h>

#include <algorithm>

namespace self_collision_avoidance
{
namespace
{
// Zones are ordered by severity (Free < Warning < Yellow < Red), so "the zone of the nearest
// pair" is the most severe zone among the pairs.
void raise(Zone& zone, Zone other) { zone = std::max(zone, other); }
}  // namespace

void segmentZones(const CapsuleModel& capsules, const SelfDistanceResult& result, const Zones& zones,
                  SegmentZones& out)
{
  segmentZones(capsules, result, zones, zones, out);
}

void segmentZones(const CapsuleModel& capsules, const SelfDistanceResult& result, const Zones& zones,
                  const Zones& obstacle_zones, SegmentZones& out)
{
  const std::size_t segment_count = capsules.segments.size();
  out.segment.assign(segment_count, Zone::Free);
  out.fine.resize(segment_count);
  for (std::size_t s = 0; s < segment_count; ++s)
    out.fine[s].assign(capsules.segments[s].fine.size(), Zone::Free);

  const int obstacle_count = static_cast<int>(result.obstacle_names.size());
  out.obstacle.assign(result.obstacle_names.size(), Zone::Free);
  out.cloud = Zone::Free;
  for (const PairDistance& pair : result.pairs)
  {
    const Zone zone = (pair.isObstaclePair() ? obstacle_zones : zones).classify(pair.distance);
    raise(out.segment[pair.segment_a], zone);
    if (pair.segment_b >= 0)
      raise(out.segment[pair.segment_b], zone);
    if (pair.obstacle == kCloudObstacle)
      raise(out.cloud, zone);
    else if (pair.obstacle >= 0 && pair.obstacle < obstacle_count)
      raise(out.obstacle[pair.obstacle], zone);
    if (pair.layer == Layer::Fine)
    {
      if (pair.primitive_a >= 0)
        raise(out.fine[pair.segment_a][pair.primitive_a], zone);
      if (pair.primitive_b >= 0 && pair.segment_b >= 0)
        raise(out.fine[pair.segment_b][pair.primitive_b], zone);
    }
  }
}

}  // namespace self_collision_avoidance
