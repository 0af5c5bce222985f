/// @file
/// A hook on the nodelets' hot publishes (self_distance, joint_center, joint_command), for a
/// benchmark that must see which objects were published in this process (the zero-copy evidence
/// of the latency probe, include/self_collision_avoidance/benchmark/publish_registry.h). Nothing
/// is installed in production: each publish then costs one relaxed atomic load.
#pragma once

#include <boost/shared_ptr.hpp>

namespace self_collision_avoidance
{
namespace publish_hook
{
/// Called with the topic and the message just before it is published.
using Hook = void (*)(const char* topic, const boost::shared_ptr<const void>& message);

/// Installs `hook` (nullptr: none) for every publisher in this process.
void install(Hook hook);
Hook installed();

template <class M>
void published(const char* topic, const boost::shared_ptr<const M>& message)
{
  if (const Hook hook = installed())
    hook(topic, boost::shared_ptr<const void>(message));
}
}  // namespace publish_hook
}  // namespace self_collision_avoidance
