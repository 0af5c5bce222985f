#include <self_collision_avoidance/ros/conversions.h>
#include <self_collision_avoidance/ros/message_checks.h>
#include <self_collision_avoidance/ros/target_listener.h>
#include <self_collision_avoidance/ros/topic_names.h>

#include <boost/function.hpp>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <sstream>
#include <utility>

namespace self_collision_avoidance
{
TargetListener::TargetListener(const ros::NodeHandle& nh, const std::vector<std::string>& effectors,
                               const std::string& root_frame, const tf2_ros::Buffer& buffer, double tf_timeout,
                               const InputChecks& checks, Accept accept, Refuse refuse, Clear clear)
  : root_frame_(root_frame)
  , buffer_(buffer)
  , tf_timeout_(tf_timeout)
  , checks_(checks)
  , accept_(std::move(accept))
  , refuse_(std::move(refuse))
  , clear_(std::move(clear))
{
  ros::NodeHandle own(nh);
  own.setCallbackQueue(&queue_);
  for (std::size_t i = 0; i < effectors.size(); ++i)
  {
    const int e = static_cast<int>(i);
    topics_.push_back(effectors[i] + "/" + names::kTargetSuffix);
    subscribers_.push_back(own.subscribe<geometry_msgs::PointStamped>(
        topics_.back(), 1,
        boost::function<void(const geometry_msgs::PointStamped::ConstPtr&)>(
            [this, e](const geometry_msgs::PointStamped::ConstPtr& m) { targetCallback(e, m); })));
    subscribers_.push_back(own.subscribe<std_msgs::Empty>(
        effectors[i] + "/" + names::kClearTargetSuffix, 1,
        boost::function<void(const std_msgs::Empty::ConstPtr&)>(
            [this, e](const std_msgs::Empty::ConstPtr&) { clear_(e); })));
  }
  spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
  spinner_->start();
}

TargetListener::~TargetListener()
{
  spinner_->stop();
  for (ros::Subscriber& s : subscribers_)
    s.shutdown();
  queue_.clear();
}

void TargetListener::targetCallback(int effector, const geometry_msgs::PointStamped::ConstPtr& msg)
{
  const std::string& topic = topics_[static_cast<std::size_t>(effector)];
  std::string error;
  if (!checkTargetMsg(*msg, checks_, ros::Time::now().toSec(), error))
  {
    refuse_(topic, error + " (root frame '" + root_frame_ + "')");
    return;
  }
  Eigen::Vector3d target = toEigen(msg->point);
  if (msg->header.frame_id != root_frame_)
  {
    geometry_msgs::PointStamped transformed;
    try
    {
      buffer_.transform(*msg, transformed, root_frame_, ros::Duration(tf_timeout_));
    }
    catch (const tf2::TransformException& e)
    {
      std::ostringstream out;
      out << "no transform from '" << msg->header.frame_id << "' to '" << root_frame_ << "' at "
          << msg->header.stamp.toSec() << " within " << tf_timeout_ << " s (" << e.what() << ")";
      refuse_(topic, out.str());
      return;
    }
    target = toEigen(transformed.point);
  }
  accept_(effector, target);
}

}  // namespace self_collision_avoidance
