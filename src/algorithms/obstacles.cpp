// External obstacles: configuration, checks and the point cloud's octree (obstacles.h).
#include <self_collision_avoidance/obstacles.h>

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/segment_distance.h>

#include "obstacle_cloud_impl.h"

#include <octomap/OcTree.h>

#include <cmath>
#include <string>

namespace self_collision_avoidance
{
const char* obstacleShapeName(ObstacleShape shape)
{
  switch (shape)
  {
    case ObstacleShape::Sphere:
      return "sphere";
    case ObstacleShape::Box:
      return "box";
    case ObstacleShape::Cylinder:
      return "cylinder";
    case ObstacleShape::Cone:
      return "cone";
  }
  return "unknown";
}

std::string checkObstacleSize(const PrimitiveObstacle& obstacle)
{
  const int count = obstacle.shape == ObstacleShape::Sphere ? 1 : obstacle.shape == ObstacleShape::Box ? 3 : 2;
  for (int i = 0; i < count; ++i)
  {
    const double value = obstacle.size[i];
    if (!(std::isfinite(value) && value > 0.0 && value <= kMaxObstacleSize))
      return "shape.dimensions[" + std::to_string(i) + "]: " + formatNumber(value) + " m is not in (0, " +
             formatNumber(kMaxObstacleSize) + "] for a " + obstacleShapeName(obstacle.shape);
  }
  return std::string();
}

std::string checkObstaclePose(const Eigen::Isometry3d& pose)
{
  if (!pose.matrix().allFinite())
    return "pose: not finite";
  if (!(pose.linear().transpose() * pose.linear()).isApprox(Eigen::Matrix3d::Identity(), 1e-6))
    return "pose.orientation: not a unit quaternion";
  if (pose.translation().norm() > 1e3)
    return "pose.position: more than 1000 m from the root frame";
  return std::string();
}

void validateObstacleConfig(const ObstacleConfig& config, const std::string& path)
{
  validateZones(config.zones, joinPath(path, "zones"));
  const auto require = [&](bool ok, const char* key, double value, const char* what) {
    if (!ok)
      throw ConfigError(joinPath(path, key) + ": " + what + ", got " + formatNumber(value));
  };
  require(std::isfinite(config.timeout) && config.timeout >= 0.0, "timeout", config.timeout, "need >= 0 s");
  require(std::isfinite(config.transform_tolerance) && config.transform_tolerance >= 0.0, "transform_tolerance",
          config.transform_tolerance, "need >= 0 s");
  require(config.max_count >= 1 && config.max_count <= 10000, "max_count", config.max_count, "need 1 .. 10000");
  require(std::isfinite(config.cloud_resolution) && config.cloud_resolution >= 0.001 && config.cloud_resolution <= 1.0,
          "cloud.resolution", config.cloud_resolution, "need 0.001 .. 1 m");
  require(std::isfinite(config.cloud_timeout) && config.cloud_timeout >= 0.0, "cloud.timeout", config.cloud_timeout,
          "need >= 0 s");
  require(std::isfinite(config.cloud_self_filter_padding) && config.cloud_self_filter_padding >= 0.0,
          "cloud.self_filter_padding", config.cloud_self_filter_padding, "need >= 0 m");
  require(std::isfinite(config.cloud_max_range) && config.cloud_max_range > 0.0, "cloud.max_range",
          config.cloud_max_range, "need > 0 m");
}

ObstacleConfig parseObstacleConfig(const YAML::Node& root, const Zones& robot_zones)
{
  ObstacleConfig config;
  config.zones = robot_zones;
  const YAML::Node node = root["obstacles"];
  const std::string path = "obstacles";
  if (node && !node.IsNull())
  {
    if (!node.IsMap())
      throw ConfigError(path + ": must be a map");
    requireKnownKeys(node, path, {"zones", "timeout", "transform_tolerance", "max_count", "cloud"});
    if (node["zones"])
      config.zones = parseZones(node["zones"], joinPath(path, "zones"));
    config.timeout = optionalDouble(node, "timeout", path, config.timeout);
    config.transform_tolerance = optionalDouble(node, "transform_tolerance", path, config.transform_tolerance);
    const double count = optionalDouble(node, "max_count", path, config.max_count);
    if (count != std::floor(count))
      throw ConfigError(joinPath(path, "max_count") + ": must be a whole number, got " + formatNumber(count));
    config.max_count = count >= 1.0 && count <= 10000.0 ? static_cast<int>(count) : 0;
    const YAML::Node cloud = node["cloud"];
    if (cloud)
    {
      const std::string cloud_path = joinPath(path, "cloud");
      if (!cloud.IsMap())
        throw ConfigError(cloud_path + ": must be a map");
      requireKnownKeys(cloud, cloud_path, {"resolution", "timeout", "self_filter_padding", "max_range"});
      config.cloud_resolution = optionalDouble(cloud, "resolution", cloud_path, config.cloud_resolution);
      config.cloud_timeout = optionalDouble(cloud, "timeout", cloud_path, config.cloud_timeout);
      config.cloud_self_filter_padding =
          optionalDouble(cloud, "self_filter_padding", cloud_path, config.cloud_self_filter_padding);
      config.cloud_max_range = optionalDouble(cloud, "max_range", cloud_path, config.cloud_max_range);
    }
  }
  validateObstacleConfig(config, path);
  return config;
}

bool onRobot(const Eigen::Vector3d& point, const KinematicState& state, const CapsuleModel& capsules, double padding)
{
  // A point is a zero-length swept line: its distance to a primitive's core segment.
  const auto within = [&](const Eigen::Isometry3d& pose, const Primitive& p) {
    return closestPointsSegmentSegment(pose * p.a, pose * p.b, point, point).distance <= p.radius + padding;
  };
  for (const Segment& segment : capsules.segments)
  {
    const Eigen::Isometry3d& pose = state.link_poses[static_cast<std::size_t>(segment.link_index)];
    // The coarse primitive encloses the fine ones: outside it, outside them. The fine model
    // decides, so that the coarse primitive's slack (a torso's) does not hide obstacles.
    if (!within(pose, segment.coarse))
      continue;
    for (const Primitive& p : segment.fine)
      if (within(pose, p))
        return true;
  }
  return false;
}

ObstacleCloud::ObstacleCloud(const std::vector<Eigen::Vector3d>& points, const KinematicState& state,
                             const CapsuleModel& capsules, const ObstacleConfig& config)
  : impl_(std::make_unique<Impl>()), input_points_(static_cast<int>(points.size())), resolution_(config.cloud_resolution)
{
  auto tree = std::make_shared<octomap::OcTree>(config.cloud_resolution);
  for (const Eigen::Vector3d& point : points)
  {
    if (!point.allFinite() || point.norm() > config.cloud_max_range)
    {
      ++dropped_points_;
      continue;
    }
    if (onRobot(point, state, capsules, config.cloud_self_filter_padding))
    {
      ++self_points_;
      continue;
    }
    tree->updateNode(octomap::point3d(static_cast<float>(point.x()), static_cast<float>(point.y()),
                                      static_cast<float>(point.z())),
                     true, /*lazy_eval=*/true);  // lazy: no pruning, so every leaf is one voxel
  }
  tree->updateInnerOccupancy();
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it)
    if (tree->isNodeOccupied(*it))
      voxels_.emplace_back(it.getX(), it.getY(), it.getZ());
  impl_->empty = voxels_.empty();
  impl_->octomap = tree;
}

ObstacleCloud::~ObstacleCloud() = default;

}  // namespace self_collision_avoidance
