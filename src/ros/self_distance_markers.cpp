#include <self_collision_avoidance/ros/self_distance_markers.h>

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/topic_names.h>

#include <Eigen/Geometry>
#include <tf2_eigen/tf2_eigen.h>

#include <cstdio>
#include <utility>

namespace self_collision_avoidance
{
SelfDistanceDisplay parseSelfDistanceDisplay(const YAML::Node& root, double marker_rate_override)
{
  const std::string path = std::string(names::kConfigParam) + ".self_distance";
  const YAML::Node section = requireNode(root, "self_distance", names::kConfigParam);
  SelfDistanceDisplay params;
  params.marker_rate = marker_rate_override > 0.0 ? marker_rate_override : requirePositive(section, "marker_rate", path);
  const double alpha = requirePositive(section, "marker_alpha", path);
  if (alpha > 1.0)
    throw ConfigError(joinPath(path, "marker_alpha") + ": must be in (0, 1], got " + std::to_string(alpha));
  params.style.alpha = static_cast<float>(alpha);
  params.style.arrow_diameter = requirePositive(section, "arrow_diameter", path);
  params.style.text_height = requirePositive(section, "text_height", path);
  return params;
}

namespace
{
constexpr double kMillimetresPerMetre = 1000.0;
// Arrow head: diameter and length in shaft diameters (rviz's ARROW with two points).
constexpr double kArrowHeadDiameter = 2.5;
constexpr double kArrowHeadLength = 4.0;

visualization_msgs::Marker baseMarker(const std::string& ns, int id, const std::string& frame, int type)
{
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  return m;
}

// DELETE markers for the ids [from, to) of `ns` that an earlier call published and this one did
// not; returns `from`, the count to remember for the next call.
int deleteStale(const std::string& ns, int type, int from, int to, const std::string& frame,
                visualization_msgs::MarkerArray& markers)
{
  for (int id = from; id < to; ++id)
  {
    visualization_msgs::Marker gone = baseMarker(ns, id, frame, type);
    gone.action = visualization_msgs::Marker::DELETE;
    markers.markers.push_back(gone);
  }
  return from;
}
}  // namespace

SelfDistanceMarkers::SelfDistanceMarkers(std::shared_ptr<const KinematicModel> model, const CapsuleModel& capsules,
                                         const SelfDistanceMarkerStyle& style)
  : model_(std::move(model)), capsules_(capsules), style_(style)
{
}

void SelfDistanceMarkers::addPrimitive(const std::string& ns, int& id, const std::string& frame,
                                       const Primitive& primitive, Zone zone,
                                       visualization_msgs::MarkerArray& markers) const
{
  // In the link frame and frame_locked: rviz moves them with tf (robot_state_publisher).
  const std_msgs::ColorRGBA color = zoneColor(zone, style_.alpha);
  const double diameter = 2.0 * primitive.radius;
  auto sphere = [&](const Eigen::Vector3d& centre) {
    visualization_msgs::Marker m = baseMarker(ns, id++, frame, visualization_msgs::Marker::SPHERE);
    m.frame_locked = true;
    m.pose.position = toPointMsg(centre);
    m.scale.x = m.scale.y = m.scale.z = diameter;
    m.color = color;
    markers.markers.push_back(m);
  };
  const Eigen::Vector3d axis = primitive.b - primitive.a;
  const double length = axis.norm();
  if (primitive.is_sphere || length == 0.0)
  {
    sphere(primitive.a);
    return;
  }
  visualization_msgs::Marker cylinder = baseMarker(ns, id++, frame, visualization_msgs::Marker::CYLINDER);
  cylinder.frame_locked = true;
  cylinder.pose.position = toPointMsg(0.5 * (primitive.a + primitive.b));
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis);
  cylinder.pose.orientation.x = q.x();
  cylinder.pose.orientation.y = q.y();
  cylinder.pose.orientation.z = q.z();
  cylinder.pose.orientation.w = q.w();
  cylinder.scale.x = cylinder.scale.y = diameter;
  cylinder.scale.z = length;
  cylinder.color = color;
  markers.markers.push_back(cylinder);
  sphere(primitive.a);
  sphere(primitive.b);
}

void SelfDistanceMarkers::build(const SelfDistanceResult& result, const Zones& zones, const ros::Time& stamp,
                                visualization_msgs::MarkerArray& markers)
{
  build(result, zones, zones, {}, nullptr, stamp, markers);
}

void SelfDistanceMarkers::build(const SelfDistanceResult& result, const Zones& zones, const Zones& obstacle_zones,
                                const std::vector<PrimitiveObstacle>& obstacles, const ObstacleCloud* cloud,
                                const ros::Time& stamp, visualization_msgs::MarkerArray& markers)
{
  markers.markers.clear();
  segmentZones(capsules_, result, zones, obstacle_zones, segment_zones_);

  int coarse_id = 0;
  int fine_id = 0;
  for (std::size_t s = 0; s < capsules_.segments.size(); ++s)
  {
    const Segment& segment = capsules_.segments[s];
    addPrimitive(kCoarseNamespace, coarse_id, segment.link, segment.coarse, segment_zones_.segment[s], markers);
    for (std::size_t i = 0; i < segment.fine.size(); ++i)
      addPrimitive(kFineNamespace, fine_id, segment.link, segment.fine[i], segment_zones_.fine[s][i], markers);
  }

  // Closest-point vectors: arrow from the closest point on A to the one on B, label in mm.
  const std::string& root = model_->linkName(model_->rootLink());
  int distance_id = 0;
  for (const PairDistance& pair : result.pairs)
  {
    const std_msgs::ColorRGBA color =
        zoneColor((pair.isObstaclePair() ? obstacle_zones : zones).classify(pair.distance), 1.0f);
    visualization_msgs::Marker arrow = baseMarker(kDistancesNamespace, distance_id++, root, visualization_msgs::Marker::ARROW);
    arrow.header.stamp = stamp;
    arrow.points.push_back(toPointMsg(pair.point_a));
    arrow.points.push_back(toPointMsg(pair.point_b));
    arrow.scale.x = style_.arrow_diameter;
    arrow.scale.y = kArrowHeadDiameter * style_.arrow_diameter;
    arrow.scale.z = kArrowHeadLength * style_.arrow_diameter;
    arrow.color = color;
    markers.markers.push_back(arrow);

    visualization_msgs::Marker text =
        baseMarker(kDistancesNamespace, distance_id++, root, visualization_msgs::Marker::TEXT_VIEW_FACING);
    text.header.stamp = stamp;
    text.pose.position = toPointMsg(0.5 * (pair.point_a + pair.point_b));
    text.scale.z = style_.text_height;
    text.color = color;
    char label[32];
    std::snprintf(label, sizeof(label), "%.1f mm", pair.distance * kMillimetresPerMetre);
    text.text = label;
    markers.markers.push_back(text);
  }
  previous_distance_markers_ = deleteStale(kDistancesNamespace, visualization_msgs::Marker::ARROW, distance_id,
                                           previous_distance_markers_, root, markers);

  // Obstacles (root frame) by the zone of their nearest pair.
  int obstacle_id = 0;
  for (std::size_t i = 0; i < obstacles.size(); ++i)
  {
    const PrimitiveObstacle& obstacle = obstacles[i];
    const Zone zone = i < segment_zones_.obstacle.size() ? segment_zones_.obstacle[i] : Zone::Free;
    int type = visualization_msgs::Marker::SPHERE;
    Eigen::Vector3d scale = Eigen::Vector3d::Constant(2.0 * obstacle.size.x());
    if (obstacle.shape == ObstacleShape::Box)
    {
      type = visualization_msgs::Marker::CUBE;
      scale = obstacle.size;
    }
    else if (obstacle.shape == ObstacleShape::Cylinder || obstacle.shape == ObstacleShape::Cone)
    {
      type = visualization_msgs::Marker::CYLINDER;  // rviz has no cone: its enclosing cylinder
      scale = Eigen::Vector3d(2.0 * obstacle.size.x(), 2.0 * obstacle.size.x(), obstacle.size.y());
    }
    visualization_msgs::Marker m = baseMarker(kObstaclesNamespace, obstacle_id++, root, type);
    m.header.stamp = stamp;
    m.pose = tf2::toMsg(obstacle.pose);
    m.scale.x = scale.x();
    m.scale.y = scale.y();
    m.scale.z = scale.z();
    m.color = zoneColor(zone, style_.alpha);
    m.text = obstacle.id;
    markers.markers.push_back(m);
  }
  previous_obstacle_markers_ = deleteStale(kObstaclesNamespace, visualization_msgs::Marker::SPHERE, obstacle_id,
                                           previous_obstacle_markers_, root, markers);

  const bool has_cloud = cloud != nullptr && !cloud->voxels().empty();
  if (has_cloud)
  {
    visualization_msgs::Marker m = baseMarker(kCloudNamespace, 0, root, visualization_msgs::Marker::CUBE_LIST);
    m.header.stamp = stamp;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = cloud->resolution();
    m.color = zoneColor(segment_zones_.cloud, style_.alpha);
    m.points.reserve(cloud->voxels().size());
    for (const Eigen::Vector3d& voxel : cloud->voxels())
      m.points.push_back(toPointMsg(voxel));
    markers.markers.push_back(m);
  }
  else if (previous_cloud_)
  {
    visualization_msgs::Marker gone = baseMarker(kCloudNamespace, 0, root, visualization_msgs::Marker::CUBE_LIST);
    gone.action = visualization_msgs::Marker::DELETE;
    markers.markers.push_back(gone);
  }
  previous_cloud_ = has_cloud;
}

}  // namespace self_collision_avoidance
