/// @file
/// Collision avoidance (paper Section III.B-C, eqs. 5-10): from the self-distance result, a
/// virtual force on the closest point pair inside the yellow zone (the paper; `pairs: all`: on
/// every pair inside it, their forces summed) shifts the joint center q~ of
/// the motion control's nullspace criterion (eq. 4), and a task interval per effector lets the
/// effector deviate from its target where the joint center wants it (eq. 10). Inside the red zone
/// an emergency stop latches until it is reset.
///
/// ROS-free. step() does not allocate: all storage is made by the constructor.
///
/// ---------------------------------------------------------------------------------------------
/// One cycle (step), for the joint vector q the self distance was computed at:
///
///   p      the closest point vector of the smallest pair (A -> B, paper's p), d = |p|; and of
///            the smallest robot-obstacle pair, under its own zones (B the obstacle: J_B = 0)
///            (`pairs: all`: dx, f and dq below for every pair with d < d_yz, summed)
///   dx     = (d_yz / |p| - 1) p = (d_yz - d) n          (eq. 5; n the unit normal A -> B)
///            written with n it stays finite at contact (|p| -> 0) and under penetration
///            (d <= 0 counts as d = 0): |dx| <= d_yz always.
///   f      = k dx                                        (eq. 6)
///   J_p    = J(point_b on link_b) - J(point_a on link_a), so that J_p qdot = dp/dt
///   dq     = C^-1 J_p^T f                                (eqs. 7-9)
///            dq opens the gap to first order: p^T J_p dq = k (d_yz - d) p^T J_p C^-1 J_p^T n
///            >= 0, the force pushes B along +n and A along -n (unit-tested).
///   q~     = clamp(q + dq) inside the yellow zone, the rest posture outside; low-pass filtered.
///   Per effector with a target, J its 3 x n position Jacobian at q:
///   dH     = dH/dq = W (q - (q + dq)) = -W dq            (eq. 4 around the unfiltered center)
///   J#     = M J^T (J M J^T + lambda^2 I)^-1             (the motion control's: damped, metric
///            M = W_ik^-1, columns of locked DOFs zero, and of the DOFs at a joint limit, which
///            its IK locks there: docs/method.md, departure 14)
///   x_disp = -alpha J#^T dH = alpha (J M J^T + lambda^2 I)^-1 J M W dq    (eq. 10)
///            the sign is the one that lowers H: H(q + J# x_disp) < H(q) (unit-tested). It is
///            where the joint center wants the effector: the task-space part of dq.
///   reach  inside the yellow zone the target may pull the effector by at most approach_distance:
///            with o = target - x (x the effector), `approach_limit: all`: if
///            |o| > approach_distance, x_disp -= o (1 - approach_distance / |o|); `against`: only
///            the part of o against u = x_disp / |x_disp| is limited, if -u.o > approach_distance,
///            x_disp += (-u.o - approach_distance) u; `separate` (shipped default): that, and on
///            its own the part across u, o_c = o - (u.o) u: if |o_c| > approach_distance,
///            x_disp -= o_c (1 - approach_distance / |o_c|) (with x_disp = 0, as `all`). In
///            recovery x_disp -= o: the target is ignored, the effector follows the joint center
///            alone.
///   box    x_disp low-pass filtered; the box lower = min(0, x_disp), upper = max(0, x_disp)
///            per axis (Fig. 3, spannedBox); commanded target = target + x_disp, the box's far
///            corner (commandedTarget(), task_interval.h).
///
/// H is taken around the unfiltered center q + dq rather than the filtered q~ so that the
/// displacement is zero outside the yellow zone: the rest-posture pull of the joint center is the
/// nullspace's business, and mapping it into task space would keep targets outside the yellow
/// zone from being reached exactly (paper Section III requirement 4).
///
/// Equilibrium (paper Fig. 5b). Eq. 3 tracks the commanded target exactly, so the hand settles
/// where target + x_disp is, i.e. where the displacement balances target - hand. Eq. 5 is
/// linear in the penetration, |dx| = d_yz - d, and so is eq. 10 for a given posture:
///     |x_disp| = g (d_yz - d),   g = alpha k |(J M J^T + lambda^2)^-1 J M W C^-1 J_p^T n|,
/// g (dimensionless) set by the gains and the geometry: larger when the hand is the closest segment
/// than for the forearm or the upper arm. A target that would put the pair at d_t < d_yz then
///   - shallow (target within approach_distance of the hand; with `approach_limit: against`:
///     within it against x_disp): the hand settles at
///     d* = (d_t + g d_yz) / (1 + g), penetration (d_yz - d_t) / (1 + g);
///   - deep (further in; the common case for a target inside the body): the target pulls with at
///     most approach_distance, so the hand settles where |x_disp| = approach_distance:
///     penetration approach_distance / g (m), whatever the depth of the target.
/// Meanwhile the nullspace keeps pushing with dq (the center is q + dq) and slowly finds
/// postures that bring the hand closer to its target (seconds to tens of seconds), which is why
/// a target some posture can reach outside the yellow zone is reached in the end (forearm
/// against the body) and an unreachable one settles at a smaller penetration than the bound
/// (unit test ClosedLoopTest: a wrist target inside the thigh/pelvis settles inside the yellow
/// zone, above half its depth, at the edge of the task interval, on a standing robot; with
/// walking the held hand stalls and the robot walks to the target, Fig. 7; without the avoidance
/// the hand enters the red zone). With `all`, inside the yellow zone
/// the hand moves at most about approach_distance / tau_trajectory in any direction, and a deep
/// target's pull into the body, which eq. 10 cancels, takes most of that: a hand held off such a
/// target glides slowly along the body toward it. `separate` keeps the bound against x_disp (the penetration bound above)
/// and gives the pull along the body its own approach_distance. `pairs: all` (shipped default,
/// beyond the paper) adds the forces of every pair inside the yellow zone, so that a second pair
/// closing in while the first is the smallest is pushed before it becomes the smallest (with
/// `smallest` it has no force until then, and when two pairs alternate as the smallest each
/// pushes only part of the time). The random-target experiment in the core mode (docs/method.md) gives
/// the evidence for both.
///
/// Activation band (beyond the paper, activation_band; 0: the paper's step): over the first
/// activation_band of penetration the joint center moves from the rest posture to q + dq and
/// the reach bound comes in, both by the smoothstep s of the penetration (s = 0 at the zone
/// boundary, 1 from activation_band inside): q~ = rest + s (q + dq - rest), x_disp = x_disp,10 +
/// s (x_disp,reach - x_disp,10). Without it both jump at the boundary and a hand there hovers in
/// and out of the zone.
///
/// Modes: Normal; Stopped (red zone: latched, joint center and intervals hold, motion control
/// freezes); Recovery (after a reset inside the yellow zone: targets ignored, the virtual force
/// alone pushes the robot out; ends when the yellow zone is left); Disabled (`enabled: false`,
/// for the comparison experiments: no force, no interval; zones are still reported, and the
/// red-zone stop stays in force unless the start-up entry `red_zone_stop` is false).
///
/// Fail-safe input: a cycle whose joint positions, distances, normals or closest points are not
/// finite, or whose pairs are inconsistent (a pair nearer than the minimum, an unknown link), is
/// refused: the outputs hold, AvoidanceOutput::hold is set (the motion control holds every DOF
/// until a valid cycle) and the reason names the field. A latched stop stays latched.
#pragma once

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/self_distance.h>
#include <self_collision_avoidance/task_interval.h>
#include <self_collision_avoidance/zones.h>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
struct MotionControlConfig;  // motion_control.h

/// Which pairs push (option `pairs`).
enum class PairSelection : std::uint8_t
{
  Smallest = 0,  ///< the paper: the smallest closest point vector p only
  All = 1        ///< beyond the paper: the forces of every pair inside the yellow zone add up
};

/// How the target's pull on an effector inside the yellow zone is limited (approach_distance).
enum class ApproachLimit : std::uint8_t
{
  All = 0,     ///< in every direction: the commanded target is at most approach_distance (plus
               ///< the displacement) from the effector
  Against = 1,  ///< only against the displacement of eq. 10; across it the target pulls freely
  Separate = 2  ///< against the displacement and across it, each by approach_distance on its own:
                ///< the pull into the body does not use up the pull along it
};

/// The YAML / dynamic_reconfigure spelling of the enums ("smallest", "all"; "all", "against",
/// "separate"), and back: false for an unknown name (the caller names the parameter).
const char* pairSelectionName(PairSelection pairs);
bool parsePairSelection(const std::string& name, PairSelection& pairs);
const char* approachLimitName(ApproachLimit limit);
bool parseApproachLimit(const std::string& name, ApproachLimit& limit);
/// Every name the parse functions accept, for an error text: "'smallest' or 'all'",
/// "'all', 'against' or 'separate'" (built from the same lists, so it cannot go stale).
std::string pairSelectionChoices();
std::string approachLimitChoices();

/// Values equal the constants of msg/AvoidanceState.msg.
enum class AvoidanceMode : std::uint8_t
{
  Normal = 0,
  Stopped = 1,
  Recovery = 2,
  Disabled = 3
};

const char* avoidanceModeName(AvoidanceMode mode);

/// The `collision_avoidance:` section of the robot YAML, resolved against the model. Vectors
/// have dofCount() entries in model DOF order.
struct CollisionAvoidanceParams
{
  bool enabled = true;  ///< false: no force, no interval (comparison runs); the stop stays
  /// The red-zone emergency stop. A start-up entry only (never reconfigured): false is for the
  /// avoidance-off comparison runs that count red-zone entries, and the nodelet warns loudly.
  bool red_zone_stop = true;
  PairSelection pairs = PairSelection::Smallest;
  Zones zones{0.100, 0.050, 0.003};  ///< from the robot YAML's `zones:`, m
  /// Of the robot-obstacle pairs: the robot YAML's `obstacles.zones`, default `zones`, m.
  Zones obstacle_zones{0.100, 0.050, 0.003};
  double spring_constant = 0.0;      ///< k of eq. 6, N/m
  /// C of eqs. 8-9 (diagonal), N m/rad (revolute) or N (prismatic, N/m per m). Locked DOFs
  /// (e.g. walking) have C^-1 = 0: the joint center never moves them.
  Eigen::VectorXd compliance;
  std::vector<bool> locked;
  double compliance_scale = 1.0;  ///< multiplies every C (run-time tuning)
  double step_width = 0.0;        ///< alpha of eq. 10
  /// Eq. 10 maps the gradient of the motion control's own H through the motion control's own
  /// J#, so these three come from the `motion_control:` section (joint_center_weights,
  /// ik_weights, damping): the displacement is what that controller's nullspace criterion wants.
  Eigen::VectorXd cost_weights;  ///< W of eq. 4 (diagonal), >= 0
  Eigen::VectorXd ik_weights;    ///< the weights of J# (metric W_ik^-1), > 0
  double damping = 0.0;          ///< lambda of the damped pseudo-inverse J#, m
  double max_displacement = 0.0;  ///< per-axis cap on x_disp, m
  /// Inside the yellow zone the target may pull the effector by at most this much (m), in every
  /// direction or only against eq. 10's displacement (approach_limit); see the top of the file.
  double approach_distance = 0.0;
  ApproachLimit approach_limit = ApproachLimit::All;
  /// m, beyond the paper (0: its step at the zone boundary): over the first activation_band of
  /// penetration into the yellow zone the joint center moves from the rest posture to q + dq and
  /// the approach limit comes in, smoothly (see the top of the file).
  double activation_band = 0.0;
  double joint_center_time_constant = 0.0;  ///< s, 0: no filtering
  double interval_time_constant = 0.0;      ///< s, displacement and box; 0: no filtering
  /// After a reset inside the red zone the stop latches again only if the distance falls this
  /// far below the distance at the reset (m), so the recovery can push out of the red zone.
  double recovery_tolerance = 0.0;
  double marker_rate = 10.0;  ///< Hz, the nodelet's rviz markers (0: none)
  Eigen::VectorXd rest_posture;  ///< the joint center outside the yellow zone (RobotConfig)
};

/// Parses root["collision_avoidance"] (zones and rest posture from `robot`; W, the J# weights
/// and damping from root["motion_control"]). Throws ConfigError naming the entry, e.g.
/// "collision_avoidance.compliance.joints.l_elbw: no such joint (DOF) in the URDF".
CollisionAvoidanceParams parseCollisionAvoidanceParams(const YAML::Node& root,
                                                       const KinematicModel& model,
                                                       const RobotConfig& robot);
/// The same, with the motion control's section already parsed (`motion`: its W, J# weights and
/// damping), for a caller that needs that section too.
CollisionAvoidanceParams parseCollisionAvoidanceParams(const YAML::Node& root,
                                                       const KinematicModel& model,
                                                       const RobotConfig& robot,
                                                       const MotionControlConfig& motion);
/// Throws ConfigError naming the parameter unless the values are usable (sizes, signs, zones
/// 0 < red < yellow <= warning). `path` prefixes the names ("collision_avoidance").
void validateCollisionAvoidanceParams(const CollisionAvoidanceParams& params,
                                      const KinematicModel& model, const std::string& path);

/// The target of one effector this cycle (RobotConfig::effectors order), root frame.
struct EffectorTarget
{
  bool active = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

/// Everything one cycle produced. Made by CollisionAvoidance::makeOutput().
struct AvoidanceOutput
{
  Eigen::VectorXd joint_center;  ///< q~ (filtered, inside the limits), dofCount()
  std::vector<TaskInterval> intervals;  ///< per effector (filtered); zero when not active
  std::vector<bool> interval_active;    ///< the effector has a target the motion control tracks
  std::vector<Eigen::Vector3d> commanded_targets;  ///< commandedTarget(target, interval), root
  bool emergency_stop = false;
  AvoidanceMode mode = AvoidanceMode::Normal;
  Zone zone = Zone::Free;  ///< of min_distance under the avoidance's zones
  double min_distance = 0.0;
  int link_a = -1;  ///< the pair that sets `zone` (model link indices), -1 if none
  int link_b = -1;  ///< -1 also for a robot-obstacle pair (then obstacle_b names it)
  std::string obstacle_b;  ///< that pair's obstacle, empty for a self pair
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  ///< its closest point on B (root frame)
  Eigen::Vector3d min_vector = Eigen::Vector3d::Zero();  ///< p
  Eigen::Vector3d delta_x = Eigen::Vector3d::Zero();     ///< eq. 5 (sum over pairs for `all`)
  Eigen::Vector3d virtual_force = Eigen::Vector3d::Zero();  ///< eq. 6, N
  Eigen::VectorXd delta_q;  ///< eq. 9, unfiltered, dofCount()
  double delta_q_norm = 0.0;
  int pushing_pairs = 0;     ///< pairs that contributed a force this cycle
  bool input_valid = true;   ///< false: the input was refused (see the top of the file)
  bool hold = false;         ///< the motion control must hold: the input was refused
  std::string reason;        ///< why motion stopped; empty when it did not
};

/// The collision avoidance of paper Section III.B-C: virtual force (eqs. 5-6), joint center (eqs. 7-9), task
/// intervals (eq. 10) and the latched red-zone stop, one cycle per self distance result.
class CollisionAvoidance
{
public:
  /// Throws ConfigError (validateCollisionAvoidanceParams) for bad params.
  CollisionAvoidance(const KinematicModel& model, const RobotConfig& robot,
                     const CollisionAvoidanceParams& params);

  AvoidanceOutput makeOutput() const;

  /// One cycle. `state` is the forward kinematics at the q the distances were computed at;
  /// `targets` has one entry per effector; dt > 0 the time since the last cycle (s; <= 0 or not
  /// finite: the filters do not advance). No heap allocation (the reason string is reserved).
  void step(const KinematicState& state, const SelfDistanceResult& distances,
            const std::vector<EffectorTarget>& targets, double dt, AvoidanceOutput& out);

  /// A cycle refused before it reached step() (the adapter could not read its input): the outputs
  /// hold as for a refused step(), out.hold is set and out.reason is `reason`.
  void refuseCycle(const char* reason, AvoidanceOutput& out) const;

  /// Releases a latched stop. Refused (false) while inside the red zone unless `force`. A reset
  /// while inside the yellow zone enters Recovery. `message` says what happened.
  bool resetEmergencyStop(bool force, const std::string& reason, std::string& message);

  /// Latches the stop without a cycle, e.g. a stop that was latched before a restart of the
  /// nodelet (a latched stop survives the restart until it is reset). `reason` is the
  /// reason recorded then; the new one says that it was restored. Outputs hold as for any stop;
  /// the next step() updates the distance a reset is judged by.
  void restoreEmergencyStop(const std::string& reason);
  /// The reason to record so that restoreEmergencyStop() can restore the stop after a restart:
  /// the stop reason without the prefix restoreEmergencyStop() added (so restarts do not pile
  /// it up); empty when not stopped.
  std::string persistentStopReason() const;

  /// Run-time parameters (dynamic_reconfigure); validated, throws ConfigError and keeps the old
  /// ones when invalid. Filter states are kept so nothing jumps.
  void setParams(const CollisionAvoidanceParams& params);
  const CollisionAvoidanceParams& params() const { return params_; }

  AvoidanceMode mode() const;
  bool stopped() const { return stopped_; }
  const std::string& stopReason() const { return stop_reason_; }

private:
  // False (out.reason naming the field) unless every value step() uses is finite and consistent.
  bool checkInput(const KinematicState& state, const SelfDistanceResult& distances,
                  const std::vector<EffectorTarget>& targets, AvoidanceOutput& out) const;
  // The steps of step(), in their order (see the top of this file).
  void latchRedZoneStop(const PairDistance& pair, const SelfDistanceResult& distances, const Zones& zones);
  void addVirtualForces(const KinematicState& state, const SelfDistanceResult& distances, AvoidanceOutput& out);
  // Adds the force of one pair inside the yellow zone d_yz to dq_, dx_sum_, f_sum_ (a
  // robot-obstacle pair: the force on A alone, the obstacle does not move).
  void addPair(const KinematicState& state, const PairDistance& pair, double d_yz);
  // activation: 0 at the yellow zone's boundary .. 1 activation_band inside it.
  void updateJointCenter(const Eigen::VectorXd& q, bool pushing, double activation, double dt);
  // False (the cycle refused) if a displacement is not finite.
  bool updateTaskIntervals(const KinematicState& state, const std::vector<EffectorTarget>& targets, bool pushing,
                           double activation, double dt, AvoidanceOutput& out);
  // The share of the avoidance's posture and reach terms at the smallest distance d (smoothstep
  // over activation_band; 1 without a band).
  double activation(double d, const Zones& zones) const;
  Eigen::Vector3d jointCenterDisplacement(const KinematicState& state, std::size_t effector);
  // offset: target - effector.
  void limitTargetPull(const Eigen::Vector3d& offset, Eigen::Vector3d& displacement) const;
  void computeInverseCompliance();
  void holdOutputs(AvoidanceOutput& out) const;

  const KinematicModel& model_;
  std::vector<Effector> effectors_;
  std::size_t pair_count_;  // of the capsule model: a result naming no pair is valid only with none
  CollisionAvoidanceParams params_;
  Eigen::VectorXd inverse_compliance_;  // C^-1 * (1 / compliance_scale), 0 for locked DOFs
  Eigen::VectorXd metric_;              // M = W_ik^-1, 0 for locked DOFs
  Eigen::VectorXd lower_, upper_;       // joint limits

  // Per-cycle storage.
  Eigen::MatrixXd jacobian_a_, jacobian_b_, jacobian_p_, jacobian_e_;
  Eigen::VectorXd dq_, raw_center_, gradient_, tau_;
  Eigen::VectorXd metric_now_;  // metric_, 0 for the DOFs at a joint limit (eq. 10's J#)
  Eigen::Vector3d dx_sum_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_sum_ = Eigen::Vector3d::Zero();

  // Filter and mode state.
  bool initialized_ = false;
  Eigen::VectorXd center_;                  // filtered joint center
  std::vector<TaskInterval> intervals_;     // filtered intervals
  bool stopped_ = false;
  bool recovery_ = false;
  double recovery_reference_ = 0.0;  // distance at the reset that started the recovery
  // The pair that set the zone last cycle (links, obstacle id), and the one the recovery started
  // with: only that pair is judged by recovery_reference_, any other entering the red zone stops.
  int last_link_a_ = -1, last_link_b_ = -1;
  std::string last_obstacle_;
  int recovery_link_a_ = -1, recovery_link_b_ = -1;
  std::string recovery_obstacle_;
  double last_min_distance_ = 0.0;
  Zone last_zone_ = Zone::Free;
  Zones last_zones_{0.100, 0.050, 0.003};  // of the pair last_min_distance_ is of
  std::string stop_reason_;
};

}  // namespace self_collision_avoidance
