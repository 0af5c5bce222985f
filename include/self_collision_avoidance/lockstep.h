/// @file
/// Lockstep simulation: simulated time advances by one control period only once the
/// pipeline has computed the command for the current step, so that experiments run as fast as
/// the pipeline computes, and give the same results as real time at the control rate (up to the
/// one-cycle pipeline delay, which lockstep removes). ROS-free: stamps are integer nanoseconds.
///
/// The protocol, per step k at simulated time t_k = start + k * period:
///   simulator:      publishes /clock = t_k and joint_states stamped t_k (LockstepClock::now()),
///                   then waits for the joint_command stamped t_k (LockstepClock::offer());
///                   no such command within the wall-clock grace: it re-publishes /clock and
///                   the joint states of t_k (a message lost, or a pipeline not up yet) and
///                   warns; with the command: integrates over one period and advances
///                   (advance()).
///   self distance,
///   avoidance:      one cycle per joint state, outputs stamped with its stamp; an input that
///                   repeats the stamp of their last cycle (the re-publish) is answered with
///                   that cycle's outputs again (a repeated stamp is refused outside lockstep):
///                   whichever message was lost, the re-publish completes the step.
///   motion control: runs its control cycle (the same code as on its real-time timer) once the
///                   joint state, the joint center and the task intervals of the same stamp have
///                   arrived (LockstepTrigger), and stamps the command with it. A joint state of
///                   a stamp it has already stepped (a re-publish) re-sends the last command.
#pragma once

#include <cstdint>

namespace self_collision_avoidance
{
/// The simulator's side: the current step and whether its command has arrived.
class LockstepClock
{
public:
  /// start_ns > 0 (a zero ros::Time means "no time yet"), period_ns > 0; throws
  /// std::invalid_argument otherwise.
  LockstepClock(std::int64_t start_ns, std::int64_t period_ns);

  std::int64_t now() const { return now_; }           ///< t_k, ns
  std::int64_t period() const { return period_; }     ///< ns
  std::int64_t steps() const { return steps_; }       ///< k
  /// A command stamped `stamp_ns` arrived: true if it is the one of the current step (the first
  /// one only; later duplicates and stale stamps give false).
  bool offer(std::int64_t stamp_ns);
  bool commandArrived() const { return arrived_; }
  /// To the next step (after the command of this one was integrated).
  void advance();

private:
  std::int64_t now_;
  std::int64_t period_;
  std::int64_t steps_ = 0;
  bool arrived_ = false;
};

/// The motion control's side: when all inputs of one stamp are there.
class LockstepTrigger
{
public:
  enum class Action
  {
    Wait,     ///< an input of the stamp is still missing (or the stamp is older than the last step)
    Step,     ///< run the control cycle for stamp(): all inputs of that stamp are there
    Resend    ///< the joint state of the stamp already stepped came again: re-send its command
  };

  /// Each returns what to do now. Stamps in ns; an input whose stamp is not newer than the last
  /// stepped one does not count toward a new step.
  Action jointState(std::int64_t stamp_ns);
  Action jointCenter(std::int64_t stamp_ns);
  Action taskIntervals(std::int64_t stamp_ns);

  std::int64_t stamp() const { return joint_state_; }  ///< of the joint state last seen
  std::int64_t lastStepped() const { return stepped_; }

private:
  Action check();

  std::int64_t joint_state_ = -1;
  std::int64_t joint_center_ = -1;
  std::int64_t task_intervals_ = -1;
  std::int64_t stepped_ = -1;
};

}  // namespace self_collision_avoidance
