/// @file
/// One callback queue for the control cycle of every pipeline nodelet in a process, served by one
/// thread of its own. The cycle is a chain of in-process messages (joint_states → self_distance →
/// task_intervals and joint_center → joint_command); on the nodelet manager's queues each link of
/// it wakes two threads, the manager's queue thread and then a worker. On this queue the message a
/// callback publishes to another nodelet is taken by the same thread, after the callbacks queued
/// before it, without a wake-up (docs/performance.md). Each nodelet still guards its own state with its own mutex, so
/// its other callbacks (timers, services, targets) may stay on the manager's threads.
#pragma once

#include <ros/callback_queue.h>
#include <ros/node_handle.h>
#include <ros/spinner.h>

#include <memory>
#include <string>

namespace self_collision_avoidance
{
/// The name of the cycle queue's thread (/proc/PID/task/TID/comm).
constexpr const char* kCycleThreadName = "sca_cycle";

/// The process's cycle queue and its thread.
class CycleQueue
{
public:
  /// The process's queue: its thread starts with the first holder and stops when the last one
  /// lets go. The thread inherits the scheduling policy and CPU affinity of the thread that
  /// started it (the manager's, set by scripts/realtime_exec).
  static std::shared_ptr<CycleQueue> acquire();

  ~CycleQueue();
  CycleQueue(const CycleQueue&) = delete;
  CycleQueue& operator=(const CycleQueue&) = delete;

  ros::CallbackQueue* queue() { return &queue_; }

private:
  CycleQueue();

  ros::CallbackQueue queue_;
  ros::AsyncSpinner spinner_;
};

/// The private parameter `name` (e.g. ~cycle_thread), a bool, default true: the process's cycle
/// queue when true, nullptr (the manager's queues) when false. Throws ConfigError naming the
/// parameter when it is not a bool.
std::shared_ptr<CycleQueue> acquireCycleQueue(const ros::NodeHandle& pnh, const std::string& name);

/// `nh` with its callbacks on `queue`; `nh` as it is when `queue` is null.
ros::NodeHandle cycleHandle(const ros::NodeHandle& nh, const std::shared_ptr<CycleQueue>& queue);

}  // namespace self_collision_avoidance
