/// @file
/// One target of an experiment (paper Section V: "over 100 randomly generated arm targets"):
/// samples of the robot's motion while it goes for one effector target, and the class of the
/// outcome once the motion has settled or the time limit has passed.
///
/// Classes, decided when the motion has settled (or the time limit has passed):
///   reached      the effector settled within reach_tolerance of the target, without walking
///   walked       the same, after the walking DOFs moved the robot
///   interval     the paper's Fig. 5(b) equilibrium: settled with the avoidance active and a
///                non-zero task interval, within interval_distance (the walking threshold) of
///                the target
///   out_of_reach settled at the nearest point the whole body can reach: a search over every DOF
///                that moves the effector, walking included, within the position limits
///                (nearestReachable, ExperimentRobot), gets it no more than reach_tolerance
///                closer to the target
///   failed       anything else: settled further from the target than both allow (held back by
///                more than the walking threshold, or short of a point the search reaches), no
///                settling within the time limit, an emergency stop, a non-finite value
/// After settling the run is observed for observe_time more: an emergency stop then still fails
/// it, a robot that moves on (a late walk) had not settled and the run goes on, and the largest
/// joint speed (settledJointSpeed) tells an arm that hovers or chatters from one at rest. yellowEntries counts how often the robot entered the yellow zone, settling and
/// observation included.
#pragma once

#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/zones.h>

#include <Eigen/Geometry>
#include <yaml-cpp/yaml.h>

#include <deque>
#include <functional>
#include <random>
#include <vector>
#include <limits>
#include <string>

namespace self_collision_avoidance
{
enum class TargetOutcome
{
  Reached,
  Walked,
  Interval,
  OutOfReach,
  Failed
};

/// Every outcome, in the order of the experiment's summary.
inline constexpr TargetOutcome kTargetOutcomes[] = {TargetOutcome::Reached, TargetOutcome::Walked,
                                                    TargetOutcome::Interval, TargetOutcome::OutOfReach,
                                                    TargetOutcome::Failed};

const char* targetOutcomeName(TargetOutcome outcome);
/// Reached or walked: the effector ended at its target.
inline bool reachedTarget(TargetOutcome outcome)
{
  return outcome == TargetOutcome::Reached || outcome == TargetOutcome::Walked;
}
/// The outcome targetOutcomeName gives `name`; throws ConfigError naming `path` for another name.
TargetOutcome targetOutcomeFromName(const std::string& name, const std::string& path);

/// How one target run is judged: tolerances (m), time limits (s) and settling criteria.
struct TargetRunConfig
{
  double reach_tolerance;  ///< m: "reached" below this error
  double settle_speed;     ///< m/s: settled when the effector moved slower than this ...
  double settle_window;    ///< s: ... over this long, and the base stopped walking
  double walk_distance;    ///< m: the base moved more than this: the robot walked
  double time_limit;       ///< s: no settling by then: failed
  double observe_time;     ///< s: observed after settling (joint speed, yellow-zone entries, stop)
  double interval_distance;  ///< m: an `interval` outcome ends within this of the target (the paper's walking threshold)
};

/// What the robot did at one instant of a run.
struct TargetRunSample
{
  double time;                  ///< s, any origin, increasing
  Eigen::Vector3d effector;     ///< effector position, root frame (m)
  Eigen::Vector3d base;         ///< planar base position and yaw (walking DOFs: m, m, rad)
  double min_distance;          ///< m, from the self distance
  Zone zone;                    ///< of min_distance
  bool emergency_stop;
  bool avoidance_active;        ///< a virtual force acted this cycle (yellow zone)
  bool interval_active;         ///< the effector's task interval is non-zero
  double joint_speed = 0.0;     ///< rad/s or m/s, the fastest DOF but the walking DOFs
  /// m, of the nearest robot-obstacle pair (external obstacles); inf without obstacles.
  double obstacle_distance = std::numeric_limits<double>::infinity();
};

/// The two avoidance flags of a sample, from what the avoidance reports (AvoidanceOutput or
/// msg/AvoidanceState and msg/TaskIntervals), so that a run is judged alike whichever it comes from:
/// a virtual force acted this cycle, or eq. 9 moved the joint center (yellow zone) ...
inline bool avoidanceActive(double virtual_force_norm, double delta_q_norm)
{
  return virtual_force_norm > 0.0 || delta_q_norm > 0.0;
}
/// ... and the effector's task interval is non-zero: its box diagonal |upper - lower| (m) is
/// larger than epsilon (config/experiment.yaml interval_epsilon).
inline bool intervalNonZero(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper, double epsilon)
{
  return (upper - lower).norm() > epsilon;
}

/// The smallest distance (m) from the effector to the target that the whole robot can reach from
/// the configuration of the last sample (ExperimentRobot::nearestReachable), asked once, when a
/// run ends away from the target.
using NearestReachableDistance = std::function<double()>;

/// Follows one target run cycle by cycle and gives its class (reached, walked, interval, out_of_reach,
/// failed).
class TargetRun
{
public:
  /// Without `nearest_reachable` nothing is proven out of reach: settling away from the target
  /// outside an interval fails.
  TargetRun(const TargetRunConfig& config, const Eigen::Vector3d& target,
            NearestReachableDistance nearest_reachable = NearestReachableDistance());

  void add(const TargetRunSample& sample);
  /// Ends an unfinished run as failed, e.g. when the pipeline never took the target.
  void abort(const std::string& reason);
  /// True once the outcome is known: settled, failed, or past the time limit.
  bool finished() const { return finished_; }
  TargetOutcome outcome() const { return outcome_; }
  const std::string& reason() const { return reason_; }  ///< for failed: why

  const Eigen::Vector3d& target() const { return target_; }  ///< root frame
  double error() const { return error_; }               ///< m, final distance to the target
  double minDistance() const { return min_distance_; }  ///< m, over the run
  /// m, the nearest any robot segment came to an external obstacle over the run (inf: none).
  double minObstacleDistance() const { return min_obstacle_distance_; }
  bool redZoneEntered() const { return red_zone_entered_; }
  double settleTime() const { return settle_time_; }    ///< s from the first sample (NaN if not settled)
  double walkedDistance() const { return walked_distance_; }  ///< m, planar, start to end
  /// m, what nearest_reachable answered when the run ended away from the target (NaN if it was
  /// not asked: reached, or no search given).
  double nearestReachable() const { return nearest_reachable_distance_; }
  /// How often the robot entered the yellow zone (from outside it) during the run.
  int yellowEntries() const { return yellow_entries_; }
  /// rad/s or m/s, the largest joint speed while observed after settling (NaN: never settled).
  double settledJointSpeed() const { return settled_joint_speed_; }

private:
  void finish(TargetOutcome outcome, const std::string& reason);
  // The class of a run that settled, from its last sample (the rules at the top of the file).
  void classify(const TargetRunSample& s);
  // NaN without a search.
  double askNearestReachable();

  TargetRunConfig config_;
  Eigen::Vector3d target_;
  NearestReachableDistance nearest_reachable_;
  std::deque<TargetRunSample> window_;  // the samples of the last settle_window
  bool started_ = false;
  double start_time_ = 0.0;
  Eigen::Vector3d start_base_ = Eigen::Vector3d::Zero();
  bool finished_ = false;
  TargetOutcome outcome_ = TargetOutcome::Failed;
  std::string reason_;
  double error_ = std::numeric_limits<double>::quiet_NaN();
  double min_distance_ = std::numeric_limits<double>::infinity();
  double min_obstacle_distance_ = std::numeric_limits<double>::infinity();
  bool red_zone_entered_ = false;
  double settle_time_ = std::numeric_limits<double>::quiet_NaN();
  double walked_distance_ = 0.0;
  double nearest_reachable_distance_ = std::numeric_limits<double>::quiet_NaN();
  bool settled_ = false;  // the class is known; observed for observe_time after settled_at_
  TargetRunSample settled_at_{};
  bool in_yellow_ = false;
  int yellow_entries_ = 0;
  double settled_joint_speed_ = std::numeric_limits<double>::quiet_NaN();
};

/// YAML (config/experiment.yaml, section `target_run`): reach_tolerance, settle_speed,
/// settle_window, walk_distance, time_limit, observe_time, interval_distance; errors name the entry.
TargetRunConfig parseTargetRunConfig(const YAML::Node& node, const std::string& path);

/// The DOFs of `dofs` within `tolerance` (rad or m) of a position limit at q.
std::vector<int> dofsAtLimit(const KinematicModel& model, const Eigen::VectorXd& q, const std::vector<int>& dofs,
                             double tolerance);

/// The search of nearestReachable (config/experiment.yaml, section `reach_search`).
struct ReachSearchConfig
{
  int iterations;  ///< Levenberg-Marquardt steps per start at most
  double damping;  ///< m^2: the first step's damping, lambda of (J^T J + lambda I) dq = -J^T e
};

/// YAML: iterations, damping; errors name the entry.
ReachSearchConfig parseReachSearchConfig(const YAML::Node& node, const std::string& path);

/// The nearest posture a reach search found for a target, and its error (m).
struct ReachSearchResult
{
  double distance;    ///< m, |x(q) - target| at the best q found
  Eigen::VectorXd q;  ///< that configuration, within the position limits
};

/// The nearest the origin of `link` comes to `target` (root frame) when only the DOFs `dofs` move,
/// within their position limits: a projected Levenberg-Marquardt descent of |x(q) - target|^2 from
/// each of `starts` (full joint vectors; the other DOFs keep their values), the best end.
/// A DOF at a limit whose descent direction leaves its range is held for that step, so the search
/// ends where no feasible first-order motion brings the point closer (the KKT point of the
/// bounded least-squares problem). Gauss-Newton steps with little damping cross the slow
/// approach to a stretched arm's singularity, where the controller's fixed damping creeps: that
/// is what tells a hand still creeping from one at its nearest reachable point. It ignores the
/// body: a point it finds behind the body only makes the proof stricter.
ReachSearchResult nearestReachable(const KinematicModel& model, int link, const Eigen::Vector3d& target,
                                   const std::vector<int>& dofs, const std::vector<Eigen::VectorXd>& starts,
                                   const ReachSearchConfig& config);

/// The box random targets are drawn from, for one effector, in the frame of the robot's base
/// (the link the walking DOFs carry; the root when there are none): the bounding box of the
/// effector's positions over `samples` random configurations, uniform within the limits, of the
/// DOFs that move it except `fixed_dofs` (those, and every other DOF, stay at `rest`), grown by
/// `margin` on every side, so that it covers the arm's workspace, the body inside it and space
/// beyond reach.
Eigen::AlignedBox3d effectorWorkspaceBox(const KinematicModel& model, int effector_link, const Eigen::VectorXd& rest,
                                         const std::vector<int>& fixed_dofs, int samples, double margin,
                                         std::mt19937& rng);

}  // namespace self_collision_avoidance
