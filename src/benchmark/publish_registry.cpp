#include <self_collision_avoidance/benchmark/publish_registry.h>
#include <self_collision_avoidance/ros/publish_hook.h>

#include <array>
#include <cstddef>
#include <map>
#include <mutex>

namespace self_collision_avoidance
{
namespace publish_registry
{
namespace
{
// The most recent messages per topic: a subscriber in the same process receives a message long
// before this many newer ones have been published on the topic.
constexpr std::size_t kRecent = 32;

struct Recent
{
  std::array<boost::weak_ptr<const void>, kRecent> messages;
  std::size_t next = 0;
};

struct Registry
{
  std::mutex mutex;
  std::map<std::string, Recent> topics;
};

Registry& registry()
{
  static Registry instance;
  return instance;
}

bool sameOwner(const boost::weak_ptr<const void>& a, const boost::shared_ptr<const void>& b)
{
  return !a.owner_before(b) && !b.owner_before(a);
}
}  // namespace

void note(const std::string& topic, const boost::weak_ptr<const void>& message)
{
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  Recent& recent = r.topics[topic];
  recent.messages[recent.next] = message;
  recent.next = (recent.next + 1) % kRecent;
}

namespace
{
void noteHook(const char* topic, const boost::shared_ptr<const void>& message)
{
  note(topic, boost::weak_ptr<const void>(message));
}
}  // namespace

void install() { publish_hook::install(&noteHook); }

void uninstall() { publish_hook::install(nullptr); }

bool contains(const std::string& topic, const boost::shared_ptr<const void>& message)
{
  if (!message)
    return false;
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = r.topics.find(topic);
  if (it == r.topics.end())
    return false;
  for (const auto& noted : it->second.messages)
    if (sameOwner(noted, message))
      return true;
  return false;
}
}  // namespace publish_registry
}  // namespace self_collision_avoidance
