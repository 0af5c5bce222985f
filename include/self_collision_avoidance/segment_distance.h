/// @file
/// Closed-form distance between sphere-swept lines (paper Section II: every segment is an SSL or a
/// sphere, a sphere being an SSL of zero length). Used by the self distance where FCL 0.7 gives no
/// usable answer (sphere pairs in contact, where it returns only the sentinel -1; the direction
/// of contact when two core segments touch) and as the reference in the benchmarks.
///
/// ROS-free, no allocation.
#pragma once

#include <Eigen/Core>

namespace self_collision_avoidance
{
/// Closest points of the segments [a0, a1] and [b0, b1] (either may have zero length):
/// point_a = a0 + s (a1 - a0), point_b = b0 + t (b1 - b0), 0 <= s, t <= 1.
struct SegmentClosestPoints
{
  Eigen::Vector3d point_a;
  Eigen::Vector3d point_b;
  double s;
  double t;
  double distance;  ///< |point_b - point_a|
};

SegmentClosestPoints closestPointsSegmentSegment(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                                                 const Eigen::Vector3d& b0, const Eigen::Vector3d& b1);

/// Signed distance of two sphere-swept lines (segment [a0, a1] with radius ra, [b0, b1] with rb):
/// distance = |closest points of the core segments| - ra - rb (< 0: penetration depth), normal the
/// unit vector from A towards B, point_a / point_b the witness points on the two surfaces
/// (core closest point + radius along the normal), so point_b - point_a = distance * normal.
///
/// When the core segments touch (their closest points coincide) the normal comes from the axes:
/// the cross product of the two axes if they are not parallel, else any unit vector perpendicular
/// to the axis (for two points: the x axis). It is never zero.
struct SweptLineDistance
{
  double distance;
  Eigen::Vector3d normal;
  Eigen::Vector3d point_a;
  Eigen::Vector3d point_b;
};

SweptLineDistance sweptLineDistance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, double ra,
                                    const Eigen::Vector3d& b0, const Eigen::Vector3d& b1, double rb);

/// The normal rule above for given core closest points and axes (a1 - a0, b1 - b0).
Eigen::Vector3d contactNormal(const Eigen::Vector3d& point_a, const Eigen::Vector3d& point_b,
                              const Eigen::Vector3d& axis_a, const Eigen::Vector3d& axis_b);

}  // namespace self_collision_avoidance
