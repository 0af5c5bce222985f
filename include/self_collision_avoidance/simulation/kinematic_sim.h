/// @file
/// Kinematic simulation of the robot (DESIGN: "integrates joint_command and publishes
/// joint_states ... so that the whole system runs without hardware"). ROS-free.
///
/// Model: a first-order, exact position servo per DOF. Each step over dt moves q toward the last
/// commanded position, clamped into the URDF position limits, by at most velocity limit * dt:
/// a command that respects the limits (as MotionController's always does) is reached exactly in
/// one step; anything else is clamped, so the simulated joints never leave their limits whatever
/// is commanded. The commanded velocity is not integrated: position commands are idempotent, so a
/// command that is received twice, or a step that runs twice per command, moves nothing extra.
///
/// The joints hold (the current position becomes the goal) when the emergency stop is set, when
/// no command has arrived yet, and when the last command is older than command_timeout.
/// The walking DOFs are ordinary joints here: the base pose reaches tf through
/// robot_state_publisher (the URDF's root is the world-fixed odom frame).
#pragma once

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/kinematics.h>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

namespace self_collision_avoidance
{
/// YAML section simulation (config/humanoid.yaml).
struct KinematicSimConfig
{
  double rate = 1000.0;           ///< Hz: integration and joint_states publishing
  double command_timeout = 0.1;   ///< s: older commands are not followed (hold)
  double lockstep_grace = 0.5;    ///< s, wall clock: lockstep mode (lockstep.h) re-publishes the
                                  ///< joint states when no command came within this long
};

/// Throws ConfigError naming the entry (e.g. "simulation.rate: must be > 0, got 0").
KinematicSimConfig parseKinematicSimConfig(const YAML::Node& node, const std::string& path);

/// A posture from a map {dof_name: value, ...}: DOFs not named keep `defaults`. Throws ConfigError
/// naming the entry for an unknown DOF, a value that is not a finite number or is outside the
/// joint limits. An undefined or null node gives `defaults`.
Eigen::VectorXd parsePosture(const YAML::Node& node, const KinematicModel& model,
                             const Eigen::VectorXd& defaults, const std::string& path);

enum class SimStatus
{
  NoCommand,        ///< holding: nothing commanded yet
  Following,        ///< following the last command
  CommandTimedOut,  ///< holding: the last command is older than command_timeout
  EmergencyStop     ///< holding until released
};

const char* simStatusName(SimStatus status);

/// The robot without hardware: integrates joint commands into joint states within the URDF limits.
class KinematicSim
{
public:
  /// initial: dofCount() positions inside the limits (throws std::invalid_argument otherwise).
  KinematicSim(std::shared_ptr<const KinematicModel> model, const KinematicSimConfig& config,
               const Eigen::VectorXd& initial);

  /// A joint command received at `time` (s, the clock step() uses). Refused (false, `error` set,
  /// the previous command kept) if it has the wrong size or a non-finite entry.
  bool setCommand(const Eigen::VectorXd& position, double time, std::string& error);
  void setEmergencyStop(bool stop) { emergency_stop_ = stop; }
  bool emergencyStop() const { return emergency_stop_; }

  /// Advances the simulation to `time` (s). The first call only starts the clock; a time that does
  /// not advance moves nothing. No allocation.
  void step(double time);

  const Eigen::VectorXd& positions() const { return q_; }
  const Eigen::VectorXd& velocities() const { return qdot_; }  ///< of the last step
  SimStatus status() const { return status_; }
  const KinematicSimConfig& config() const { return config_; }

private:
  std::shared_ptr<const KinematicModel> model_;
  KinematicSimConfig config_;
  Eigen::VectorXd lower_, upper_, velocity_limit_;
  Eigen::VectorXd q_, qdot_;
  Eigen::VectorXd command_;  // clamped into the position limits
  bool have_command_ = false;
  double command_time_ = 0.0;
  bool emergency_stop_ = false;
  bool clock_started_ = false;
  double time_ = 0.0;
  SimStatus status_ = SimStatus::NoCommand;
};

}  // namespace self_collision_avoidance
