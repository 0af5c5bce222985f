/// @file
/// Which messages were published in this process: the evidence for zero-copy transport in a
/// nodelet manager. While installed (install(), by LatencyProbeNodelet) the nodelets' publish
/// hook (ros/publish_hook.h) notes each message just before it is published; a subscriber in
/// the same process (the probe) asks whether the message it received is one of them. The
/// check is by shared_ptr ownership (the control block), not by address alone, so a copy that
/// happens to reuse a freed address never counts. A process that published nothing on a topic
/// (e.g. a subscriber in another process, reached over TCPROS) always gets false.
/// Cost per published message while installed: one short mutex-guarded store of a weak_ptr;
/// none otherwise (the benchmark library is not linked into the production nodelets).
#pragma once

#include <boost/shared_ptr.hpp>
#include <boost/weak_ptr.hpp>

#include <string>

namespace self_collision_avoidance
{
namespace publish_registry
{
void note(const std::string& topic, const boost::weak_ptr<const void>& message);
/// Makes the nodelets' publish hook note every message here (uninstall(): stop).
void install();
void uninstall();
bool contains(const std::string& topic, const boost::shared_ptr<const void>& message);

template <class M>
void notePublished(const std::string& topic, const boost::shared_ptr<const M>& message)
{
  note(topic, boost::weak_ptr<const void>(boost::shared_ptr<const void>(message)));
}

template <class M>
bool publishedInThisProcess(const std::string& topic, const boost::shared_ptr<const M>& message)
{
  return contains(topic, boost::shared_ptr<const void>(message));
}
}  // namespace publish_registry
}  // namespace self_collision_avoidance
