#include <self_collision_avoidance/ros/avoidance_messages.h>

#include <self_collision_avoidance/ros/conversions.h>

#include <algorithm>
#include <cstdio>

namespace self_collision_avoidance
{
namespace
{
std::string linkNameOrDash(const KinematicModel& model, int link)
{
  return link >= 0 ? model.linkName(link) : std::string("-");
}
}  // namespace

TaskIntervalsPtr toTaskIntervalsMsg(const RobotConfig& robot, const std::vector<EffectorTarget>& targets,
                                    const AvoidanceOutput& out, const std::string& frame, const ros::Time& stamp)
{
  TaskIntervalsPtr msg(new TaskIntervals);
  msg->header.stamp = stamp;
  msg->header.frame_id = frame;
  msg->intervals.resize(robot.effectors.size());
  for (std::size_t e = 0; e < robot.effectors.size(); ++e)
  {
    EffectorTaskInterval& m = msg->intervals[e];
    m.effector = robot.effectors[e].name;
    m.has_target = out.interval_active[e];
    m.target = toPointMsg(targets[e].position);
    m.lower = toVector3Msg(out.intervals[e].lower);
    m.upper = toVector3Msg(out.intervals[e].upper);
    m.displacement = toVector3Msg(out.intervals[e].displacement);
  }
  msg->emergency_stop = out.emergency_stop;
  msg->hold = out.hold;
  msg->reason = out.reason;
  return msg;
}

AvoidanceStatePtr toAvoidanceStateMsg(const KinematicModel& model, const AvoidanceOutput& out,
                                      const std::string& frame, const ros::Time& stamp)
{
  AvoidanceStatePtr msg(new AvoidanceState);
  msg->header.stamp = stamp;
  msg->header.frame_id = frame;
  msg->min_distance = out.min_distance;
  msg->zone = static_cast<uint8_t>(out.zone);
  if (out.link_a >= 0)
    msg->link_a = model.linkName(out.link_a);
  if (out.link_b >= 0)
    msg->link_b = model.linkName(out.link_b);
  else
    msg->link_b = out.obstacle_b;  // a robot-obstacle pair: the obstacle's id
  msg->min_vector = toVector3Msg(out.min_vector);
  msg->delta_x = toVector3Msg(out.delta_x);
  msg->virtual_force = toVector3Msg(out.virtual_force);
  msg->delta_q_norm = out.delta_q_norm;
  msg->emergency_stop = out.emergency_stop;
  msg->mode = static_cast<uint8_t>(out.mode);
  msg->reason = out.reason;
  return msg;
}

visualization_msgs::MarkerArrayPtr avoidanceMarkers(const std::vector<EffectorTarget>& targets,
                                                    const AvoidanceOutput& out, const std::string& frame,
                                                    const ros::Time& stamp)
{
  visualization_msgs::MarkerArrayPtr markers(new visualization_msgs::MarkerArray);
  for (std::size_t e = 0; e < targets.size(); ++e)
  {
    // The task interval (Fig. 2): the box spanned by lower and upper around the target.
    const TaskInterval& interval = out.intervals[e];
    visualization_msgs::Marker box;
    box.header.frame_id = frame;
    box.header.stamp = stamp;
    box.ns = "task_intervals";
    box.id = static_cast<int>(e);
    box.type = visualization_msgs::Marker::CUBE;
    const Eigen::Vector3d size = interval.upper - interval.lower;
    const bool shown = out.interval_active[e] && size.maxCoeff() > 0.0;
    box.action = shown ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
    box.pose.position = toPointMsg(targets[e].position + 0.5 * (interval.lower + interval.upper));
    box.pose.orientation.w = 1.0;
    // A flat box (one axis zero) still shows as a thin plate.
    box.scale.x = std::max(size.x(), 1e-3);
    box.scale.y = std::max(size.y(), 1e-3);
    box.scale.z = std::max(size.z(), 1e-3);
    box.color.r = 0.2f;
    box.color.g = 0.4f;
    box.color.b = 1.0f;
    box.color.a = 0.35f;
    markers->markers.push_back(box);
  }
  // The virtual force: an arrow from the closest point on B along dx (length |dx|, m).
  visualization_msgs::Marker arrow;
  arrow.header.frame_id = frame;
  arrow.header.stamp = stamp;
  arrow.ns = "virtual_force";
  arrow.id = 0;
  arrow.type = visualization_msgs::Marker::ARROW;
  arrow.action = out.pushing_pairs > 0 ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
  arrow.points.push_back(toPointMsg(out.point_b));
  arrow.points.push_back(toPointMsg(out.point_b + out.delta_x));
  arrow.pose.orientation.w = 1.0;
  arrow.scale.x = 0.005;  // shaft diameter, m
  arrow.scale.y = 0.01;   // head diameter, m
  arrow.scale.z = 0.01;   // head length, m
  arrow.color = zoneColor(out.zone, 0.9f);
  markers->markers.push_back(arrow);
  return markers;
}

void diagnoseAvoidance(const CollisionAvoidance& avoidance, const AvoidanceOutput& out, const KinematicModel& model,
                       bool have_cycle, diagnostic_updater::DiagnosticStatusWrapper& status)
{
  using diagnostic_msgs::DiagnosticStatus;
  const AvoidanceMode mode = avoidance.mode();
  if (!have_cycle)
    status.summary(DiagnosticStatus::WARN, "no self_distance received yet");
  else if (mode == AvoidanceMode::Stopped)
    status.summary(DiagnosticStatus::ERROR, avoidance.stopReason());
  else if (out.hold)
    status.summary(DiagnosticStatus::ERROR, "holding: " + out.reason);
  else if (mode == AvoidanceMode::Disabled)
    status.summary(DiagnosticStatus::WARN, "avoidance disabled (no force, no interval)");
  else if (mode == AvoidanceMode::Recovery)
    status.summary(DiagnosticStatus::WARN, "recovery: pushing out of the yellow zone, targets ignored");
  else
    status.summary(DiagnosticStatus::OK, std::string("zone ") + zoneName(out.zone));
  status.add("mode", avoidanceModeName(mode));
  status.add("zone", zoneName(out.zone));
  status.add("min distance (m)", out.min_distance);
  status.add("pair", linkNameOrDash(model, out.link_a) + " - " + linkNameOrDash(model, out.link_b));
  status.add("|dq|", out.delta_q_norm);
  status.add("emergency stop", avoidance.stopped());
  status.add("red-zone stop in force", avoidance.params().red_zone_stop);
  status.add("hold (input refused)", out.hold);
  status.add("reason", avoidance.stopReason());
}

std::string avoidanceSummary(const KinematicModel& model, const RobotConfig& robot,
                             const CollisionAvoidanceParams& params)
{
  char line[512];
  std::snprintf(line, sizeof(line),
                "%d DOF, %zu effectors, zones red %.3f yellow %.3f m, k %.1f, alpha %.3f, pairs %s, avoidance %s",
                model.dofCount(), robot.effectors.size(), params.zones.red_zone, params.zones.yellow_zone,
                params.spring_constant, params.step_width, pairSelectionName(params.pairs),
                params.enabled ? "enabled" : "DISABLED (no force, no interval; the red-zone stop stays)");
  return line;
}

std::string redZoneStopBanner(const CollisionAvoidanceParams& params)
{
  char banner[1024];
  std::snprintf(banner, sizeof(banner),
                "**********************************************************************************\n"
                "  RED-ZONE STOP DISABLED (red_zone_stop: false): nothing stops this robot when two of\n"
                "  its segments come closer than %.4f m. For avoidance-off comparison runs in\n"
                "  simulation only; never on a robot.\n"
                "**********************************************************************************",
                params.zones.red_zone);
  return banner;
}

}  // namespace self_collision_avoidance
