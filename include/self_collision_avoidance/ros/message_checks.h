/// @file
/// The input checks of include/self_collision_avoidance/input_checks.h on the messages: what the
/// nodelets' joint_states and <effector>/target callbacks run before anything reaches the core.
#pragma once

#include <self_collision_avoidance/TaskIntervals.h>
#include <self_collision_avoidance/input_checks.h>
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/kinematics.h>

#include <Eigen/Core>
#include <geometry_msgs/PointStamped.h>
#include <sensor_msgs/JointState.h>

#include <memory>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// A JointNameMap for joint_states that also refuses positions outside the limits by more than
/// checks.joint_limit_tolerance.
std::unique_ptr<JointNameMap> makeJointStateMap(const KinematicModel& model, const InputChecks& checks);

/// msg -> q (model order) through `map`: refuses (false, `error` naming the field) a stamp more
/// than checks.max_stamp_offset from `now` (s), an out-of-order or repeated stamp, names and
/// positions of different lengths, a missing or repeated DOF, a non-finite position, a position
/// outside the limits (when `map` checks them). q is unchanged when refused.
bool readJointState(JointNameMap& map, const sensor_msgs::JointState& msg, const InputChecks& checks, double now,
                    Eigen::VectorXd& q, std::string& error);

/// A target as received: refuses a non-finite point, an empty header.frame_id, a stamp more than
/// checks.max_stamp_offset from `now` (s; a zero stamp: the latest transform). The distance check
/// (checkTargetDistance) needs the effector's position and is the caller's.
bool checkTargetMsg(const geometry_msgs::PointStamped& msg, const InputChecks& checks, double now,
                    std::string& error);

/// The avoidance's task_intervals as the motion control receives them: refuses (false, `error`
/// naming the field) a frame other than `root_frame` (empty: the root frame), a stamp more than
/// checks.max_stamp_offset from `now` or zero (an output is stamped with its joint state), an
/// unknown or repeated effector, a missing one (one entry per effector of `effectors`), a
/// non-finite target of an entry with has_target, and an interval that is not finite or not
/// lower <= 0 <= upper. A refused message changes nothing, not even the guard's age.
bool checkTaskIntervalsMsg(const TaskIntervals& msg, const std::vector<std::string>& effectors,
                           const std::string& root_frame, const InputChecks& checks, double now, std::string& error);

/// The avoidance's joint_center: refuses a zero stamp or one more than checks.max_stamp_offset
/// from `now`; the positions are read (and refused) by a JointNameMap.
bool checkJointCenterStamp(const sensor_msgs::JointState& msg, const InputChecks& checks, double now,
                           std::string& error);

}  // namespace self_collision_avoidance
