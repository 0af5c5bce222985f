/// @file
/// Self distance (paper Section II): closest points and distances between all checked segment
/// pairs, coarse model first, fine model for the pairs inside the warning zone.
#pragma once

#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/zones.h>

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace self_collision_avoidance
{
enum class Layer : std::uint8_t
{
  Coarse = 0,
  Fine = 1
};

/// The closest points between two segments.
struct PairDistance
{
  int pair = -1;       ///< index into CapsuleModel::pairs
  int segment_a = -1;  ///< index into CapsuleModel::segments
  int segment_b = -1;
  int link_a = -1;  ///< link indices of the KinematicModel
  int link_b = -1;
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

  /// The paper's closest point vector p (from A to B), |p| = max(distance, 0).
  Eigen::Vector3d p() const { return normal * (distance > 0.0 ? distance : 0.0); }
};

/// The self distance of one posture (paper Section II): the pairs inside the warning zone and the smallest.
struct SelfDistanceResult
{
  /// Every pair whose coarse distance is inside the warning zone, with its fine distance.
  std::vector<PairDistance> pairs;
  /// The nearest pair over all checked pairs (inside the warning zone or not); distance is inf
  /// when the model has no pairs.
  PairDistance minimum;
  Zone zone = Zone::Free;  ///< zone of minimum.distance
  int coarse_evaluations = 0;  ///< narrow-phase calls on the coarse model this cycle
  int fine_evaluations = 0;    ///< narrow-phase calls on the fine models this cycle
};

/// Not named SelfDistance: the message msg/SelfDistance.msg generates the type
/// self_collision_avoidance::SelfDistance, and a class of that name in this namespace would make
/// every translation unit that needs both (the self-distance and collision-avoidance nodelets)
/// ill-formed ("conflicting declaration").
class SelfDistanceCalculator
{
public:
  SelfDistanceCalculator(const KinematicModel& model, const CapsuleModel& capsules, const Zones& zones);
  ~SelfDistanceCalculator();
  SelfDistanceCalculator(SelfDistanceCalculator&&) noexcept;
  SelfDistanceCalculator& operator=(SelfDistanceCalculator&&) noexcept;

  /// A result with the storage for every pair reserved, so compute() does not allocate.
  SelfDistanceResult makeResult() const;
  /// One cycle on a state from KinematicModel::forwardKinematics. No heap allocation. Uses
  /// internal scratch: do not call concurrently on one instance.
  void compute(const KinematicState& state, SelfDistanceResult& result) const;
  void setZones(const Zones& zones);
  const Zones& zones() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace self_collision_avoidance
