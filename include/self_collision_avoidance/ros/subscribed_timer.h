/// @file
/// A publisher with a timer that runs only while the topic has subscribers (the markers): the
/// first subscriber starts it, and a tick that finds none stops it. Nobody looking costs no
/// wake-ups at the marker rate (docs/performance.md).
#pragma once

#include <ros/node_handle.h>
#include <ros/publisher.h>
#include <ros/timer.h>

#include <cstdint>
#include <functional>
#include <string>

namespace self_collision_avoidance
{
/// A publisher and the timer that feeds it while it has subscribers.
class SubscribedTimer
{
public:
  SubscribedTimer() = default;
  SubscribedTimer(const SubscribedTimer&) = delete;
  SubscribedTimer& operator=(const SubscribedTimer&) = delete;

  /// Advertises `topic` (message M) on `nh` and calls `tick` every `period` s of ros::Time while
  /// it has subscribers. The connection callback and the ticks run on `nh`'s callback queue,
  /// which must be single-threaded (a nodelet's own): ros::Timer's start and stop are not
  /// thread-safe.
  template <class M>
  void advertise(ros::NodeHandle& nh, const std::string& topic, std::uint32_t queue_size, double period,
                 std::function<void(const ros::Publisher&)> tick)
  {
    tick_ = std::move(tick);
    timer_ = nh.createTimer(
        ros::Duration(period), [this](const ros::TimerEvent&) { onTimer(); }, false, false);
    publisher_ = nh.advertise<M>(topic, queue_size, [this](const ros::SingleSubscriberPublisher&) { timer_.start(); });
    if (publisher_.getNumSubscribers() > 0)  // already there (a topic other publishers share)
      timer_.start();
  }

  /// Before the members the tick uses are destroyed: no tick runs after this returns.
  void shutdown()
  {
    publisher_.shutdown();  // first: no connection callback starts the timer again
    timer_.stop();
  }

private:
  void onTimer()
  {
    if (publisher_.getNumSubscribers() == 0)
    {
      timer_.stop();
      return;
    }
    tick_(publisher_);
  }

  std::function<void(const ros::Publisher&)> tick_;
  ros::Publisher publisher_;
  ros::Timer timer_;
};

}  // namespace self_collision_avoidance
