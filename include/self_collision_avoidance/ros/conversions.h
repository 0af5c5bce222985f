/// @file
/// Messages <-> core types that several nodelets share.
#pragma once

#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/zones.h>

#include <Eigen/Core>
#include <geometry_msgs/Point.h>
#include <geometry_msgs/Vector3.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/ColorRGBA.h>

namespace self_collision_avoidance
{
/// names and positions of every DOF, in model order (velocity left empty).
void toJointStateMsg(const KinematicModel& model, const Eigen::VectorXd& q, sensor_msgs::JointState& msg);
/// names, positions and velocities of every DOF, in model order.
void toJointStateMsg(const KinematicModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                     sensor_msgs::JointState& msg);
/// joint_command: position and velocity of the DOFs flagged in `commanded` (one flag per DOF),
/// in the model's DOF order; the DOFs that are only measured are left out.
void toJointCommandMsg(const KinematicModel& model, const std::vector<bool>& commanded, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& qdot, sensor_msgs::JointState& msg);

geometry_msgs::Point toPointMsg(const Eigen::Vector3d& v);
geometry_msgs::Vector3 toVector3Msg(const Eigen::Vector3d& v);
Eigen::Vector3d toEigen(const geometry_msgs::Point& p);
Eigen::Vector3d toEigen(const geometry_msgs::Vector3& v);

/// The rviz colour of a zone: free green, warning orange, yellow yellow, red red.
std_msgs::ColorRGBA zoneColor(Zone zone, float alpha);

}  // namespace self_collision_avoidance
