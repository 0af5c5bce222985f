#include <self_collision_avoidance/ros/obstacle_messages.h>

#include <self_collision_avoidance/config_util.h>

#include <shape_msgs/SolidPrimitive.h>
#include <tf2/exceptions.h>
#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <cstring>
#include <set>
#include <string>

namespace self_collision_avoidance
{
namespace
{
// The core shape and the count of SolidPrimitive dimensions it needs; false for a type ROS 1's
// SolidPrimitive does not define.
bool shapeOf(std::uint8_t type, ObstacleShape& shape, std::size_t& dimensions)
{
  switch (type)
  {
    case shape_msgs::SolidPrimitive::SPHERE:
      shape = ObstacleShape::Sphere;
      dimensions = 1;
      return true;
    case shape_msgs::SolidPrimitive::BOX:
      shape = ObstacleShape::Box;
      dimensions = 3;
      return true;
    case shape_msgs::SolidPrimitive::CYLINDER:
      shape = ObstacleShape::Cylinder;
      dimensions = 2;
      return true;
    case shape_msgs::SolidPrimitive::CONE:
      shape = ObstacleShape::Cone;
      dimensions = 2;
      return true;
    default:
      return false;
  }
}

// Empty, or why the obstacle is refused (the field).
std::string readObstacle(const Obstacle& m, PrimitiveObstacle& obstacle)
{
  obstacle.id = m.id;
  std::size_t dimensions = 0;
  if (!shapeOf(m.shape.type, obstacle.shape, dimensions))
    return "shape.type: " + std::to_string(m.shape.type) + " is not SPHERE (2), BOX (1), CYLINDER (3) or CONE (4)";
  if (m.shape.dimensions.size() != dimensions)
    return "shape.dimensions: a " + std::string(obstacleShapeName(obstacle.shape)) + " has " +
           std::to_string(dimensions) + ", got " + std::to_string(m.shape.dimensions.size());
  // SolidPrimitive's order: BOX x y z; SPHERE radius; CYLINDER and CONE height, radius.
  obstacle.size.setZero();
  if (obstacle.shape == ObstacleShape::Sphere)
    obstacle.size.x() = m.shape.dimensions[0];
  else if (obstacle.shape == ObstacleShape::Box)
    obstacle.size = Eigen::Vector3d(m.shape.dimensions[0], m.shape.dimensions[1], m.shape.dimensions[2]);
  else
    obstacle.size = Eigen::Vector3d(m.shape.dimensions[1], m.shape.dimensions[0], 0.0);
  std::string error = checkObstacleSize(obstacle);
  if (!error.empty())
  {
    // Name the message's index: cylinder and cone keep (height, radius) there.
    if (obstacle.shape == ObstacleShape::Cylinder || obstacle.shape == ObstacleShape::Cone)
    {
      const bool radius_bad = !(obstacle.size.x() > 0.0 && obstacle.size.x() <= kMaxObstacleSize);
      const double value = radius_bad ? obstacle.size.x() : obstacle.size.y();
      error = "shape.dimensions[" + std::string(radius_bad ? "1" : "0") + "]: " + formatNumber(value) +
              " m is not in (0, " + formatNumber(kMaxObstacleSize) + "] for a " + obstacleShapeName(obstacle.shape);
    }
    return error;
  }
  const geometry_msgs::Quaternion& q = m.pose.orientation;
  const geometry_msgs::Point& p = m.pose.position;
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
    return "pose.position: not finite";
  if (!(std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w)))
    return "pose.orientation: not finite";
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (std::abs(norm - 1.0) > 1e-3)
    return "pose.orientation: not a unit quaternion (norm " + formatNumber(norm) + ")";
  Eigen::Isometry3d pose;
  tf2::fromMsg(m.pose, pose);
  pose.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  obstacle.pose = pose;
  return checkObstaclePose(pose);
}
}  // namespace

bool readObstaclesMsg(const Obstacles& msg, int max_count, std::vector<PrimitiveObstacle>& obstacles,
                      std::vector<std::string>& errors, std::string& error)
{
  obstacles.clear();
  errors.clear();
  if (msg.header.frame_id.empty())
  {
    error = "header.frame_id: empty (the frame the obstacles are given in)";
    return false;
  }
  std::set<std::string> ids;
  for (std::size_t i = 0; i < msg.obstacles.size(); ++i)
  {
    const auto& m = msg.obstacles[i];
    const std::string prefix = "obstacles[" + std::to_string(i) + "] '" + m.id + "': ";
    if (static_cast<int>(obstacles.size()) >= max_count)
    {
      errors.push_back(prefix + "more than obstacles.max_count " + std::to_string(max_count) + " obstacles");
      continue;
    }
    if (m.id.empty() || m.id == kCloudObstacleName)
    {
      errors.push_back(prefix + "id: empty or '" + kCloudObstacleName + "' (the point cloud's name)");
      continue;
    }
    if (!ids.insert(m.id).second)
    {
      errors.push_back(prefix + "id: repeated in this set");
      continue;
    }
    PrimitiveObstacle obstacle;
    const std::string why = readObstacle(m, obstacle);
    if (!why.empty())
    {
      errors.push_back(prefix + why);
      continue;
    }
    obstacles.push_back(obstacle);
  }
  return true;
}

bool readPointCloud(const sensor_msgs::PointCloud2& msg, std::vector<Eigen::Vector3d>& points, std::string& error)
{
  points.clear();
  if (msg.header.frame_id.empty())
  {
    error = "header.frame_id: empty";
    return false;
  }
  int offset[3] = {-1, -1, -1};
  const char* names[3] = {"x", "y", "z"};
  for (const sensor_msgs::PointField& field : msg.fields)
    for (int k = 0; k < 3; ++k)
      if (field.name == names[k])
      {
        if (field.datatype != sensor_msgs::PointField::FLOAT32 || field.count != 1)
        {
          error = std::string("fields '") + names[k] + "': must be one FLOAT32 (7), got datatype " +
                  std::to_string(field.datatype) + " count " + std::to_string(field.count);
          return false;
        }
        offset[k] = static_cast<int>(field.offset);
      }
  for (int k = 0; k < 3; ++k)
    if (offset[k] < 0)
    {
      error = std::string("fields: no field '") + names[k] + "'";
      return false;
    }
  for (int k = 0; k < 3; ++k)
    if (static_cast<std::size_t>(offset[k]) + sizeof(float) > msg.point_step)
    {
      error = "point_step: " + std::to_string(msg.point_step) + " bytes, too short for field '" + names[k] + "'";
      return false;
    }
  if (msg.is_bigendian)
  {
    error = "is_bigendian: true; only this machine's (little-endian) byte order is read";
    return false;
  }
  const std::size_t count = static_cast<std::size_t>(msg.width) * msg.height;
  if (msg.row_step < static_cast<std::size_t>(msg.width) * msg.point_step ||
      msg.data.size() < static_cast<std::size_t>(msg.row_step) * msg.height)
  {
    error = "data: " + std::to_string(msg.data.size()) + " bytes, less than height x row_step for " +
            std::to_string(count) + " points";
    return false;
  }
  points.reserve(count);
  for (std::size_t row = 0; row < msg.height; ++row)
    for (std::size_t column = 0; column < msg.width; ++column)
    {
      const std::uint8_t* point = &msg.data[row * msg.row_step + column * msg.point_step];
      float xyz[3];
      for (int k = 0; k < 3; ++k)
        std::memcpy(&xyz[k], point + offset[k], sizeof(float));
      points.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
  return true;
}

bool lookupRootTransform(const tf2_ros::Buffer& buffer, const std::string& root, const std::string& frame,
                         const ros::Time& stamp, double tolerance, Eigen::Isometry3d& transform, std::string& error)
{
  try
  {
    if (buffer.canTransform(root, frame, stamp))
    {
      transform = tf2::transformToEigen(buffer.lookupTransform(root, frame, stamp));
      return true;
    }
    const geometry_msgs::TransformStamped latest = buffer.lookupTransform(root, frame, ros::Time(0));
    // Static transforms have stamp 0: they hold at every time.
    if (latest.header.stamp.isZero() || std::abs((stamp - latest.header.stamp).toSec()) <= tolerance)
    {
      transform = tf2::transformToEigen(latest);
      return true;
    }
    error = "tf: the latest transform from '" + frame + "' to '" + root + "' is " +
            formatNumber(std::abs((stamp - latest.header.stamp).toSec())) + " s from the stamp, more than " +
            "obstacles.transform_tolerance " + formatNumber(tolerance) + " s";
  }
  catch (const tf2::TransformException& e)
  {
    error = "tf: no transform from '" + frame + "' to '" + root + "': " + e.what();
  }
  return false;
}

}  // namespace self_collision_avoidance
