// The FCL side of ObstacleCloud (obstacles.h), shared by obstacles.cpp and self_distance.cpp only.
#pragma once

#include <self_collision_avoidance/obstacles.h>

#include <octomap/OcTree.h>

#include <memory>

namespace self_collision_avoidance
{
struct ObstacleCloud::Impl
{
  std::shared_ptr<const octomap::OcTree> octomap;  // root frame, every leaf at the resolution
  bool empty = true;                   // no occupied voxel: nothing to check
};
}  // namespace self_collision_avoidance
