// Names of the distance zones (paper Section III), as used in logs, markers and messages.
#include <self_collision_avoidance/zones.h>

namespace self_collision_avoidance
{
const char* zoneName(Zone zone)
{
  switch (zone)
  {
    case Zone::Free:
      return "free";
    case Zone::Warning:
      return "warning";
    case Zone::Yellow:
      return "yellow";
    case Zone::Red:
      return "red";
  }
  return "unknown";
}

}  // namespace self_collision_avoidance
