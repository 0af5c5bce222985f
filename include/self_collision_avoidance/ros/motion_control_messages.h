/// @file
/// The motion control's messages and reports: the task intervals into the core's input, the
/// stop sources, the target markers, and the texts of refusals, holds and diagnostics. Message
/// building only: the decisions are the core's (motion_control.h, hold_monitor.h).
#pragma once

#include <self_collision_avoidance/TaskIntervals.h>
#include <self_collision_avoidance/hold_monitor.h>
#include <self_collision_avoidance/motion_control.h>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <geometry_msgs/TwistStamped.h>
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// The three sources of the stop: any one holds every DOF at the measured posture.
struct StopSources
{
  bool topic = false;       ///< the emergency_stop topic (the avoidance's, or an operator's)
  bool guard_stop = false;  ///< task_intervals.emergency_stop
  bool guard_hold = false;  ///< task_intervals.hold: the avoidance refused its input
  std::string guard_reason;  ///< task_intervals.reason

  bool any() const { return topic || guard_stop || guard_hold; }
};

/// A checked TaskIntervals message (checkTaskIntervalsMsg) into `input`: each entry's interval,
/// and with `take_targets` (lockstep) its target too, so that the step tracks the target its
/// interval was computed for. `sources` takes the stop state the message carries.
void applyTaskIntervals(const TaskIntervals& msg, const MotionController& controller, bool take_targets,
                        MotionControlInput& input, StopSources& sources);

/// The walking DOF velocities (x, y, yaw rate) as walk_request.
geometry_msgs::TwistStampedPtr toWalkRequestMsg(const Eigen::Vector3d& walk_velocity, const std::string& frame,
                                                const ros::Time& stamp);

/// The start-up line: DOF, effectors, rate, root frame, walking, the cycle's trigger, the guard.
std::string motionControlSummary(const MotionController& controller, const MotionControlConfig& config, bool lockstep,
                                 bool require_guard);

/// Namespaces targets (the user's target, yellow as in Fig. 7) and commanded_targets (the target
/// the interval moved it to, orange and smaller), a sphere per effector; deleted while none.
visualization_msgs::MarkerArrayPtr targetMarkers(const MotionControlInput& input, const MotionControlOutput& out,
                                                 double marker_scale, const std::string& frame,
                                                 const ros::Time& stamp);

/// What the core refused this cycle (MotionControlRefusal bits), e.g. " l_hand/target (not
/// finite);"; empty when nothing was refused.
std::string refusalText(const MotionControlOutput& out, const MotionController& controller);

/// The log lines of a change of the hold (entering, leaving), or none when it did not change.
struct LogLine
{
  enum class Level
  {
    Info,
    Warn,
    Error
  } level;
  std::string text;
};
std::vector<LogLine> holdChangeLog(const HoldState& hold);

/// The log line of a change of the stop state.
LogLine stopChangeLog(const StopSources& sources);

/// The diagnostics summary and values: `hold` as the last cycle acted on, `status` and `walking`
/// of the last cycle's output.
void diagnoseMotionControl(const HoldState& hold, const HoldMonitor& monitor, double now, const StopSources& sources,
                           MotionControlStatus status, bool walking, diagnostic_updater::DiagnosticStatusWrapper& diag);

}  // namespace self_collision_avoidance
