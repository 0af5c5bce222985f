/// @file
/// The zone of each segment and each fine primitive for display (the self-distance markers):
/// the zone of the nearest reported pair that involves it; and of each obstacle.
///
/// ROS-free.
#pragma once

#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/self_distance.h>
#include <self_collision_avoidance/zones.h>

#include <vector>

namespace self_collision_avoidance
{
/// The zone of every segment: that of its nearest pair.
struct SegmentZones
{
  /// Per segment (index into CapsuleModel::segments): the zone of the nearest pair inside the
  /// warning zone that involves the segment; Free when it is in none (all its pairs are farther).
  std::vector<Zone> segment;
  /// Per segment and fine primitive: the zone of the nearest such pair whose closest fine
  /// primitive on this segment is this one; Free when it is the closest of none.
  std::vector<std::vector<Zone>> fine;
  /// Per obstacle (SelfDistanceResult::obstacle_names): the zone of its nearest pair (obstacle zones).
  std::vector<Zone> obstacle;
  Zone cloud = Zone::Free;  ///< the same for the point cloud
};

/// Sizes `out` to the model (allocates only when the sizes change).
void segmentZones(const CapsuleModel& capsules, const SelfDistanceResult& result, const Zones& zones,
                  SegmentZones& out);
/// The same with the robot-obstacle pairs judged by `obstacle_zones`.
void segmentZones(const CapsuleModel& capsules, const SelfDistanceResult& result, const Zones& zones,
                  const Zones& obstacle_zones, SegmentZones& out);

}  // namespace self_collision_avoidance
