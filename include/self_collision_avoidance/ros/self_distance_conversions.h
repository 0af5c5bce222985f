/// @file
/// Self distance core results <-> messages (msg/SelfDistance.msg, msg/SegmentPairDistance.msg).
#pragma once

#include <self_collision_avoidance/SegmentPairDistance.h>
#include <self_collision_avoidance/SelfDistance.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/self_distance.h>

#include <cstddef>
#include <string>

namespace self_collision_avoidance
{
/// One pair: link names from the model (a robot-obstacle pair: link_b the obstacle's id from
/// `result`), points in the root frame and in the link frames.
void toSegmentPairDistanceMsg(const KinematicModel& model, const SelfDistanceResult& result, const PairDistance& pair,
                              SegmentPairDistance& msg);

/// Everything of `result` (minimum, obstacle_minimum, zone and the pair that sets it, pairs inside
/// the warning zones, evaluation counts); the caller sets header, joint_state and obstacle_hold. With no checked pair, min_distance is +inf and the link
/// names are empty.
void toSelfDistanceMsg(const KinematicModel& model, const SelfDistanceResult& result, SelfDistance& msg);

/// The message back to the core result the collision avoidance steps on. `result` must come from
/// SelfDistanceCalculator::makeResult() (or have `max_pairs` + `max_obstacle_pairs` reserved);
/// nothing is allocated while the message has at most that many pairs (and obstacle ids that
/// fit their strings' small-string storage). Refuses (false, `error` naming the field) an
/// unknown link, more pairs than the model has (`max_pairs`), an unknown layer or zone, a
/// minimum that names no pair while the model has pairs, and a min_distance that is not that of
/// `minimum` or `obstacle_minimum`, a robot-obstacle pair named as a self pair or without its
/// obstacle's id. Values are copied as they are: their finiteness is
/// the core's check (CollisionAvoidance::step refuses and holds).
bool fromSelfDistanceMsg(const KinematicModel& model, const SelfDistance& msg, std::size_t max_pairs,
                         std::size_t max_obstacle_pairs, SelfDistanceResult& result, std::string& error);

}  // namespace self_collision_avoidance
