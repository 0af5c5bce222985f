/// @file
/// TargetListener: the <effector>/target and <effector>/clear_target subscriptions of a nodelet,
/// on a callback queue and thread of their own.
///
/// Why a thread of its own: a target in another tf frame may have to wait (up to tf_timeout) for
/// the transform at its stamp, e.g. a target stamped "now" waits for the next tf message. Waiting
/// on the nodelet manager's worker threads would hold up every callback queued behind it on that
/// worker, among them the 1 kHz joint-state -> self distance -> avoidance -> command chain, and
/// delay it by up to tf_timeout. Here only the targets wait.
///
/// Each target is checked (checkTargetMsg: finite, frame, stamp), transformed into the root frame
/// and handed to `accept` (on the listener's thread: `accept` locks what it touches); a refusal
/// goes to `refuse` with the topic and the reason (the nodelet logs it, throttled). A clear_target
/// goes to `clear`.
#pragma once

#include <self_collision_avoidance/input_checks.h>

#include <Eigen/Core>
#include <geometry_msgs/PointStamped.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <tf2_ros/buffer.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// The <effector>/target and <effector>/clear_target subscriptions of a nodelet, on a thread of their own.
class TargetListener
{
public:
  using Accept = std::function<void(int effector, const Eigen::Vector3d& target_in_root)>;
  using Refuse = std::function<void(const std::string& topic, const std::string& reason)>;
  using Clear = std::function<void(int effector)>;

  /// Subscribes <name>/target and <name>/clear_target in `nh`'s namespace for every effector name
  /// (index = position in `effectors`) and starts the thread. `buffer` must outlive the listener.
  TargetListener(const ros::NodeHandle& nh, const std::vector<std::string>& effectors, const std::string& root_frame,
                 const tf2_ros::Buffer& buffer, double tf_timeout, const InputChecks& checks, Accept accept,
                 Refuse refuse, Clear clear);
  /// Stops the thread first: no callback runs once the destructor returns.
  ~TargetListener();

  TargetListener(const TargetListener&) = delete;
  TargetListener& operator=(const TargetListener&) = delete;

private:
  void targetCallback(int effector, const geometry_msgs::PointStamped::ConstPtr& msg);

  std::vector<std::string> topics_;
  std::string root_frame_;
  const tf2_ros::Buffer& buffer_;
  double tf_timeout_;
  InputChecks checks_;
  Accept accept_;
  Refuse refuse_;
  Clear clear_;
  ros::CallbackQueue queue_;
  std::vector<ros::Subscriber> subscribers_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};

}  // namespace self_collision_avoidance
