// Interactive markers for the effector targets: one draggable sphere per configured effector,
// starting at the effector's position in the rest posture. Dragging it publishes the same
// geometry_msgs/PointStamped on <effector>/target that `rostopic pub` would (root frame), so the
// arm follows. A right-click menu entry drops the target (<effector>/clear_target).
// Started by bringup.launch with rviz:=true; rviz shows it through the "Hand targets" display.
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/topic_names.h>

#include <geometry_msgs/PointStamped.h>
#include <interactive_markers/interactive_marker_server.h>
#include <interactive_markers/menu_handler.h>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <visualization_msgs/InteractiveMarker.h>

#include <map>
#include <string>

namespace sca = self_collision_avoidance;
using visualization_msgs::InteractiveMarker;
using visualization_msgs::InteractiveMarkerControl;
using visualization_msgs::InteractiveMarkerFeedbackConstPtr;

namespace
{
void addMoveControls(InteractiveMarker& marker, double scale)
{
  visualization_msgs::Marker sphere;
  sphere.type = visualization_msgs::Marker::SPHERE;
  sphere.scale.x = sphere.scale.y = sphere.scale.z = scale;
  sphere.color.r = 1.0f;
  sphere.color.g = 0.9f;
  sphere.color.b = 0.0f;
  sphere.color.a = 0.8f;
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
}  // namespace

int main(int argc, char** argv)
{
  if (sca::printHelpIfAsked(argc, argv,
                             "usage: target_markers (a ROS node; bringup.launch rviz:=true starts it)\n"
                             "Interactive markers for the effector targets of the running robot: dragging one\n"
                             "publishes <effector>/target, its menu entry <effector>/clear_target.\n"))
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
    addMoveControls(marker, scale);
    server.insert(marker, boost::function<void(const InteractiveMarkerFeedbackConstPtr&)>(on_feedback));
    menu.apply(server, marker.name);
  }
  server.applyChanges();
  ros::spin();
  return 0;
}
