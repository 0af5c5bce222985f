/// @file
/// One tf2 buffer and listener per process, for the nodelets that transform targets (the collision
/// avoidance and the motion control). Each tf2_ros::TransformListener subscribes to /tf and
/// /tf_static with a thread of its own, so two in one manager took every transform twice and woke
/// two threads for it (docs/performance.md).
#pragma once

#include <ros/node_handle.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <string>

namespace self_collision_avoidance
{
/// The process's tf2 buffer and the listener that fills it.
class SharedTfBuffer
{
public:
  /// The process's buffer, listening through `nh` when this call makes it (the first holder's node
  /// handle: a remapping of /tf applies when all the process's nodelets share it, as in the launch
  /// files; a holder whose `nh` resolves /tf or /tf_static elsewhere gets a warning). Thread-safe;
  /// it stops listening when the last holder lets go.
  static std::shared_ptr<SharedTfBuffer> acquire(const ros::NodeHandle& nh);

  SharedTfBuffer(const SharedTfBuffer&) = delete;
  SharedTfBuffer& operator=(const SharedTfBuffer&) = delete;

  /// Thread-safe (tf2::BufferCore locks), for any number of readers.
  const tf2_ros::Buffer& buffer() const { return buffer_; }

private:
  explicit SharedTfBuffer(const ros::NodeHandle& nh);

  std::string tf_topic_;         // /tf and /tf_static as the listener's node handle resolves them
  std::string tf_static_topic_;
  tf2_ros::Buffer buffer_;
  tf2_ros::TransformListener listener_;  // after buffer_: it fills it
};

}  // namespace self_collision_avoidance
