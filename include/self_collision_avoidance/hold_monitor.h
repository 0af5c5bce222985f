// Whether the motion control may move, or must hold (issue 8, "robustness and safety"). ROS-free;
// the motion control nodelet feeds it times in s (ROS time: simulated time in lockstep) and
// holds (MotionController::hold()) while update() says so:
//
//   JointStates  no joint state arrived for longer than motion_control.joint_state_timeout
//                (by arrival time): there is nothing measured to control from.
//   Guard        the guard is required (~require_guard, default true) and the newest avoidance
//                output, the older of the newest task_intervals and the newest joint_center,
//                was computed from a joint state stamped more than motion_control.guard_timeout
//                before now, or no avoidance output arrived yet: the controller must not move
//                without a working self-collision guard.
//
// Joint states come first: without them there is nothing to guard. The avoidance stamps its
// outputs with the stamp of the joint state it computed them from (self_distance carries it
// through), so the age of the guard is the age of the measurement it is based on.
#pragma once

#include <cstdint>

namespace self_collision_avoidance
{
enum class HoldCause : std::uint8_t
{
  None = 0,         // may move
  JointStates = 1,  // joint states stale
  Guard = 2         // avoidance outputs stale or missing
};

const char* holdCauseName(HoldCause cause);

// The avoidance outputs the guard watches.
enum class GuardOutput : std::uint8_t
{
  TaskIntervals = 0,
  JointCenter = 1
};

struct HoldState
{
  HoldCause cause = HoldCause::None;
  HoldCause previous = HoldCause::None;  // the cause of the update() before
  double age = 0.0;      // s, of what is stale (infinity: never arrived); 0 when not holding
  double timeout = 0.0;  // s, its timeout; 0 when not holding
  bool changed() const { return cause != previous; }
};

class HoldMonitor
{
public:
  // Timeouts in s, > 0 (the nodelet validates them from the config).
  HoldMonitor(double joint_state_timeout, double guard_timeout, bool require_guard);

  // A valid joint state arrived at `time`.
  void jointStateArrived(double time);
  // An avoidance output computed from the joint state stamped `stamp` arrived. An older stamp
  // than one seen before does not make the guard younger.
  void guardOutputArrived(GuardOutput output, double stamp);
  // Forget every arrival (e.g. after the clock jumped back).
  void reset();

  // The decision at `now`, remembered; state().previous is the cause of the last update().
  const HoldState& update(double now);
  // The decision at `now` without remembering it (previous: the cause of the last update()).
  HoldState evaluate(double now) const;
  const HoldState& state() const { return state_; }

  bool haveJointState() const { return have_joint_state_; }
  bool requireGuard() const { return require_guard_; }
  double jointStateTimeout() const { return joint_state_timeout_; }
  double guardTimeout() const { return guard_timeout_; }
  // s since the stamp of the newest complete avoidance output (infinity: none yet).
  double guardAge(double now) const;

private:
  double joint_state_timeout_;
  double guard_timeout_;
  bool require_guard_;
  bool have_joint_state_ = false;
  double joint_state_time_ = 0.0;
  bool have_output_[2] = {false, false};
  double output_stamp_[2] = {0.0, 0.0};
  HoldState state_;
};

}  // namespace self_collision_avoidance
