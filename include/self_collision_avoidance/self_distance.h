/// @file
/// Self distance (paper Section II): closest points and distances between all checked segment
/// pairs, coarse model first, fine model for the pairs inside the warning zone; and the same
/// between every segment and the external obstacles (obstacles.h), under the obstacle zones.
#pragma once

#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/obstacles.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/zones.h>

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
enum class Layer : std::uint8_t
{
  Coarse = 0,
  Fine = 1
};

/// The closest points between two segments, or between a segment (A) and an obstacle (B).
struct PairDistance
{
  int pair = -1;       ///< index into CapsuleModel::pairs; -1 for a robot-obstacle pair
  int segment_a = -1;  ///< index into CapsuleModel::segments
  int segment_b = -1;  ///< -1 for a robot-obstacle pair
  int link_a = -1;  ///< link indices of the KinematicModel
  int link_b = -1;  ///< -1 for a robot-obstacle pair: B does not move (its Jacobian is zero)
  /// -1: a self pair; else a robot-obstacle pair: the index of the obstacle (SelfDistanceResult::
  /// obstacle_names), or kCloudObstacle.
  int obstacle = -1;
  int primitive_a = -1;  ///< -1 the coarse primitive, else the index into Segment::fine
  int primitive_b = -1;
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  ///< closest point on A, root frame
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  ///< closest point on B, root frame
  Eigen::Vector3d point_a_local = Eigen::Vector3d::Zero();  ///< the same in link A's frame
  Eigen::Vector3d point_b_local = Eigen::Vector3d::Zero();  ///< the same in link B's frame
  /// Unit vector from A towards B: (point_b - point_a) / distance when distance > 0; when the
  /// primitives touch or intersect, a direction from the segment axes (never zero).
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double distance = std::numeric_limits<double>::infinity();  ///< m; <= 0: contact/penetration
  Layer layer = Layer::Coarse;

  bool isObstaclePair() const { return obstacle != -1; }
  /// The paper's closest point vector p (from A to B), |p| = max(distance, 0).
  Eigen::Vector3d p() const { return normal * (distance > 0.0 ? distance : 0.0); }
};

/// The self distance of one posture (paper Section II): the pairs inside the warning zone and the smallest.
struct SelfDistanceResult
{
  /// Every pair whose coarse distance is inside the warning zone, with its fine distance; then
  /// every robot-obstacle pair inside the obstacle warning zone.
  std::vector<PairDistance> pairs;
  /// The nearest pair over all checked pairs (inside the warning zone or not); distance is inf
  /// when the model has no pairs.
  PairDistance minimum;
  /// The nearest robot-obstacle pair; distance inf when there is no obstacle.
  PairDistance obstacle_minimum;
  /// The names of the obstacles (PairDistance::obstacle indexes it).
  std::vector<std::string> obstacle_names;
  /// The worse of the zone of minimum.distance (self zones) and that of obstacle_minimum.distance
  /// (obstacle zones).
  Zone zone = Zone::Free;
  bool zone_from_obstacle = false;  ///< obstacle_minimum sets `zone` (zonePair), else minimum
  int coarse_evaluations = 0;  ///< narrow-phase calls on the coarse model this cycle
  int fine_evaluations = 0;    ///< narrow-phase calls on the fine models this cycle
  int obstacle_evaluations = 0;  ///< narrow-phase calls against obstacles this cycle
};

/// The pair that sets result.zone: the one of minimum and obstacle_minimum in the worse zone
/// (under `zones` and `obstacle_zones`), the nearer one when both are in the same zone.
const PairDistance& zonePair(const SelfDistanceResult& result, const Zones& zones, const Zones& obstacle_zones);
/// The name of a pair's B: the link's, the obstacle's id, or kCloudObstacleName.
const std::string& pairNameB(const KinematicModel& model, const SelfDistanceResult& result, const PairDistance& pair);

/// Not named SelfDistance: the message msg/SelfDistance.msg generates the type
/// self_collision_avoidance::SelfDistance, and a class of that name in this namespace would make
/// every translation unit that needs both (the self-distance and collision-avoidance nodelets)
/// ill-formed ("conflicting declaration").
class SelfDistanceCalculator
{
public:
  /// PrimitiveObstacle zones equal to `zones`, the other obstacle entries their defaults.
  SelfDistanceCalculator(const KinematicModel& model, const CapsuleModel& capsules, const Zones& zones);
  SelfDistanceCalculator(const KinematicModel& model, const CapsuleModel& capsules, const Zones& zones,
                         const ObstacleConfig& obstacles);
  ~SelfDistanceCalculator();
  SelfDistanceCalculator(SelfDistanceCalculator&&) noexcept;
  SelfDistanceCalculator& operator=(SelfDistanceCalculator&&) noexcept;

  /// A result with the storage for every pair reserved, so compute() does not allocate.
  SelfDistanceResult makeResult() const;
  /// One cycle on a state from KinematicModel::forwardKinematics. No heap allocation for self
  /// pairs and sphere obstacles (FCL's GJK, for boxes, cylinders, cones and the cloud's voxels,
  /// may allocate). Uses internal scratch: do not call concurrently on one instance.
  void compute(const KinematicState& state, SelfDistanceResult& result) const;
  void setZones(const Zones& zones);
  const Zones& zones() const;
  const Zones& obstacleZones() const;

  /// Replaces the primitive obstacles (allocates: call between cycles). Throws
  /// std::invalid_argument for more than ObstacleConfig::max_count or a size that
  /// checkObstacleSize refuses. Their poses are those given; setObstaclePose moves them.
  void setObstacles(const std::vector<PrimitiveObstacle>& obstacles);
  /// The pose of obstacle `index` in the root frame for the next compute() (no allocation).
  void setObstaclePose(std::size_t index, const Eigen::Isometry3d& pose);
  std::size_t obstacleCount() const;
  const PrimitiveObstacle& obstacle(std::size_t index) const;
  /// The point cloud obstacle (nullptr: none).
  void setObstacleCloud(std::shared_ptr<const ObstacleCloud> cloud);
  const std::shared_ptr<const ObstacleCloud>& obstacleCloud() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace self_collision_avoidance
