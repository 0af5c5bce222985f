/// @file
/// Whether the motion control may move, or must hold. ROS-free; the motion control nodelet feeds
/// it times in s (ROS time: simulated time in lockstep) and holds (MotionController::hold())
/// while update() says so:
///
///   JointStates  no joint state arrived for longer than motion_control.joint_state_timeout
///                (by arrival time): there is nothing measured to control from.
///   Guard        the guard is required (~require_guard, default true) and either no avoidance
///                output (task_intervals and joint_center) arrived yet, or none arrived for
///                longer than motion_control.guard_timeout (by arrival time), or the newest one
///                was computed from a joint state stamped more than guard_timeout before now:
///                the controller must not move without a working self-collision guard.
///   ClockSkew    the outputs arrive, but stamped more than guard_timeout in the future (such an
///                output is not accepted, and holds while it is the newest arrival), or in the
///                past while the joint states themselves arrive stamped that far from this
///                host's clock: the clocks of two hosts differ (the joint states are stamped by
///                the driver's clock, judged here by this one), or the joint states are delayed
///                by that much. Holding is the safe answer; HoldState::skew says by how much.
///
/// Joint states come first: without them there is nothing to guard. The avoidance stamps its
/// outputs with the stamp of the joint state it computed them from (self_distance carries it
/// through), so the age of the guard is the age of the measurement it is based on. Arrival times
/// make a stopped avoidance visible whatever its stamps say (a stamp from the future would
/// otherwise keep the guard fresh until the clock caught up with it).
#pragma once

#include <cstdint>

namespace self_collision_avoidance
{
enum class HoldCause : std::uint8_t
{
  None = 0,         ///< may move
  JointStates = 1,  ///< joint states stale
  Guard = 2,        ///< avoidance outputs stale or missing
  ClockSkew = 3     ///< avoidance outputs arrive, but their stamps are off this host's clock
};

const char* holdCauseName(HoldCause cause);

/// The avoidance outputs the guard watches.
enum class GuardOutput : std::uint8_t
{
  TaskIntervals = 0,
  JointCenter = 1
};

/// The hold decision of one control cycle: its cause, the cause before, and the age, timeout and skew behind
/// it.
struct HoldState
{
  HoldCause cause = HoldCause::None;
  HoldCause previous = HoldCause::None;  ///< the cause of the update() before
  double age = 0.0;      ///< s, of what is stale (infinity: never arrived); 0 when not holding
  double timeout = 0.0;  ///< s, its timeout; 0 when not holding
  double skew = 0.0;     ///< s, ClockSkew: stamps minus this host's clock (> 0: in the future)
  bool changed() const { return cause != previous; }
};

/// Decides when the motion control holds: stale joint states, a stale or missing avoidance output (the
/// guard), clock skew.
class HoldMonitor
{
public:
  /// Timeouts in s, > 0 (the nodelet validates them from the config).
  HoldMonitor(double joint_state_timeout, double guard_timeout, bool require_guard);

  /// A valid joint state stamped `stamp` arrived at `time` (stamp 0: unstamped, "now").
  void jointStateArrived(double time, double stamp);
  /// An avoidance output computed from the joint state stamped `stamp` arrived at `time`. True:
  /// accepted, the caller applies it. False: not to be applied, because its stamp is older than
  /// one accepted before (out of order), or more than guard_timeout in the future (clock skew:
  /// it holds while it is that output's newest arrival).
  bool guardOutputArrived(GuardOutput output, double stamp, double time);
  /// Forget every arrival (e.g. after the clock jumped back).
  void reset();

  /// The decision at `now`, remembered; state().previous is the cause of the last update().
  const HoldState& update(double now);
  /// The decision at `now` without remembering it (previous: the cause of the last update()).
  HoldState evaluate(double now) const;
  const HoldState& state() const { return state_; }

  bool haveJointState() const { return have_joint_state_; }
  bool requireGuard() const { return require_guard_; }
  double jointStateTimeout() const { return joint_state_timeout_; }
  double guardTimeout() const { return guard_timeout_; }
  /// s since the stamp of the newest complete avoidance output (infinity: none yet).
  double guardAge(double now) const;

private:
  double joint_state_timeout_;
  double guard_timeout_;
  bool require_guard_;
  bool have_joint_state_ = false;
  double joint_state_time_ = 0.0;
  double joint_state_offset_ = 0.0;  // stamp - arrival time of the newest joint state
  bool have_output_[2] = {false, false};
  double output_stamp_[2] = {0.0, 0.0};
  double output_time_[2] = {0.0, 0.0};
  bool have_future_[2] = {false, false};  // an output stamped in the future arrived
  double future_time_[2] = {0.0, 0.0};    // when
  double future_skew_[2] = {0.0, 0.0};    // its stamp - its arrival time
  HoldState state_;
};

}  // namespace self_collision_avoidance
