// Interactive markers for the effector targets: one draggable sphere per configured effector,
// starting at the effector's position in the rest posture. Dragging it publishes the same
// geometry_msgs/PointStamped on <effector>/target that `rostopic pub` would (root frame), so the
// arm follows. A right-click menu entry drops the target (<effector>/clear_target).
// And one draggable sphere obstacle (id interactive_sphere, the paper's outlook of external
// obstacles): dragging it publishes an Obstacles set of that one sphere on `obstacles` (root
// frame), at most every kObstaclePublishPeriod while it moves and once where it is let go; its
// menu entry "remove obstacle" publishes the empty set. Until first dragged it is no obstacle, so
// the handle alone never disturbs a running experiment. Private parameters: ~marker_scale (m),
// ~obstacle (bool, default true), ~obstacle_radius (m, default 0.08), ~obstacle_position
// ([x, y, z] root frame, m, default in front of the humanoid's chest, beyond the reach of its
// rest posture).
// Started by bringup.launch with rviz:=true; rviz shows it through the "Hand targets and
// obstacle" display.
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/obstacles.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/topic_names.h>

#include <self_collision_avoidance/Obstacles.h>

#include <geometry_msgs/PointStamped.h>
#include <interactive_markers/interactive_marker_server.h>
#include <interactive_markers/menu_handler.h>
#include <ros/ros.h>
#include <shape_msgs/SolidPrimitive.h>
#include <std_msgs/Empty.h>
#include <visualization_msgs/InteractiveMarker.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;
using visualization_msgs::InteractiveMarker;
using visualization_msgs::InteractiveMarkerControl;
using visualization_msgs::InteractiveMarkerFeedbackConstPtr;

namespace
{
constexpr char kObstacleId[] = "interactive_sphere";
// s, wall clock: ~20 Hz while the obstacle is dragged, smooth to the eye, few sets for the
// self distance to replace.
constexpr double kObstaclePublishPeriod = 0.05;

struct Colour
{
  float r, g, b, a;
};
constexpr Colour kTargetColour{1.0f, 0.9f, 0.0f, 0.8f};
// Blue-grey: none of the zone colours the self distance draws the obstacle in once it is placed.
constexpr Colour kObstacleColour{0.4f, 0.5f, 0.9f, 0.5f};

// The interactive sphere obstacle's parameters.
struct ObstacleParams
{
  bool enabled = true;
  double radius = 0.08;  // m
  // m, root frame: in front of the humanoid's chest (its front at x ~0.11 m, the shoulders at
  // z 1.0 m), beyond the hands of the rest posture, within the reach of an arm stretched forward.
  std::vector<double> position{0.40, 0.0, 0.95};
};

// Throws std::runtime_error naming the parameter.
ObstacleParams readObstacleParams(const ros::NodeHandle& pnh)
{
  ObstacleParams p;
  if (pnh.hasParam("obstacle") && !pnh.getParam("obstacle", p.enabled))
    throw std::runtime_error("parameter '~obstacle' must be a bool");
  if (pnh.hasParam("obstacle_radius") && !pnh.getParam("obstacle_radius", p.radius))
    throw std::runtime_error("parameter '~obstacle_radius' (m) must be a number");
  if (!(std::isfinite(p.radius) && p.radius > 0.0 && p.radius <= sca::kMaxObstacleSize))
    throw std::runtime_error("parameter '~obstacle_radius' (m) must be in (0, " +
                             sca::formatNumber(sca::kMaxObstacleSize) + "], got " + sca::formatNumber(p.radius));
  if (pnh.hasParam("obstacle_position") && !pnh.getParam("obstacle_position", p.position))
    throw std::runtime_error("parameter '~obstacle_position' (m) must be a list [x, y, z] of numbers");
  if (p.position.size() != 3 || !std::isfinite(p.position[0]) || !std::isfinite(p.position[1]) ||
      !std::isfinite(p.position[2]))
    throw std::runtime_error("parameter '~obstacle_position' (m) must be three finite numbers [x, y, z], got " +
                             std::to_string(p.position.size()) + " numbers");
  return p;
}

visualization_msgs::Marker sphereMarker(double diameter, const Colour& colour)
{
  visualization_msgs::Marker sphere;
  sphere.type = visualization_msgs::Marker::SPHERE;
  sphere.scale.x = sphere.scale.y = sphere.scale.z = diameter;
  sphere.color.r = colour.r;
  sphere.color.g = colour.g;
  sphere.color.b = colour.b;
  sphere.color.a = colour.a;
  sphere.pose.orientation.w = 1.0;
  return sphere;
}

void addMoveControls(InteractiveMarker& marker, const visualization_msgs::Marker& sphere)
{
  InteractiveMarkerControl body;
  body.always_visible = true;
  body.interaction_mode = InteractiveMarkerControl::MOVE_3D;
  body.markers.push_back(sphere);
  marker.controls.push_back(body);
  // One arrow pair per axis: quaternions (w, x, y, z) turning the control's x axis onto the
  // marker's x, y and z axes.
  const double s = 0.70710678118654752;
  const double orientations[3][4] = {{1, 0, 0, 0}, {s, 0, 0, s}, {s, 0, -s, 0}};
  const char* names[3] = {"move_x", "move_y", "move_z"};
  for (int i = 0; i < 3; ++i)
  {
    InteractiveMarkerControl axis;
    axis.name = names[i];
    axis.orientation.w = orientations[i][0];
    axis.orientation.x = orientations[i][1];
    axis.orientation.y = orientations[i][2];
    axis.orientation.z = orientations[i][3];
    axis.interaction_mode = InteractiveMarkerControl::MOVE_AXIS;
    marker.controls.push_back(axis);
  }
}

// The set of the one sphere at the marker's pose, or the empty set (`frame` either way: the
// self distance refuses a set without one).
sca::Obstacles sphereObstacles(const std::string& frame, const geometry_msgs::Point* position, double radius)
{
  sca::Obstacles msg;
  msg.header.stamp = ros::Time::now();
  msg.header.frame_id = frame;
  if (position)
  {
    sca::Obstacle o;
    o.id = kObstacleId;
    o.shape.type = shape_msgs::SolidPrimitive::SPHERE;
    o.shape.dimensions = {radius};
    o.pose.position = *position;
    o.pose.orientation.w = 1.0;  // a sphere: any rotation; the marker's may be unnormalised
    msg.obstacles.push_back(o);
  }
  return msg;
}
}  // namespace

int main(int argc, char** argv)
{
  if (sca::printHelpIfAsked(argc, argv,
                             "usage: target_markers (a ROS node; bringup.launch rviz:=true starts it)\n"
                             "Interactive markers for the effector targets of the running robot: dragging one\n"
                             "publishes <effector>/target, its menu entry <effector>/clear_target. Dragging the\n"
                             "sphere obstacle publishes it on obstacles, its menu entry the empty set.\n"
                             "Private parameters: ~marker_scale (m), ~obstacle (default true), ~obstacle_radius\n"
                             "(m, default 0.08), ~obstacle_position ([x, y, z] m, root frame).\n"))
    return 0;
  ros::init(argc, argv, "target_markers");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  sca::LoadedRobot robot;
  try
  {
    robot = sca::loadRobot(nh);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("target_markers: %s", e.what());
    return 1;
  }
  double scale = 0.0;
  if (!pnh.getParam("marker_scale", scale) || !(scale > 0.0))
  {
    ROS_FATAL("target_markers: parameter '~marker_scale' (m, > 0) is required, got %f", scale);
    return 1;
  }
  ObstacleParams obstacle;
  try
  {
    obstacle = readObstacleParams(pnh);
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("target_markers: %s", e.what());
    return 1;
  }
  const sca::KinematicModel& model = *robot.model;
  sca::KinematicState state = model.makeState();
  model.forwardKinematics(robot.config.rest_posture, state);
  const std::string root = model.linkName(model.rootLink());

  interactive_markers::InteractiveMarkerServer server("sca_target_markers");
  interactive_markers::MenuHandler menu;
  std::map<std::string, ros::Publisher> target_pubs;
  std::map<std::string, ros::Publisher> clear_pubs;
  for (const sca::Effector& effector : robot.config.effectors)
  {
    target_pubs[effector.name] =
        nh.advertise<geometry_msgs::PointStamped>(effector.name + "/" + sca::names::kTargetSuffix, 1);
    clear_pubs[effector.name] =
        nh.advertise<std_msgs::Empty>(effector.name + "/" + sca::names::kClearTargetSuffix, 1);
  }
  menu.insert("drop target (back to rest posture)",
              boost::function<void(const InteractiveMarkerFeedbackConstPtr&)>(
                  [&clear_pubs](const InteractiveMarkerFeedbackConstPtr& feedback) {
                    clear_pubs[feedback->marker_name].publish(std_msgs::Empty());
                  }));

  auto on_feedback = [&target_pubs, &root](const InteractiveMarkerFeedbackConstPtr& feedback) {
    if (feedback->event_type != visualization_msgs::InteractiveMarkerFeedback::MOUSE_UP &&
        feedback->event_type != visualization_msgs::InteractiveMarkerFeedback::POSE_UPDATE)
      return;
    geometry_msgs::PointStamped target;
    target.header.stamp = ros::Time::now();
    target.header.frame_id = feedback->header.frame_id.empty() ? root : feedback->header.frame_id;
    target.point = feedback->pose.position;
    target_pubs[feedback->marker_name].publish(target);
  };
  for (const sca::Effector& effector : robot.config.effectors)
  {
    InteractiveMarker marker;
    marker.header.frame_id = root;
    marker.name = effector.name;
    marker.description = effector.name + " target";
    marker.scale = static_cast<float>(3.0 * scale);
    const Eigen::Vector3d p = state.link_poses[effector.link_index].translation();
    marker.pose.position.x = p.x();
    marker.pose.position.y = p.y();
    marker.pose.position.z = p.z();
    marker.pose.orientation.w = 1.0;
    addMoveControls(marker, sphereMarker(scale, kTargetColour));
    server.insert(marker, boost::function<void(const InteractiveMarkerFeedbackConstPtr&)>(on_feedback));
    menu.apply(server, marker.name);
  }

  interactive_markers::MenuHandler obstacle_menu;
  ros::Publisher obstacles_pub;
  ros::WallTime last_obstacle_publish;
  if (obstacle.enabled)
  {
    // Latched: a self distance nodelet restarted later still gets where the sphere is.
    obstacles_pub = nh.advertise<sca::Obstacles>(sca::names::kObstacles, 1, true);
    obstacle_menu.insert("remove obstacle", boost::function<void(const InteractiveMarkerFeedbackConstPtr&)>(
                                                [&obstacles_pub, &root](const InteractiveMarkerFeedbackConstPtr&) {
                                                  obstacles_pub.publish(sphereObstacles(root, nullptr, 0.0));
                                                }));
    auto on_obstacle = [&obstacles_pub, &root, &obstacle,
                        &last_obstacle_publish](const InteractiveMarkerFeedbackConstPtr& feedback) {
      const bool released = feedback->event_type == visualization_msgs::InteractiveMarkerFeedback::MOUSE_UP;
      if (!released && feedback->event_type != visualization_msgs::InteractiveMarkerFeedback::POSE_UPDATE)
        return;
      const ros::WallTime now = ros::WallTime::now();
      if (!released && (now - last_obstacle_publish).toSec() < kObstaclePublishPeriod)
        return;
      last_obstacle_publish = now;
      const std::string& frame = feedback->header.frame_id.empty() ? root : feedback->header.frame_id;
      obstacles_pub.publish(sphereObstacles(frame, &feedback->pose.position, obstacle.radius));
    };
    InteractiveMarker marker;
    marker.header.frame_id = root;
    marker.name = kObstacleId;
    marker.description = "obstacle (drag to place)";
    marker.scale = static_cast<float>(std::max(3.0 * scale, 2.5 * obstacle.radius));
    marker.pose.position.x = obstacle.position[0];
    marker.pose.position.y = obstacle.position[1];
    marker.pose.position.z = obstacle.position[2];
    marker.pose.orientation.w = 1.0;
    addMoveControls(marker, sphereMarker(2.0 * obstacle.radius, kObstacleColour));
    server.insert(marker, boost::function<void(const InteractiveMarkerFeedbackConstPtr&)>(on_obstacle));
    obstacle_menu.apply(server, marker.name);
    ROS_INFO("target_markers: obstacle '%s' (sphere, radius %.3f m) at (%.3f %.3f %.3f) m in %s: drag it to place it",
             kObstacleId, obstacle.radius, obstacle.position[0], obstacle.position[1], obstacle.position[2],
             root.c_str());
  }
  server.applyChanges();
  ros::spin();
  return 0;
}
