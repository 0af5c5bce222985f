/// @file
/// Whole-body motion control with a nullspace criterion (paper Section III.A, eqs. 1-4), the
/// trajectory generation and the walking of Section IV. ROS-free.
///
/// One control cycle (MotionController::step), for the DOF vector q (rad, m) of a KinematicModel
/// whose root frame is the world (e.g. `odom`):
///
///  1. Inputs are checked; a bad one is refused and never propagated: a non-finite or wrongly
///     sized measured q, or a dt that is not finite and > 0, holds the last command (zero
///     velocity); a non-finite target, task interval or joint center keeps the last valid one,
///     as does a target further than input_checks.max_target_distance from the effector's
///     position at the measured q (a new target waits while q is refused).
///     The measured q is clamped into the URDF limits before anything uses it. The step starts
///     from q_ref: after a step that commanded motion, the last command, but never further than
///     command_lead control periods at the velocity limit from the measurement (per DOF: q_ref =
///     q + clamp(q_cmd,last - q, +-command_lead * velocity limit * dt)); else the measurement.
///     A joint state is a cycle or two behind the last command (the loop's latency: the servo
///     had not received it, or not reported it yet). Stepping from it would send a position
///     already sent, again, while the trajectory moves on: the hand would fall behind by a step
///     per late joint state, and with the nodelets in separate processes the lag would grow past
///     the walking threshold in the reachable crossing of Fig. 6. Joints that do not follow
///     (blocked, a hold) keep the command within the lead of where they are: no run-away, and
///     no jump when the lead is used up. Every command is within (1 + command_lead) velocity
///     steps of the measurement it was computed from; command_lead 0: within one.
///  2. Trajectory (Section IV, "low pass filtering the difference between the target and the
///     actual position"): per effector with a target, a trajectory point x_traj follows the
///     commanded target x_c = commandedTarget(target, interval) (Section III.C) through a first-
///     order low pass, x_traj += (x_c - x_traj)(1 - exp(-dt/tau)), each step at most
///     max_effector_speed * dt long. x_traj starts at the actual position when a target appears
///     (x: the effector at q_ref of step 1), and it is then kept within
///     max_effector_speed / tracking_gain of x, the lead at which the feedback alone asks for
///     the full speed: a hand held back does not leave its trajectory running ahead (the paper
///     filters the difference to the actual position; docs/method.md, departure 13). The task
///     velocity is the low pass's step per period plus a feedback of the tracking error,
///     xdot = step / dt + tracking_gain (x_traj - x), bounded to max_effector_speed, so the
///     commanded motion never jumps.
///  3. Whole-body inverse kinematics (eqs. 1-4). J stacks the 3 x n position Jacobians of all
///     configured effectors at their frame origins (rows of an effector without a target are
///     zero: no task, Fig. 5a). Columns of DOFs outside the IK are zero: the walking DOFs except
///     while walking, and DOFs locked at a limit (step 4). With W = diag(ik_weights),
///        J#  = W^-1 J^T (J W^-1 J^T + damping^2 I)^-1        (damped: bounded at singularities)
///        N   = I - J#_0 J,  J#_0 the undamped weighted pseudo-inverse on the range of J
///        qdot = J# xdot + N xi,  xi = -nullspace_gain W_c (q - q~)      (eqs. 3 and 4)
///     with W_c = diag(joint_center_weights) the W of eq. 4 and q~ the joint center (input;
///     default the rest posture). N is built from the undamped inverse so that J N = 0 exactly:
///     the nullspace criterion (and thereby the collision avoidance acting on q~) never moves an
///     effector with a task, as the paper requires ("the task space target is always tracked"),
///     while the damping keeps the task term bounded near singularities. Both come from one
///     eigen-decomposition of J W^-1 J^T (WeightedPseudoInverse). Near a singularity the exact
///     projector's weakest direction turns quickly with q (its derivative grows like 1/sigma),
///     which makes N xi a high-gain feedback: with the arm stretched toward an unreachable target
///     it oscillates with period 2 control cycles (a step-map eigenvalue near -1). Fading the
///     projection there instead lets xi leak into the task and the arm drifts along its reach
///     boundary. So the projector stays exact and the nullspace motion of the DOFs
///     that move an effector fades out instead (xi scaled by smoothstep(s_min,e / damping^2),
///     s_min,e the smallest eigenvalue of that effector's 3x3 block of J W^-1 J^T): a stretched
///     arm settles under the damped task term alone; elsewhere (s_min,e >= damping^2) nothing
///     changes.
///     The joint limit avoidance of Section III.A ("a joint limit avoidance cost function is
///     used") adds to eq. 4's H, per DOF with limits (not the walking DOFs), a quadratic that is
///     zero over the middle of the range and rises in a border next to either limit:
///        H_limit = 1/2 w sum_i (q_i - clamp(q_i, e_lo,i, e_hi,i))^2,
///        e_hi,i = max(upper_i - b r_i, q~_i),  e_lo,i = min(lower_i + b r_i, q~_i)
///     (w = joint_limit_avoidance.weight, b = joint_limit_avoidance.border, r_i the DOF's range),
///     so xi gains -nullspace_gain dH_limit/dq (jointLimitAvoidanceGradient). The border starts
///     no nearer the middle than the joint center: at q = q~ the term is zero, so a joint center
///     (a posture of the avoidance, Fig. 5a's rest) is still reached exactly. It acts in the
///     nullspace only: the task keeps its motion, and the redundancy is used to keep the DOFs
///     out of their limits. Without it a task that drives a DOF into its limit early (the
///     shoulder roll of an arm reaching high to the side) ends at a posture where no feasible
///     motion brings the hand closer, short of a target another posture reaches (docs/method.md, the
///     paper's experiment). Inside the yellow zone the
///     joint center is the avoidance's (q + dq, eq. 9) and the border edge follows it, so the
///     term would stiffen the avoidance's push away from a limit (not toward it) beyond the
///     compliance C of eq. 8; it therefore fades out linearly as the largest task-interval
///     displacement of an effector with a target grows to joint_limit_avoidance.fade_displacement
///     (left on, it slows a hand that glides along the body toward its target).
///  4. Joint limits hold at every step. Each DOF has an admissible velocity interval, the
///     intersection of |qdot| <= velocity limit and of the approach bound toward its position
///     limits, qdot <= joint_limit_gain (upper - q_ref) and qdot >= joint_limit_gain
///     (lower - q_ref) (at most (limit - q_ref) / dt: the limit itself is never passed), so a
///     DOF slows down smoothly near a limit instead of snapping onto it within one cycle
///     (walking DOFs: also walking.max_speed / max_yaw_rate). If the solution exceeds a velocity
///     limit, the whole qdot is scaled down uniformly (keeps the effector's direction of motion);
///     if it then leaves a position limit, the offending DOFs are locked at the bound of their
///     interval, removed from J and the IK is solved again for the rest. Once feasible, a locked
///     DOF whose gradient of the damped least-squares task cost points back inside its interval
///     (it was locked only because others violated with it) is released and the rest solved
///     again, each DOF at most once per cycle: the locked set is then that of the constrained
///     optimum, not of the order the violations came in (at most 3 dofCount() + 1 passes, which
///     always ends feasible). A final clamp into the interval covers rounding.
///  5. Second-order correction: eq. 3 is a velocity law, so a finite step through the nullspace
///     moves a curved task by O(|qdot dt|^2). The effector positions at q_ref + qdot dt are
///     predicted by forward kinematics and the residual against the linear prediction
///     x + J qdot dt is removed with J#. This keeps nullspace motion (a changing joint center)
///     from moving a converged effector (unit-tested).
///  6. q_cmd = q_ref + qdot dt (clamped into the position limits), qdot_cmd = qdot.
///
/// Walking (Section IV: "if the target cannot be reached and the position error exceeds a
/// threshold, the robot starts to walk"; Fig. 7: a target inside the body, the avoidance holds
/// the hand back, the robot walks and reaches it). An effector walks when it has stalled: its
/// distance to the user's target stays above walking.threshold and has not shrunk by
/// walking.stall_progress (or a quarter of what is left, for a hand close to its target) for
/// walking.stall_time, whether the avoidance holds the hand back or the target lies beyond the
/// arm's reach. A hand that still closes in does not walk: a crossing of the yellow zone (Fig. 6)
/// or a loop that lags behind its trajectory is not a target that cannot be reached. While
/// walking, the walking DOFs (prismatic x, y and revolute yaw of the base, named in the config)
/// join the IK with their ik_weights and speed bounds, so the whole body including the base
/// tracks the task, and their nullspace criterion moves the base toward the anchor: the base
/// position from which the effector's rest position (at the rest posture, in the walking base's
/// frame) lies above or below the target (walking.gain times the mean horizontal offset of the
/// stalled effectors' targets from their anchors). The arm then ends near its joint center, and
/// as the base carries the body away from between the hand and its target, the avoidance lets go
/// and the hand reaches the target. A stalled effector walks until it is within the threshold.
/// Once none walks, the base decelerates to a stand within stall_time (from its top speed), and
/// walking stops when it is slower than stop_speed and stop_yaw_rate: a hand the avoidance holds
/// in the yellow zone of a body part that walks with it (a leg that is not commanded) keeps a
/// task velocity that moving the whole body never removes, which the base would otherwise track
/// on and on. The walking DOFs' velocities are the walk request (zero when not
/// walking); a kinematic simulator executes them as ordinary joints.
///
/// A walk that cannot help: once the base has arrived (slower than stop_speed, or after a bounded
/// time), a walk that has brought the hand no closer for stall_time ends. The first time
/// (walking.re_reach), the hand is released instead: its task rows are dropped, the arm relaxes
/// toward its joint center in the nullspace while the base walks to the anchor, and once the base
/// has arrived the reach starts again from there (out of postures no gradient leaves, e.g. a low
/// target behind the body reached by twisting and leaning back). The second time walking ends for
/// that target until it changes (the rest of the error is vertical, or something holds the hand
/// at a fixed offset): the base never runs away.
///
/// Two departures from the paper, measured in docs/method.md: the trigger is the stall, not the
/// deviation between trajectory and actual position (which a held-back hand crossing the yellow
/// zone, Fig. 6, or a slow loop also exceeds, and then walks); and the threshold is well below
/// the paper's 50 mm (a hand less than 50 mm short of its target would otherwise stay there).
///
/// Emergency stop (input): every DOF holds the measured position of the cycle the stop began in
/// (zero velocity, walking stopped) until released; trajectories restart from the actual
/// positions. The nodelet also sets this input while the avoidance holds (its input refused).
///
/// No allocation per cycle: all storage is made by the constructor (checked by a malloc-counting
/// unit test).
#pragma once

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/task_interval.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// Section IV walking (YAML motion_control.walking).
struct WalkingConfig
{
  bool enabled = true;
  int x_dof = -1;             ///< prismatic DOF moving the robot along the ground (e.g. walk_x)
  int y_dof = -1;             ///< prismatic DOF, the other ground direction (walk_y)
  int yaw_dof = -1;           ///< revolute DOF turning the robot about the vertical (walk_yaw)
  /// m, the distance to the target above which a stalled hand walks (the paper's position error
  /// threshold, 50 mm there; see the header comment)
  double threshold = 0.0005;
  double gain = 2.0;          ///< 1/s, base velocity per metre of the anchor's horizontal offset (nullspace)
  double max_speed = 0.3;     ///< m/s, bound on each of the x and y walking DOFs
  double max_yaw_rate = 0.3;  ///< rad/s, bound on the yaw walking DOF
  double stop_speed = 0.005;  ///< m/s, base speed below which walking may stop
  double stop_yaw_rate = 0.02;  ///< rad/s, base yaw rate below which walking may stop
  double stall_progress = 0.001;  ///< m, a hand that gets closer by less than this ...
  double stall_time = 0.3;        ///< s, ... over this long has stalled (cannot reach its target)
  /// A walk that cannot help releases the hand once to reach again from the anchor (see the
  /// header comment); false: that walk ends, and so does walking for the target.
  bool re_reach = true;
};

/// YAML section motion_control (config/humanoid.yaml documents every entry).
struct MotionControlConfig
{
  double control_rate = 1000.0;            ///< Hz, the nodelet's control timer (dt = 1/rate)
  double joint_state_timeout = 0.05;       ///< s, older joint states: the nodelet holds
  double guard_timeout = 0.05;             ///< s, avoidance outputs from an older joint state (or
                                           ///< none yet): the nodelet holds (hold_monitor.h)
  double tf_timeout = 0.05;                ///< s, wait for the transform of a target
  double marker_rate = 10.0;               ///< Hz, target markers
  double marker_scale = 0.05;              ///< m, target marker diameter
  double trajectory_time_constant = 0.25;  ///< s, tau of the trajectory low pass
  double max_effector_speed = 0.5;         ///< m/s, bound on trajectory and task velocity
  double tracking_gain = 20.0;             ///< 1/s, feedback of trajectory - actual position
  double joint_limit_gain = 50.0;          ///< 1/s, approach to a position limit (see step 4)
  double command_lead = 3.0;               ///< control periods at the velocity limit: how far the
                                           ///< step may start ahead of the measurement (step 1)
  double damping = 0.05;                   ///< lambda of J# (m per unit weighted joint motion)
  Eigen::VectorXd ik_weights;              ///< per DOF, > 0: W of J# (larger: moves less)
  double nullspace_gain = 4.0;             ///< 1/s: xi = -nullspace_gain W_c (q - q~)
  Eigen::VectorXd joint_center_weights;    ///< per DOF, >= 0: W of eq. 4
  double joint_limit_border = 0.3;         ///< joint_limit_avoidance.border: [0, 0.5), fraction of a
                                           ///< DOF's range next to each limit where H_limit rises (0: off)
  double joint_limit_weight = 8.0;         ///< joint_limit_avoidance.weight: >= 0, w of H_limit
  double joint_limit_fade = 0.02;          ///< joint_limit_avoidance.fade_displacement: > 0, m; the
                                           ///< term fades out as a task interval's displacement grows to this
  WalkingConfig walking;
  /// commanded_joints: per DOF, true when the motion control commands it (the paper's
  /// whole-body model). The others (legs, fingers) are measured only: never moved by the IK or
  /// the nullspace motion and left out of joint_command. Absent in the YAML: every DOF.
  std::vector<bool> commanded;
};

/// motion_control.commanded_joints of the section `node`: one flag per DOF, true for the DOFs
/// listed (all when the entry is absent). Throws ConfigError naming an unknown or repeated name.
std::vector<bool> parseCommandedJoints(const YAML::Node& node, const std::string& path, const KinematicModel& model);

/// dH_limit/dq_i of the joint limit avoidance (header comment, step 3) for one DOF at q with
/// joint center `center`, limits lower < upper, border fraction `border` and weight `weight`:
/// weight * (q - clamp(q, min(lower + border r, center), max(upper - border r, center))),
/// r = upper - lower. Zero over the middle of the range and at q = center.
double jointLimitAvoidanceGradient(double q, double center, double lower, double upper, double border,
                                   double weight);

/// Parses the motion_control section `node` (path: its name for messages, e.g.
/// "motion_control"). Per-DOF maps (ik_weights, joint_center_weights) take a `default` entry and
/// entries named by DOF. Throws ConfigError naming the entry: missing or non-positive numbers,
/// unknown DOF names, walking DOFs of the wrong joint type or repeated. `control_rate_override`
/// > 0 (Hz, a nodelet's private ~control_rate) replaces control_rate before the entries that
/// depend on it are validated.
MotionControlConfig parseMotionControlConfig(const YAML::Node& node, const KinematicModel& model,
                                             const std::string& path, double control_rate_override = 0.0);

/// The weighted damped pseudo-inverse and the exact weighted nullspace projector of a task
/// Jacobian J (m x n), from one eigen-decomposition A = J W^-1 J^T = U S U^T:
///   pinv      = W^-1 J^T U (S + lambda^2 I)^-1 U^T   = W^-1 J^T (J W^-1 J^T + lambda^2 I)^-1
///   nullspace = I - sum_i W^-1 b_i^T b_i / (b_i W^-1 b_i^T),  b_i = u_i^T J, over the
///               directions with s_i > kRankTolerance * max(s_max, 1)
/// The projector removes exactly the task directions (J nullspace = 0 to rounding, also for
/// rank-deficient J, e.g. zero rows of effectors without a target); it is the W-orthogonal
/// projector I - J#_0 J of the undamped pseudo-inverse. Sizes are fixed at construction; compute()
/// does not allocate.
class WeightedPseudoInverse
{
public:
  static constexpr double kRankTolerance = 1e-12;
  /// The task dimension is bounded at compile time so that the eigen-decomposition keeps all its
  /// temporaries on the stack (with a dynamic size it allocates in every compute()): four 3-D
  /// position tasks.
  static constexpr int kMaxTaskDim = 12;
  using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTaskDim, kMaxTaskDim>;

  /// Throws std::invalid_argument if task_dim > kMaxTaskDim.
  WeightedPseudoInverse(int task_dim, int dof_count);
  /// J: task_dim x dof_count; inverse_weights: W^-1 diagonal (dof_count, > 0); damping >= 0.
  void compute(const Eigen::MatrixXd& J, const Eigen::VectorXd& inverse_weights, double damping);

  const Eigen::MatrixXd& pinv() const { return pinv_; }            ///< n x m
  const Eigen::MatrixXd& nullspace() const { return nullspace_; }  ///< n x n
  int rank() const { return rank_; }  ///< task directions the projector removes
  /// J W^-1 J^T of the last compute().
  const TaskMatrix& taskMetric() const { return A_; }
  /// The eigenvalues s_i of J W^-1 J^T, ascending.
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTaskDim, 1>& eigenvalues() const
  {
    return eigen_.eigenvalues();
  }

private:
  Eigen::MatrixXd JWi_;  // J W^-1
  TaskMatrix A_;         // J W^-1 J^T
  Eigen::SelfAdjointEigenSolver<TaskMatrix> eigen_;
  Eigen::MatrixXd B_;    // U^T J
  Eigen::MatrixXd BWi_;  // U^T J W^-1
  Eigen::VectorXd scale_;
  TaskMatrix scaled_Ut_;       // diag(scale) U^T
  Eigen::MatrixXd scaled_B_;   // diag(scale) B
  Eigen::MatrixXd pinv_;
  Eigen::MatrixXd nullspace_;
  int rank_ = 0;
};

/// Inputs of one effector, in the order of RobotConfig::effectors.
struct EffectorInput
{
  bool has_target = false;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< root frame, m
  TaskInterval interval;                             ///< all zero: the target is tracked exactly
};

/// The motion control's inputs of one cycle: measured q, targets, task intervals, joint center, stop, dt.
struct MotionControlInput
{
  Eigen::VectorXd q;                     ///< measured joint positions, dofCount()
  std::vector<EffectorInput> effectors;  ///< one per configured effector
  Eigen::VectorXd joint_center;          ///< q~ (eq. 4), dofCount(); clamped into the limits
  bool emergency_stop = false;
  double dt = 0.001;                     ///< s, the control period
};

enum class MotionControlStatus
{
  Ok,
  EmergencyStop,  ///< every DOF holds
  Holding,        ///< measured q or dt refused: the last command is held at zero velocity
  NoState         ///< no valid measured q yet: there is no command (q_cmd is not meaningful)
};

const char* statusName(MotionControlStatus status);

/// Bits of MotionControlOutput::refused: inputs refused this cycle (kept at their last valid
/// value, or the cycle held).
enum MotionControlRefusal : unsigned
{
  kRefusedJointState = 1u << 0,   ///< q of the wrong size or not finite
  kRefusedDt = 1u << 1,           ///< dt not finite and > 0
  kRefusedJointCenter = 1u << 2,  ///< wrong size or not finite
  kRefusedTarget = 1u << 3,       ///< a target not finite
  kRefusedInterval = 1u << 4,     ///< not finite, or not lower <= 0 <= upper
  kRefusedEffectors = 1u << 5,    ///< input.effectors of the wrong length: all targets kept
  kRefusedTargetDistance = 1u << 6  ///< a target further than input_checks.max_target_distance
                                    ///< from its effector
};

/// What the motion control tracked for one effector this cycle.
struct EffectorOutput
{
  bool has_target = false;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();            ///< the user's target in use
  Eigen::Vector3d commanded_target = Eigen::Vector3d::Zero();  ///< target moved by the interval
  Eigen::Vector3d trajectory = Eigen::Vector3d::Zero();        ///< x_traj tracked this cycle
  Eigen::Vector3d position = Eigen::Vector3d::Zero();          ///< actual, at the measured q
  Eigen::Vector3d error = Eigen::Vector3d::Zero();             ///< target - position
  double walk_deviation = 0.0;  ///< m, |target - position| (vs walking.threshold)
  bool walk_demand = false;     ///< the effector has stalled beyond the threshold: it walks
};

/// The motion control's outputs of one cycle: commanded positions and velocities, walking velocity, status.
struct MotionControlOutput
{
  MotionControlStatus status = MotionControlStatus::NoState;
  unsigned refused = 0;       ///< MotionControlRefusal bits
  int refused_effector = -1;  ///< the first effector whose target or interval was refused
  Eigen::VectorXd q_cmd;      ///< within the position limits
  Eigen::VectorXd qdot_cmd;   ///< within the velocity limits; (q_cmd - q_ref) / dt
  bool walking = false;
  Eigen::Vector3d walk_velocity = Eigen::Vector3d::Zero();  ///< walking DOF velocities x, y, yaw
  std::vector<EffectorOutput> effectors;
  int limit_passes = 0;         ///< IK solutions this cycle (1 unless a position limit bound)
  double velocity_scale = 1.0;  ///< uniform scaling applied for the velocity limits
};

/// The whole-body motion control of paper Section III.A and IV: qdot = J# xdot - N W (q - q~), with walking.
class MotionController
{
public:
  /// Throws std::invalid_argument if the config does not fit the model (vector sizes) or there
  /// are more than WeightedPseudoInverse::kMaxTaskDim / 3 effectors.
  MotionController(std::shared_ptr<const KinematicModel> model, const RobotConfig& robot,
                   const MotionControlConfig& config);

  /// An input sized for this controller: q and joint_center at the rest posture, no targets.
  MotionControlInput makeInput() const;

  /// One control cycle (see the top of this file). The reference stays valid until the next call.
  const MotionControlOutput& step(const MotionControlInput& input);
  /// Hold without a measurement (e.g. stale joint states): the last command at zero velocity;
  /// trajectories and walking restart from the actual state on the next step().
  const MotionControlOutput& hold();
  /// Forget all state (targets in use, trajectories, walking, the last command).
  void reset();
  /// The output of the last step() or hold().
  const MotionControlOutput& output() const { return out_; }

  const MotionControlConfig& config() const { return config_; }
  const KinematicModel& model() const { return *model_; }
  int effectorCount() const { return static_cast<int>(effectors_.size()); }
  const Effector& effector(int i) const { return effectors_[static_cast<std::size_t>(i)]; }
  int effectorIndex(const std::string& name) const;  ///< -1 if unknown

  /// The last IK solve, for tests and diagnostics: the stacked Jacobian as used (zero rows and
  /// columns as described above) and its pseudo-inverse and projector.
  const Eigen::MatrixXd& taskJacobian() const { return J_masked_; }
  const WeightedPseudoInverse& pseudoInverse() const { return solver_; }

private:
  struct EffectorState
  {
    bool has_target = false;
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
    TaskInterval interval;
    bool trajectory_valid = false;
    Eigen::Vector3d trajectory = Eigen::Vector3d::Zero();
    // Walk trigger: the smallest distance to the target since the last
    // progress, how long ago that was, and whether the hand has stalled (walks).
    double stall_best = std::numeric_limits<double>::infinity();
    double stall_time = 0.0;
    bool stalled = false;
    bool walk_failed = false;    // a walk for this target brought the hand no closer
    bool repositioning = false;  // released, while the base walks to the anchor
    bool repositioned = false;   // this target has had its one repositioning
    double arrival_time = 0.0;   // s the base has been on its way without the hand closing in
    // A new walk history (after a hold, a re-reach): the outcome of this target's walks so far
    // (walk_failed, repositioned) stays until the target changes (newTarget).
    void resetWalkTriggers()
    {
      stall_best = std::numeric_limits<double>::infinity();
      stall_time = 0.0;
      arrival_time = 0.0;
      stalled = false;
      repositioning = false;
    }
    // It drives the walk: stalled, or released while the base walks to its anchor.
    bool walks() const { return stalled || repositioning; }
    void newTarget()
    {
      resetWalkTriggers();
      walk_failed = false;
      repositioned = false;
    }
  };

  // positions_known: kin_ holds the forward kinematics of the measured q (else new targets wait).
  void acceptInputs(const MotionControlInput& input, bool positions_known);
  void restartMotion();
  // Steps 2-6 of the top of this file, in their order (motion_control_solve.cpp).
  void solve(double dt);
  // True if any effector has a target.
  bool trackTrajectories(double dt);
  // The effector's walk demand.
  bool updateWalkTriggers(EffectorState& s, EffectorOutput& o, double dt) const;
  double jointLimitTermShare() const;
  void computeNullspaceMotion();
  void addWalkingBias();
  void computeVelocityBounds(double dt);
  void solveWithinLimits();
  void solveFreeDofs();
  void slowNullspaceNearSingularities();
  // The uniform scale applied for the velocity limits.
  double scaleToVelocityLimits();
  // True if a DOF was locked, respectively released.
  bool lockViolators();
  bool releaseWronglyLocked();
  void correctFiniteStep(double dt);
  void writeCommand(double dt);
  void stopWalkingWhenSettled();
  bool isWalkingDof(int dof) const;
  // Walking, and the base (the last command's walk velocity) still faster than stop_speed: a
  // walk's progress is judged once the base has arrived.
  bool baseOnItsWay() const;
  // An effector with a target is stalled or released: walking goes on.
  bool anyEffectorWalks() const;
  // A walking DOF while not walking: outside the IK.
  bool excludedFromIk(int dof) const;
  // q - center, the short way round for continuous joints.
  static double jointDifference(double q, double center, bool continuous);

  std::shared_ptr<const KinematicModel> model_;
  MotionControlConfig config_;
  std::vector<Effector> effectors_;
  double max_target_distance_ = 0.0;
  int n_ = 0;
  int m_ = 0;
  Eigen::VectorXd lower_, upper_, velocity_limit_;
  std::vector<bool> continuous_;
  std::vector<bool> walking_dof_;
  Eigen::VectorXd inverse_weights_;
  std::vector<std::vector<bool>> moves_effector_;  // [effector][dof]: the DOF moves its frame
  // The walking base (the link the walking DOFs carry; -1 without walking DOFs) and, per
  // effector, its position at the rest posture in that link's frame (the walk's anchor).
  int walking_base_ = -1;
  std::vector<Eigen::Vector3d> rest_in_base_;
  Eigen::MatrixXd J_anchor_;  // the walking DOFs' columns at an anchor (addWalkingBias)

  // State.
  std::vector<EffectorState> state_;
  Eigen::VectorXd joint_center_;
  bool have_command_ = false;
  bool continue_from_command_ = false;  // the last step commanded motion (step 1)
  bool stopped_ = false;
  bool walking_ = false;
  Eigen::VectorXd hold_q_;

  // Per-cycle storage.
  KinematicState kin_;
  KinematicState kin_pred_;
  Eigen::VectorXd q_ref_;
  Eigen::MatrixXd J_full_;
  Eigen::MatrixXd J_masked_;
  Eigen::VectorXd xdot_;
  Eigen::VectorXd xdot_reduced_;
  Eigen::VectorXd residual_;
  Eigen::VectorXd xi_;
  Eigen::VectorXd xi_masked_;
  Eigen::VectorXd xi_gain_;  // per DOF, 1 except near a singularity of an effector it moves
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> block_eigen_;
  Eigen::VectorXd qdot_;
  Eigen::VectorXd qdot_locked_;
  Eigen::VectorXd vel_lo_, vel_hi_;  // admissible velocity interval per DOF
  std::vector<bool> locked_;
  std::vector<bool> released_;  // released from a lock in this cycle (step 4: at most once)
  Eigen::VectorXd q_pred_;
  WeightedPseudoInverse solver_;
  MotionControlOutput out_;
};

}  // namespace self_collision_avoidance
