/// @file
/// The collision avoidance's run-time parameters in one table: each row names an entry of the
/// robot YAML's collision_avoidance section, its member of CollisionAvoidanceParams and, where
/// it is reconfigurable, its member of the dynamic_reconfigure config (cfg/CollisionAvoidance.cfg).
/// The table reads the private overrides, fills the reconfigure server's initial values, and maps
/// a reconfigure request back: a new parameter is one row. The core validates the values
/// (validateCollisionAvoidanceParams, CollisionAvoidance::setParams).
#pragma once

#include <self_collision_avoidance/CollisionAvoidanceConfig.h>
#include <self_collision_avoidance/collision_avoidance.h>

#include <ros/node_handle.h>

#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// Every private parameter present in `pnh` overrides its entry of `params` (e.g.
/// ~enabled:=false); throws ConfigError naming the parameter when a choice is not one of its
/// names. The start-up entries (marker_rate, red_zone_stop) are read here too, and only here.
void readAvoidanceOverrides(const ros::NodeHandle& pnh, CollisionAvoidanceParams& params);

/// The reconfigurable values of `params` into `config`; the rest of `config` stays.
void toReconfigureConfig(const CollisionAvoidanceParams& params, CollisionAvoidanceConfig& config);

/// The reconfigurable values of `config` into `params`; the start-up entries stay. Throws
/// ConfigError naming the parameter when a choice is not one of its names.
void fromReconfigureConfig(const CollisionAvoidanceConfig& config, CollisionAvoidanceParams& params);

/// The names of the rows, reconfigurable or not (for tests and documentation).
std::vector<std::string> avoidanceParameterNames(bool reconfigurable_only);

}  // namespace self_collision_avoidance
