#include <self_collision_avoidance/ros/motion_control_messages.h>

#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/topic_names.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace self_collision_avoidance
{
namespace
{
constexpr double kCommandedMarkerRatio = 0.6;  // commanded-target sphere vs target sphere (looks only)

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...)
{
  char buffer[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof(buffer), fmt, args);
  va_end(args);
  return buffer;
}

const char* skewDirection(const HoldState& hold) { return hold.skew > 0.0 ? "ahead of" : "behind"; }
}  // namespace

void applyTaskIntervals(const TaskIntervals& msg, const MotionController& controller, bool take_targets,
                        MotionControlInput& input, StopSources& sources)
{
  for (const EffectorTaskInterval& m : msg.intervals)
  {
    EffectorInput& in = input.effectors[static_cast<std::size_t>(controller.effectorIndex(m.effector))];
    in.interval.lower = toEigen(m.lower);
    in.interval.upper = toEigen(m.upper);
    in.interval.displacement = toEigen(m.displacement);
    // The target listeners of the avoidance and of the motion control are two threads, and in
    // lockstep simulated time runs as fast as the pipeline computes: a target taken by one
    // before the other would leave the arm standing still for simulated time. In recovery the
    // avoidance reports no target, so the arm follows the joint center without a task.
    if (take_targets)
    {
      in.has_target = m.has_target;
      if (m.has_target)
        in.target = toEigen(m.target);
    }
  }
  sources.guard_stop = msg.emergency_stop;
  sources.guard_hold = msg.hold;
  sources.guard_reason = msg.reason;
}

geometry_msgs::TwistStampedPtr toWalkRequestMsg(const Eigen::Vector3d& walk_velocity, const std::string& frame,
                                                const ros::Time& stamp)
{
  geometry_msgs::TwistStampedPtr msg(new geometry_msgs::TwistStamped);
  msg->header.stamp = stamp;
  msg->header.frame_id = frame;
  msg->twist.linear.x = walk_velocity.x();
  msg->twist.linear.y = walk_velocity.y();
  msg->twist.angular.z = walk_velocity.z();
  return msg;
}

std::string motionControlSummary(const MotionController& controller, const MotionControlConfig& config, bool lockstep,
                                 bool require_guard)
{
  const KinematicModel& model = controller.model();
  return format("%d DOF, %d effectors, %.0f Hz, root frame '%s', walking %s, %s, guard %s", model.dofCount(),
                controller.effectorCount(), config.control_rate, model.linkName(model.rootLink()).c_str(),
                config.walking.enabled ? "enabled" : "disabled",
                lockstep ? "lockstep (one cycle per joint state and its avoidance outputs)" : "timer",
                require_guard ? "required" : "NOT required");
}

visualization_msgs::MarkerArrayPtr targetMarkers(const MotionControlInput& input, const MotionControlOutput& out,
                                                 double marker_scale, const std::string& frame,
                                                 const ros::Time& stamp)
{
  visualization_msgs::MarkerArrayPtr markers(new visualization_msgs::MarkerArray);
  for (std::size_t e = 0; e < input.effectors.size(); ++e)
  {
    const EffectorInput& in = input.effectors[e];
    for (int kind = 0; kind < 2; ++kind)
    {
      const bool commanded = kind == 1;
      visualization_msgs::Marker m;
      m.header.frame_id = frame;
      m.header.stamp = stamp;
      m.ns = commanded ? "commanded_targets" : "targets";
      m.id = static_cast<int>(e);
      m.type = visualization_msgs::Marker::SPHERE;
      const bool shown = in.has_target && (!commanded || out.effectors[e].has_target);
      m.action = shown ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
      m.pose.position = toPointMsg(commanded ? out.effectors[e].commanded_target : in.target);
      m.pose.orientation.w = 1.0;
      const double scale = commanded ? kCommandedMarkerRatio * marker_scale : marker_scale;
      m.scale.x = m.scale.y = m.scale.z = scale;
      m.color.r = 1.0f;
      m.color.g = commanded ? 0.5f : 0.9f;
      m.color.b = 0.0f;
      m.color.a = commanded ? 0.6f : 0.8f;
      markers->markers.push_back(m);
    }
  }
  return markers;
}

std::string refusalText(const MotionControlOutput& out, const MotionController& controller)
{
  if (out.refused == 0)
    return std::string();
  std::string what;
  const std::string effector = out.refused_effector >= 0 ? controller.effector(out.refused_effector).name : "";
  if (out.refused & kRefusedJointState)
    what += " joint_states (not finite);";
  if (out.refused & kRefusedDt)
    what += " control period;";
  if (out.refused & kRefusedJointCenter)
    what += " joint_center (not finite);";
  if (out.refused & kRefusedTarget)
    what += " " + effector + "/target (not finite);";
  if (out.refused & kRefusedTargetDistance)
    what += " " + effector + "/target (further than input_checks.max_target_distance from the effector);";
  if (out.refused & kRefusedInterval)
    what += " task_intervals of " + effector + " (not finite, or not lower <= 0 <= upper);";
  return what;
}

std::vector<LogLine> holdChangeLog(const HoldState& hold)
{
  using Level = LogLine::Level;
  std::vector<LogLine> lines;
  if (!hold.changed())
    return lines;
  if (hold.cause == HoldCause::JointStates)
    lines.push_back({Level::Error, format("%s: no joint state for %.3f s (joint_state_timeout %.3f s): holding the "
                                          "last command",
                                          names::kJointStates, hold.age, hold.timeout)});
  else if (hold.cause == HoldCause::Guard && std::isinf(hold.age))
    lines.push_back({Level::Info, format("waiting for the first avoidance output (%s, %s) before moving (no motion "
                                         "without the self-collision guard; the diagnostics say ERROR until it "
                                         "comes)",
                                         names::kTaskIntervals, names::kJointCenter)});
  else if (hold.cause == HoldCause::Guard)
    lines.push_back({Level::Error, format("guard stale: the newest avoidance output (%s, %s) is %.3f s old "
                                          "(guard_timeout %.3f s): holding the last command (no motion without a "
                                          "working self-collision guard)",
                                          names::kTaskIntervals, names::kJointCenter, hold.age, hold.timeout)});
  else if (hold.cause == HoldCause::ClockSkew)
    lines.push_back({Level::Error, format("clock skew: the avoidance outputs (%s, %s) are stamped %.3f s %s this "
                                          "host's clock, more than guard_timeout %.3f s: holding. The stamps are "
                                          "the joint state publisher's: synchronise the clocks of the hosts "
                                          "(chrony or NTP), or find what delays the joint states",
                                          names::kTaskIntervals, names::kJointCenter, std::abs(hold.skew),
                                          skewDirection(hold), hold.timeout)});
  if (hold.previous == HoldCause::JointStates && hold.cause != HoldCause::JointStates)
    lines.push_back({Level::Info, format("%s: joint states back%s", names::kJointStates,
                                         hold.cause == HoldCause::None ? ", resuming from the measured state" : "")});
  else if ((hold.previous == HoldCause::Guard || hold.previous == HoldCause::ClockSkew) &&
           hold.cause == HoldCause::None)
    lines.push_back({Level::Info, format("guard up (%s, %s): moving from the measured state", names::kTaskIntervals,
                                         names::kJointCenter)});
  return lines;
}

LogLine stopChangeLog(const StopSources& sources)
{
  if (sources.guard_hold && !sources.guard_stop && !sources.topic)
    return {LogLine::Level::Error, "holding every DOF at the measured posture: the avoidance refused its input (" +
                                       sources.guard_reason + ")"};
  if (sources.any())
    return {LogLine::Level::Warn, "emergency stop: every DOF holds at the measured posture" +
                                      (sources.guard_reason.empty() ? std::string() : ": " + sources.guard_reason)};
  return {LogLine::Level::Info, "emergency stop released"};
}

void diagnoseMotionControl(const HoldState& hold, const HoldMonitor& monitor, double now, const StopSources& sources,
                           MotionControlStatus status, bool walking, diagnostic_updater::DiagnosticStatusWrapper& diag)
{
  using diagnostic_msgs::DiagnosticStatus;
  const char* mode = status == MotionControlStatus::Ok              ? (walking ? "walking" : "tracking")
                     : status == MotionControlStatus::EmergencyStop ? "emergency stop"
                                                                    : "holding";
  if (hold.cause == HoldCause::JointStates)
    diag.summaryf(DiagnosticStatus::ERROR, "holding: joint states stale (%s: none for %.3f s, joint_state_timeout %.3f s)",
                  names::kJointStates, hold.age, hold.timeout);
  else if (hold.cause == HoldCause::Guard && sources.guard_hold)
    diag.summaryf(DiagnosticStatus::ERROR, "holding: the avoidance refused its input (%s); its outputs are %.3f s old",
                  sources.guard_reason.c_str(), hold.age);
  else if (hold.cause == HoldCause::Guard)
    diag.summaryf(DiagnosticStatus::ERROR, "holding: guard stale (avoidance output %s, %s %.3f s old, guard_timeout %.3f s)",
                  names::kTaskIntervals, names::kJointCenter, hold.age, hold.timeout);
  else if (hold.cause == HoldCause::ClockSkew)
    diag.summaryf(DiagnosticStatus::ERROR,
                  "holding: clock skew (avoidance outputs stamped %.3f s %s this host's clock, guard_timeout %.3f s): "
                  "synchronise the hosts' clocks",
                  std::abs(hold.skew), skewDirection(hold), hold.timeout);
  else if (sources.guard_hold)
    diag.summary(DiagnosticStatus::ERROR, "holding: the avoidance refused its input: " + sources.guard_reason);
  else if (status == MotionControlStatus::EmergencyStop)
    diag.summary(DiagnosticStatus::WARN, "emergency stop: every DOF holds");
  else
    diag.summaryf(DiagnosticStatus::OK, "%s", mode);
  diag.add("mode", mode);
  diag.add("hold cause", holdCauseName(hold.cause));
  diag.add("guard required", monitor.requireGuard());
  diag.add("guard age (s)", monitor.guardAge(now));
  diag.add("guard_timeout (s)", monitor.guardTimeout());
  diag.add("joint_state_timeout (s)", monitor.jointStateTimeout());
  diag.add("emergency stop", sources.any());
  diag.add("clock skew (s)", hold.skew);
  diag.add("avoidance hold", sources.guard_hold);
}

}  // namespace self_collision_avoidance
