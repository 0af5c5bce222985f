/// @file
/// The task interval of one effector (paper Section III.C, Figs. 2 and 3): a box around the
/// target in which the effector may deviate, and the displacement the avoidance asks for.
#pragma once

#include <Eigen/Core>

namespace self_collision_avoidance
{
/// The task interval of one effector (paper eq. 10): the box lower..upper (m) around the target and the
/// displacement.
struct TaskInterval
{
  /// Offsets from the user's target, root frame, m. lower <= 0 <= upper on every axis; all zero
  /// means no interval (the target is tracked exactly).
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();
  Eigen::Vector3d upper = Eigen::Vector3d::Zero();
  /// Where the avoidance wants the effector relative to the target (eq. 10), m.
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();
};

/// Finite, and lower <= 0 <= upper on every axis (what the motion control accepts).
inline bool isValidInterval(const TaskInterval& interval)
{
  return interval.lower.allFinite() && interval.upper.allFinite() && interval.displacement.allFinite() &&
         (interval.lower.array() <= 0.0).all() && (interval.upper.array() >= 0.0).all();
}

/// The target the motion control tracks: the user's target moved by the displacement, clipped
/// to the interval box (Section III.C).
inline Eigen::Vector3d commandedTarget(const Eigen::Vector3d& target, const TaskInterval& interval)
{
  return target + interval.displacement.cwiseMax(interval.lower).cwiseMin(interval.upper);
}

}  // namespace self_collision_avoidance
