/// @file
/// The obstacle topics' messages -> core types (obstacles.h): msg/Obstacles.msg and
/// sensor_msgs/PointCloud2, each field checked, and the transforms that place them in the root
/// frame at a joint state's stamp.
#pragma once

#include <self_collision_avoidance/Obstacles.h>
#include <self_collision_avoidance/obstacles.h>

#include <Eigen/Geometry>
#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>

#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// The obstacles of `msg`, posed in the message's frame. A bad obstacle is left out and gets an
/// entry in `errors` naming its field ("obstacles[2] 'box': shape.dimensions[1]: -0.1 m is not
/// in (0, 100] for a box"): an unknown shape type, dimensions of the wrong count, not finite, <= 0
/// or too large, a pose that is not finite or whose quaternion is not unit length, an empty or
/// repeated id, and every obstacle after the first `max_count`. The rest of the set is kept.
/// False (the message refused whole, `error` naming the field) for an empty header.frame_id; a
/// frame tf does not know is the placing's to judge (the self distance holds until it can).
bool readObstaclesMsg(const Obstacles& msg, int max_count, std::vector<PrimitiveObstacle>& obstacles,
                      std::vector<std::string>& errors, std::string& error);

/// The points of a PointCloud2 with float32 fields x, y, z (any point step; little-endian, this
/// machine's byte order), in the cloud's frame. Points that are not finite are kept (the cloud's
/// filter drops and counts them). False, naming the field, for a cloud without such fields or
/// whose data is shorter than its width x height x point_step, or with an empty frame_id.
bool readPointCloud(const sensor_msgs::PointCloud2& msg, std::vector<Eigen::Vector3d>& points, std::string& error);

/// T_root<-frame at `stamp` from tf: the transform at that time, or the latest one when it is at
/// most `tolerance` from `stamp` (tf has not yet received the stamp's; never waits). False
/// with `error` saying what tf lacks.
bool lookupRootTransform(const tf2_ros::Buffer& buffer, const std::string& root, const std::string& frame,
                         const ros::Time& stamp, double tolerance, Eigen::Isometry3d& transform, std::string& error);

}  // namespace self_collision_avoidance
