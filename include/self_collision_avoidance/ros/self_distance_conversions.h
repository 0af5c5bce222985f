// Self distance core results -> messages (msg/SelfDistance.msg, msg/SegmentPairDistance.msg).
#pragma once

#include <self_collision_avoidance/SegmentPairDistance.h>
#include <self_collision_avoidance/SelfDistance.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/self_distance.h>

namespace self_collision_avoidance
{
// One pair: link names from the model, points in the root frame and in the link frames.
void toSegmentPairDistanceMsg(const KinematicModel& model, const PairDistance& pair, SegmentPairDistance& msg);

// Everything of `result` (minimum, zone, pairs inside the warning zone, evaluation counts); the
// caller sets header and joint_state. With no checked pair, min_distance is +inf and the link
// names are empty.
void toSelfDistanceMsg(const KinematicModel& model, const SelfDistanceResult& result, SelfDistance& msg);

}  // namespace self_collision_avoidance
