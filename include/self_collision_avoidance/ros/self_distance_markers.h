/// @file
/// rviz markers of the self distance (visualization_msgs/MarkerArray on sca/markers): every
/// primitive as a capsule (a cylinder and two spheres) or a sphere in its link frame, coloured by
/// the zone of its nearest pair (namespaces "coarse" and "fine"), and for every pair inside the
/// warning zone the closest-point vector as an arrow with its distance in mm (namespace
/// "distances"); the external obstacles by their zone (namespace "obstacles", the point cloud's
/// occupied voxels as one cube list in "obstacle_cloud"). Message building only: the zones per segment come from the core
/// (segment_zones.h), the colours from zoneColor() (conversions.h).
#pragma once

#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/obstacles.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/segment_zones.h>
#include <self_collision_avoidance/self_distance.h>
#include <self_collision_avoidance/zones.h>

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

namespace self_collision_avoidance
{
/// How the self distance markers look: opacity, arrow diameter (m), label height (m).
struct SelfDistanceMarkerStyle
{
  float alpha;            ///< opacity of the primitives
  double arrow_diameter;  ///< m, shaft of the distance arrows
  double text_height;     ///< m, distance labels
};

/// The robot YAML's self_distance section: how the nodelet shows the distances.
struct SelfDistanceDisplay
{
  double marker_rate;  ///< Hz
  SelfDistanceMarkerStyle style;
};

/// Every entry validated (a ConfigError names it); `marker_rate_override` > 0 replaces
/// self_distance.marker_rate (the private ~marker_rate).
SelfDistanceDisplay parseSelfDistanceDisplay(const YAML::Node& root, double marker_rate_override);

/// Builds the rviz markers of the self distance: primitives by zone, closest-point arrows.
class SelfDistanceMarkers
{
public:
  static constexpr const char* kCoarseNamespace = "coarse";
  static constexpr const char* kFineNamespace = "fine";
  static constexpr const char* kDistancesNamespace = "distances";
  static constexpr const char* kObstaclesNamespace = "obstacles";
  static constexpr const char* kCloudNamespace = "obstacle_cloud";

  SelfDistanceMarkers(std::shared_ptr<const KinematicModel> model, const CapsuleModel& capsules,
                      const SelfDistanceMarkerStyle& style);

  /// Replaces `markers` with the markers of `result`; distance markers of an earlier call that
  /// have no pair now are deleted (by id, so the markers of other publishers on the same topic
  /// stay). `stamp` stamps the distance markers (root frame).
  void build(const SelfDistanceResult& result, const Zones& zones, const ros::Time& stamp,
             visualization_msgs::MarkerArray& markers);
  /// The same with the obstacles (root frame poses) and the cloud (nullptr: none), coloured by
  /// the zone of their nearest pair under `obstacle_zones`.
  void build(const SelfDistanceResult& result, const Zones& zones, const Zones& obstacle_zones,
             const std::vector<PrimitiveObstacle>& obstacles, const ObstacleCloud* cloud, const ros::Time& stamp,
             visualization_msgs::MarkerArray& markers);

private:
  void addPrimitive(const std::string& ns, int& id, const std::string& frame, const Primitive& primitive,
                    Zone zone, visualization_msgs::MarkerArray& markers) const;

  std::shared_ptr<const KinematicModel> model_;
  CapsuleModel capsules_;
  SelfDistanceMarkerStyle style_;
  SegmentZones segment_zones_;
  int previous_distance_markers_ = 0;
  int previous_obstacle_markers_ = 0;
  bool previous_cloud_ = false;
};

}  // namespace self_collision_avoidance
