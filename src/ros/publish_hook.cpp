#include <self_collision_avoidance/ros/publish_hook.h>

#include <atomic>

namespace self_collision_avoidance
{
namespace publish_hook
{
namespace
{
std::atomic<Hook> current{nullptr};
}  // namespace

void install(Hook hook) { current.store(hook, std::memory_order_release); }

Hook installed() { return current.load(std::memory_order_acquire); }
}  // namespace publish_hook
}  // namespace self_collision_avoidance
