#include <self_collision_avoidance/ros/shared_tf.h>

#include <self_collision_avoidance/ros/process_shared.h>

#include <ros/console.h>

namespace self_collision_avoidance
{
SharedTfBuffer::SharedTfBuffer(const ros::NodeHandle& nh)
  : tf_topic_(nh.resolveName("/tf")), tf_static_topic_(nh.resolveName("/tf_static")), listener_(buffer_, nh)
{
}

std::shared_ptr<SharedTfBuffer> SharedTfBuffer::acquire(const ros::NodeHandle& nh)
{
  std::shared_ptr<SharedTfBuffer> shared =
      processShared<SharedTfBuffer>([&nh] { return std::shared_ptr<SharedTfBuffer>(new SharedTfBuffer(nh)); });
  // One listener serves the process: a node handle that remaps the transforms elsewhere is not
  // heard, so say so rather than transform with the wrong tree.
  if (nh.resolveName("/tf") != shared->tf_topic_ || nh.resolveName("/tf_static") != shared->tf_static_topic_)
    ROS_WARN_STREAM("SharedTfBuffer: " << nh.getNamespace() << " remaps the transforms to " << nh.resolveName("/tf")
                                       << " and " << nh.resolveName("/tf_static") << ", but the process's listener reads "
                                       << shared->tf_topic_ << " and " << shared->tf_static_topic_
                                       << " (remap /tf for the whole manager, not per nodelet)");
  return shared;
}

}  // namespace self_collision_avoidance
