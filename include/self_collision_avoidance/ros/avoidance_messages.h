/// @file
/// The collision avoidance's outputs as messages (root frame): task_intervals, avoidance_state,
/// the rviz markers and the diagnostics. Message building only: the values come from the core's
/// AvoidanceOutput (collision_avoidance.h).
#pragma once

#include <self_collision_avoidance/AvoidanceState.h>
#include <self_collision_avoidance/TaskIntervals.h>
#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// One entry per effector (RobotConfig::effectors order) and the stop state (emergency_stop,
/// hold, reason), which the motion control acts on under the same guard as the intervals.
TaskIntervalsPtr toTaskIntervalsMsg(const RobotConfig& robot, const std::vector<EffectorTarget>& targets,
                                    const AvoidanceOutput& out, const std::string& frame, const ros::Time& stamp);

AvoidanceStatePtr toAvoidanceStateMsg(const KinematicModel& model, const AvoidanceOutput& out,
                                      const std::string& frame, const ros::Time& stamp);

/// Namespaces task_intervals (a box per effector around its target, Fig. 2; deleted while the
/// effector has no interval) and virtual_force (an arrow from the closest point on B along dx,
/// deleted while no pair pushes).
visualization_msgs::MarkerArrayPtr avoidanceMarkers(const std::vector<EffectorTarget>& targets,
                                                    const AvoidanceOutput& out, const std::string& frame,
                                                    const ros::Time& stamp);

/// The diagnostics summary and values of one avoidance; `have_cycle` false before the first
/// self_distance.
void diagnoseAvoidance(const CollisionAvoidance& avoidance, const AvoidanceOutput& out, const KinematicModel& model,
                       bool have_cycle, diagnostic_updater::DiagnosticStatusWrapper& status);

/// The start-up line: DOF, effectors, zones, gains, pairs, enabled.
std::string avoidanceSummary(const KinematicModel& model, const RobotConfig& robot,
                             const CollisionAvoidanceParams& params);
/// The warning printed when red_zone_stop is false.
std::string redZoneStopBanner(const CollisionAvoidanceParams& params);

}  // namespace self_collision_avoidance
