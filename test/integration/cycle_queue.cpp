// rostest of the cycle queue (include/self_collision_avoidance/ros/cycle_queue.h): one queue and
// one thread per process, shared by its holders and stopped with the last; a chain of in-process
// messages on it (as joint_states → self_distance → joint_command) runs on that one thread; the
// private parameter that chooses it is validated. The pipeline runs on it in every pipeline
// rostest (the default) and off it in cycle_thread_off.test; cycle_source.cpp's CycleThread test
// checks which thread the cycle runs on. The process's shared tf buffer
// (include/self_collision_avoidance/ros/shared_tf.h) is held the same way.
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/ros/cycle_queue.h>
#include <self_collision_avoidance/ros/shared_tf.h>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/Int32.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace sca = self_collision_avoidance;

namespace
{
constexpr double kTimeout = 10.0;  // s: waiting for a delivery that takes microseconds

TEST(CycleQueue, HoldersShareOneQueueUntilTheLastLetsGo)
{
  std::shared_ptr<sca::CycleQueue> a = sca::CycleQueue::acquire();
  std::shared_ptr<sca::CycleQueue> b = sca::CycleQueue::acquire();
  ASSERT_TRUE(a);
  EXPECT_EQ(a.get(), b.get());
  std::weak_ptr<sca::CycleQueue> gone = a;
  a.reset();
  EXPECT_FALSE(gone.expired()) << "released while a holder is left";
  b.reset();
  EXPECT_TRUE(gone.expired()) << "kept after the last holder let go";
  EXPECT_TRUE(sca::CycleQueue::acquire()) << "a new one after the last let go";
}

TEST(CycleQueue, AChainOfMessagesRunsOnTheQueuesOneThread)
{
  std::shared_ptr<sca::CycleQueue> queue = sca::CycleQueue::acquire();
  ros::NodeHandle nh;
  ros::NodeHandle cycle = sca::cycleHandle(nh, queue);
  ros::Publisher first = nh.advertise<std_msgs::Int32>("cycle_queue_first", 10);
  ros::Publisher second = nh.advertise<std_msgs::Int32>("cycle_queue_second", 10);
  std::mutex mutex;
  std::condition_variable done;
  std::vector<std::thread::id> threads;  // of the first and the second callback, in turn
  std::vector<int> values;
  ros::Subscriber relay = cycle.subscribe<std_msgs::Int32>(
      "cycle_queue_first", 10, [&](const std_msgs::Int32::ConstPtr& m) {
        {
          std::lock_guard<std::mutex> lock(mutex);
          threads.push_back(std::this_thread::get_id());
        }
        std_msgs::Int32Ptr next(new std_msgs::Int32);
        next->data = m->data + 1;
        second.publish(std_msgs::Int32ConstPtr(next));  // in-process: onto the same queue
      });
  ros::Subscriber sink = cycle.subscribe<std_msgs::Int32>(
      "cycle_queue_second", 10, [&](const std_msgs::Int32::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        threads.push_back(std::this_thread::get_id());
        values.push_back(m->data);
        done.notify_all();
      });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kTimeout);
  while ((first.getNumSubscribers() == 0 || second.getNumSubscribers() == 0) && ros::WallTime::now() < deadline)
    ros::WallDuration(0.01).sleep();
  const int kMessages = 20;
  for (int i = 0; i < kMessages; ++i)
  {
    std_msgs::Int32Ptr m(new std_msgs::Int32);
    m->data = 10 * i;
    first.publish(std_msgs::Int32ConstPtr(m));
    ros::WallDuration(0.002).sleep();
  }
  std::unique_lock<std::mutex> lock(mutex);
  ASSERT_TRUE(done.wait_for(lock, std::chrono::duration<double>(kTimeout),
                            [&] { return values.size() == static_cast<std::size_t>(kMessages); }))
      << values.size() << " of " << kMessages << " delivered";
  ASSERT_EQ(threads.size(), 2u * kMessages);
  for (const std::thread::id& id : threads)
  {
    EXPECT_EQ(id, threads.front()) << "a callback of the chain ran on another thread";
    EXPECT_NE(id, std::this_thread::get_id()) << "ran on the publishing thread, not the queue's";
  }
  for (int i = 0; i < kMessages; ++i)
    EXPECT_EQ(values[static_cast<std::size_t>(i)], 10 * i + 1);
}

TEST(CycleQueue, ItsParameterIsABoolNamedInTheError)
{
  ros::NodeHandle pnh("~");
  pnh.deleteParam("cycle_thread");
  EXPECT_TRUE(sca::acquireCycleQueue(pnh, "cycle_thread")) << "default: on";
  pnh.setParam("cycle_thread", false);
  EXPECT_FALSE(sca::acquireCycleQueue(pnh, "cycle_thread"));
  pnh.setParam("cycle_thread", true);
  EXPECT_TRUE(sca::acquireCycleQueue(pnh, "cycle_thread"));
  pnh.setParam("cycle_thread", std::string("yes"));
  try
  {
    sca::acquireCycleQueue(pnh, "cycle_thread");
    ADD_FAILURE() << "'yes' accepted";
  }
  catch (const sca::ConfigError& e)
  {
    EXPECT_NE(std::string(e.what()).find(pnh.resolveName("cycle_thread")), std::string::npos) << e.what();
  }
  pnh.setParam("cycle_thread", 1);
  EXPECT_THROW(sca::acquireCycleQueue(pnh, "cycle_thread"), sca::ConfigError);
}

TEST(SharedTfBuffer, HoldersShareOneBufferThatListens)
{
  ros::NodeHandle nh;
  std::shared_ptr<sca::SharedTfBuffer> a = sca::SharedTfBuffer::acquire(nh);
  std::shared_ptr<sca::SharedTfBuffer> b = sca::SharedTfBuffer::acquire(nh);
  ASSERT_TRUE(a);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(&a->buffer(), &b->buffer());

  tf2_ros::StaticTransformBroadcaster broadcaster;
  geometry_msgs::TransformStamped transform;
  transform.header.stamp = ros::Time::now();
  transform.header.frame_id = "shared_tf_parent";
  transform.child_frame_id = "shared_tf_child";
  transform.transform.translation.x = 0.25;
  transform.transform.rotation.w = 1.0;
  broadcaster.sendTransform(transform);
  std::string error;
  ASSERT_TRUE(b->buffer().canTransform("shared_tf_parent", "shared_tf_child", ros::Time(0),
                                       ros::Duration(kTimeout), &error))
      << error;
  EXPECT_DOUBLE_EQ(a->buffer().lookupTransform("shared_tf_parent", "shared_tf_child", ros::Time(0))
                       .transform.translation.x,
                   0.25);

  std::weak_ptr<sca::SharedTfBuffer> gone = a;
  a.reset();
  EXPECT_FALSE(gone.expired()) << "released while a holder is left";
  b.reset();
  EXPECT_TRUE(gone.expired()) << "kept after the last holder let go";
  std::shared_ptr<sca::SharedTfBuffer> again = sca::SharedTfBuffer::acquire(nh);
  ASSERT_TRUE(again) << "a new one after the last let go";
  EXPECT_TRUE(again->buffer().canTransform("shared_tf_parent", "shared_tf_child", ros::Time(0),
                                           ros::Duration(kTimeout), &error))
      << "the new buffer does not listen: " << error;
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "cycle_queue_test");
  ros::NodeHandle nh;  // starts the node (the publishers need it)
  return RUN_ALL_TESTS();
}
