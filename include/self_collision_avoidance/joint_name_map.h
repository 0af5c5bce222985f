/// @file
/// Fills the joint vector q of a KinematicModel from name/position arrays (the layout of
/// sensor_msgs/JointState) given in any order, possibly naming more joints than the model has.
///
/// ROS-free. The mapping from array positions to DOFs is cached while the name order repeats, so
/// that a steady stream of messages with the same layout costs a few string comparisons and no
/// allocation.
#pragma once

#include <self_collision_avoidance/kinematics.h>

#include <Eigen/Core>

#include <string>
#include <unordered_map>
#include <vector>

namespace self_collision_avoidance
{
/// Reads a sensor_msgs/JointState-like (names, positions) message into the model's DOF order.
class JointNameMap
{
public:
  explicit JointNameMap(const KinematicModel& model);
  /// Reads only the DOFs flagged in `subset` (one flag per DOF; empty: all): the others may be
  /// missing from the names, and read() leaves their entries of q as they are (a joint command
  /// that names the commanded DOFs only).
  JointNameMap(const KinematicModel& model, const std::vector<bool>& subset);

  /// Fills q (resized to the model's DOF count, zero-filled, if its size differs) from names[i] -> positions[i]. Returns false and
  /// leaves q unchanged, with `error` naming the problem, when a DOF of the model is missing, a
  /// name repeats, names and positions differ in length, or a position of a model DOF is not
  /// finite. Entries for joints the model does not have are ignored.
  bool read(const std::vector<std::string>& names, const std::vector<double>& positions,
            Eigen::VectorXd& q, std::string& error);
  /// As read(), and refuses a message stamped (s) not after the last accepted one: an
  /// out-of-order or repeated stamp. A zero stamp is not checked and not remembered.
  bool read(const std::vector<std::string>& names, const std::vector<double>& positions, double stamp,
            Eigen::VectorXd& q, std::string& error);

  /// From now on read() also refuses a position of a DOF with limits that lies more than
  /// `tolerance` (>= 0; rad or m) outside [lower, upper] (a measurement that far off is a
  /// fault, not noise). Default: off (positions are only required to be finite).
  void setLimitTolerance(double tolerance);
  /// Forget the last accepted stamp (e.g. after the clock jumped back).
  void resetStamp() { last_stamp_ = 0.0; }

  /// The DOFs it reads (all, or those of the subset).
  int dofCount() const { return static_cast<int>(dof_names_.size()); }

private:
  bool rebuild(const std::vector<std::string>& names, std::string& error);

  int model_dof_count_ = 0;
  std::vector<std::string> dof_names_;
  std::vector<int> model_dof_;  // model DOF index of each entry of dof_names_
  std::unordered_map<std::string, int> dof_of_name_;
  std::vector<std::string> cached_names_;  // the name order the mapping below was built for
  std::vector<int> source_of_dof_;         // index into names/positions for each DOF
  bool cache_valid_ = false;
  std::vector<double> lower_, upper_;  // per DOF
  double limit_tolerance_ = -1.0;      // < 0: off
  double last_stamp_ = 0.0;            // of the last accepted stamped message; 0: none
};

}  // namespace self_collision_avoidance
