#include <self_collision_avoidance/ros/cycle_queue.h>

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/ros/process_shared.h>

#include <boost/make_shared.hpp>
#include <pthread.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace self_collision_avoidance
{
CycleQueue::CycleQueue() : spinner_(1, &queue_)
{
  // The thread's name, for top -H, perf and the rostests: set by its first callback.
  class Name : public ros::CallbackInterface
  {
  public:
    CallResult call() override
    {
      pthread_setname_np(pthread_self(), kCycleThreadName);
      return Success;
    }
  };
  queue_.addCallback(boost::make_shared<Name>());
  spinner_.start();
}

CycleQueue::~CycleQueue()
{
  // Every holder shut its subscriptions down before letting go; stop() joins the thread.
  spinner_.stop();
  queue_.clear();
}

std::shared_ptr<CycleQueue> CycleQueue::acquire()
{
  return processShared<CycleQueue>([] { return std::shared_ptr<CycleQueue>(new CycleQueue); });
}

std::shared_ptr<CycleQueue> acquireCycleQueue(const ros::NodeHandle& pnh, const std::string& name)
{
  XmlRpc::XmlRpcValue value;
  if (pnh.getParam(name, value))
  {
    if (value.getType() != XmlRpc::XmlRpcValue::TypeBoolean)
      throw ConfigError(pnh.resolveName(name) + ": must be true or false, got '" + value.toXml() + "'");
    if (!static_cast<bool>(value))
      return nullptr;
  }
  return CycleQueue::acquire();
}

ros::NodeHandle cycleHandle(const ros::NodeHandle& nh, const std::shared_ptr<CycleQueue>& queue)
{
  ros::NodeHandle handle(nh);
  if (queue)
    handle.setCallbackQueue(queue->queue());
  return handle;
}

}  // namespace self_collision_avoidance
