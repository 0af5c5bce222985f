// Which messages were published in this process: the evidence for zero-copy transport in a
// nodelet manager. A publisher notes each message just before publishing it; a subscriber in the
// same process (LatencyProbeNodelet) asks whether the message it received is one of them. The
// check is by shared_ptr ownership (the control block), not by address alone, so a copy that
// happens to reuse a freed address never counts. A process that published nothing on a topic
// (e.g. a subscriber in another process, reached over TCPROS) always gets false.
// Cost per published message: one short mutex-guarded store of a weak_ptr.
#pragma once

#include <boost/shared_ptr.hpp>
#include <boost/weak_ptr.hpp>

#include <string>

namespace self_collision_avoidance
{
namespace publish_registry
{
void note(const std::string& topic, const boost::weak_ptr<const void>& message);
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
