/// @file
/// The task interval of one effector (paper Section III.C, Figs. 2 and 3): the displacement the
/// avoidance asks for (eq. 10) and the box it spans. "The size of the task interval is determined
/// by the displacement" and "the actual target position is changed from x_task to x_task +
/// x_disp": the box runs from the target to the displacement on every axis, and the effector's
/// reference is its far corner. The motion control tracks that corner; the box itself is what
/// rviz and the bags show (Fig. 6, bottom).
#pragma once

#include <Eigen/Core>

namespace self_collision_avoidance
{
/// The task interval of one effector (paper eq. 10): the displacement and the box lower..upper
/// (m) it spans from the target.
struct TaskInterval
{
  /// Offsets from the user's target, root frame, m: min(0, displacement) and max(0,
  /// displacement) per axis (spannedBox). All zero: no interval (the target is tracked exactly).
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();
  Eigen::Vector3d upper = Eigen::Vector3d::Zero();
  /// Where the avoidance wants the effector relative to the target (eq. 10), m.
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();
};

/// The interval of a displacement: the box from the target to it (Fig. 3).
inline TaskInterval spannedBox(const Eigen::Vector3d& displacement)
{
  return TaskInterval{displacement.cwiseMin(0.0), displacement.cwiseMax(0.0), displacement};
}

/// Finite, lower <= 0 <= upper and lower <= displacement <= upper on every axis (the box is
/// the one the displacement spans; what the motion control accepts).
inline bool isValidInterval(const TaskInterval& interval)
{
  constexpr double kTolerance = 1e-9;  // m, rounding of a box sent through a message
  return interval.lower.allFinite() && interval.upper.allFinite() && interval.displacement.allFinite() &&
         (interval.lower.array() <= 0.0).all() && (interval.upper.array() >= 0.0).all() &&
         (interval.displacement.array() >= interval.lower.array() - kTolerance).all() &&
         (interval.displacement.array() <= interval.upper.array() + kTolerance).all();
}

/// The target the motion control tracks: x_task + x_disp (Section III.C), the box's far corner.
inline Eigen::Vector3d commandedTarget(const Eigen::Vector3d& target, const TaskInterval& interval)
{
  return target + interval.displacement;
}

}  // namespace self_collision_avoidance
