/// @file
/// The distance zones of the paper (Section III and V): warning (coarse -> fine model), yellow
/// (collision avoidance active) and red (emergency stop).
#pragma once

#include <cstdint>

namespace self_collision_avoidance
{
/// Values equal the constants of msg/SelfDistance.msg (FREE=0 WARNING=1 YELLOW=2 RED=3).
enum class Zone : std::uint8_t
{
  Free = 0,
  Warning = 1,
  Yellow = 2,
  Red = 3
};

/// Zone distances in metres; valid when 0 < red < yellow <= warning (checked by the loader).
struct Zones
{
  double warning_zone;  ///< paper: 0.100 m
  double yellow_zone;   ///< paper: 0.050 m (d_yz of eq. 5)
  double red_zone;      ///< paper: 0.003 m

  /// The zone of a pair at `distance` (m); a distance <= 0 (contact, penetration) is red, and so
  /// is a distance that is not a number: an unknown distance is never free.
  Zone classify(double distance) const
  {
    if (!(distance >= red_zone))
      return Zone::Red;
    if (distance < yellow_zone)
      return Zone::Yellow;
    if (distance < warning_zone)
      return Zone::Warning;
    return Zone::Free;
  }
};

const char* zoneName(Zone zone);

}  // namespace self_collision_avoidance
