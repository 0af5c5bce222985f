/// @file
/// External obstacles (the paper's outlook, Section VI: "external objects as detected by the
/// vision system as obstacles"): primitive shapes and a point cloud, checked against the robot's
/// segments by the self distance and avoided by the same virtual forces (eqs. 5-9) as self pairs,
/// with the obstacle as segment B that does not move (its Jacobian is zero).
///
/// ROS-free.
#pragma once

#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/zones.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// PairDistance::obstacle (self_distance.h) of a pair with the point cloud, and its name there.
constexpr int kCloudObstacle = -2;
constexpr const char* kCloudObstacleName = "cloud";

/// The shapes of shape_msgs/SolidPrimitive that ROS 1 has (no capsule there). Every shape is
/// centred on its pose's origin; cylinder and cone along the local z axis (the cone's tip at
/// +height / 2), as SolidPrimitive and FCL both define them.
enum class ObstacleShape : std::uint8_t
{
  Sphere = 0,
  Box = 1,
  Cylinder = 2,
  Cone = 3
};

const char* obstacleShapeName(ObstacleShape shape);

/// One primitive obstacle, posed in the root frame.
struct PrimitiveObstacle
{
  std::string id;
  ObstacleShape shape = ObstacleShape::Sphere;
  /// Sphere: (radius, -, -); box: the side lengths (x, y, z); cylinder and cone: (radius, height, -). m.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// Empty when the obstacle's sizes are usable (finite, > 0; at most kMaxObstacleSize), else
/// what is wrong, naming the field ("shape.dimensions[1]: ...").
std::string checkObstacleSize(const PrimitiveObstacle& obstacle);
/// Empty when the pose is finite with a unit quaternion (checked by the adapter on the message),
/// else the field: the rotation part of `pose` must be orthonormal.
std::string checkObstaclePose(const Eigen::Isometry3d& pose);

/// Larger than any obstacle a humanoid meets (m): a bigger one is a unit error.
constexpr double kMaxObstacleSize = 100.0;

/// The `obstacles:` section of the robot YAML (optional; every entry has the default below).
struct ObstacleConfig
{
  /// Zones of the robot-obstacle pairs (`obstacles.zones`); default: the robot's `zones`.
  Zones zones{0.100, 0.050, 0.003};
  /// s. An obstacle set older than this at a joint state's stamp is stale: the avoidance holds
  /// until a new set (an empty one clears). 0: a set stays valid until it is replaced (a static
  /// scene published once).
  double timeout = 0.0;
  /// s. A transform that tf does not have at the joint state's stamp may be taken from the latest
  /// one when that is at most this much older; else the obstacle cannot be placed: the avoidance holds.
  double transform_tolerance = 0.1;
  /// At most this many primitive obstacles; the rest of a larger set is refused.
  int max_count = 128;
  /// Point cloud (`obstacles.cloud`).
  double cloud_resolution = 0.02;  ///< m, the octree's voxel edge
  double cloud_timeout = 0.5;      ///< s, as timeout, for obstacle_cloud (0: never stale)
  /// m. A point within a segment's fine primitive grown by this much is the robot itself (its
  /// own arm seen by its head camera) and is dropped; above the sensor's noise, and the nearest
  /// a cloud obstacle can come to the robot.
  double cloud_self_filter_padding = 0.02;
  double cloud_max_range = 5.0;  ///< m from the root frame's origin; farther points are dropped
};

/// Parses root["obstacles"] (absent: the defaults, the zones those of `robot_zones`). Throws
/// ConfigError naming the entry.
ObstacleConfig parseObstacleConfig(const YAML::Node& root, const Zones& robot_zones);
void validateObstacleConfig(const ObstacleConfig& config, const std::string& path);

/// A point cloud as obstacle: its points, self-filtered and voxelised, in an octree (octomap,
/// searched with its box query around each segment, within the obstacle warning zone: farther
/// voxels are free and make no pair), in the root frame (fixed in the world: the walking DOFs
/// are joints below it, so the cloud does not move with the robot).
class ObstacleCloud
{
public:
  /// Builds the octree from `points` (root frame) at the posture `state`: points that are not
  /// finite, farther than cloud_max_range, or on the robot (within a fine primitive grown by
  /// cloud_self_filter_padding) are dropped.
  ObstacleCloud(const std::vector<Eigen::Vector3d>& points, const KinematicState& state, const CapsuleModel& capsules,
                const ObstacleConfig& config);
  ~ObstacleCloud();

  int inputPoints() const { return input_points_; }
  int selfPoints() const { return self_points_; }    ///< dropped as the robot's own
  int droppedPoints() const { return dropped_points_; }  ///< not finite or out of range
  /// Centres of the occupied voxels (root frame), for display.
  const std::vector<Eigen::Vector3d>& voxels() const { return voxels_; }
  double resolution() const { return resolution_; }

  struct Impl;
  const Impl& impl() const { return *impl_; }

private:
  std::unique_ptr<Impl> impl_;
  int input_points_ = 0;
  int self_points_ = 0;
  int dropped_points_ = 0;
  double resolution_ = 0.0;
  std::vector<Eigen::Vector3d> voxels_;
};

/// True when `point` (root frame) lies within a fine primitive of `capsules` at `state`, grown
/// by `padding`.
bool onRobot(const Eigen::Vector3d& point, const KinematicState& state, const CapsuleModel& capsules, double padding);

}  // namespace self_collision_avoidance
