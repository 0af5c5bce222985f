// The experiment's pipeline mode (sca_experiment without --cores): targets published to the
// running pipeline, the run fed from its joint states and avoidance outputs. Targets are given in
// the robot's base frame and published in the root frame on <effector>/target; after each case
// the target is dropped (<effector>/clear_target) and the arm returns to rest. A case's obstacles
// are published on `obstacles` (root frame) after its via point, before its target, and cleared
// (an empty set) after it; each waits until the self distance measures against the new set.
#pragma once

#include <self_collision_avoidance/AvoidanceState.h>
#include <self_collision_avoidance/SelfDistance.h>
#include <self_collision_avoidance/TaskIntervals.h>
#include <self_collision_avoidance/experiment/experiment_run.h>
#include <self_collision_avoidance/experiment/experiment_setup.h>
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/kinematics.h>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
class PipelineTargetDriver : public TargetDriver
{
public:
  // Advertises the targets and subscribes to the pipeline's outputs on `nh`.
  PipelineTargetDriver(ros::NodeHandle& nh, const ExperimentRobot& robot, const ExperimentConfig& config);
  ~PipelineTargetDriver() override;

  // Waits for the pipeline: joint states, the avoidance state and a subscriber on every target.
  bool waitForPipeline(double timeout);

  void startCase(const ExperimentCase&) override {}
  // Publishes the case's obstacles (none: nothing to do).
  void placeObstacles(const ExperimentCase& c) override;
  // Publishes the target and feeds `scored` (or a run of its own) until it finishes.
  bool goTo(int effector, const Eigen::Vector3d& base_target, TargetRun* scored) override;
  std::vector<int> finalLimits() const override;
  // Clears the case's obstacles, then back to rest for the next target (not scored).
  void endCase(const ExperimentCase& c) override;

  // Joint states that arrived with a gap larger than one period (dropped on the way here).
  long missedSamples() const;
  long samples() const;

private:
  void subscribe(ros::NodeHandle& nh);
  void settle(int effector, double time_limit);
  void armGate(int effector, bool want_target, const Eigen::Vector3d& target);
  void onTaskIntervals(const TaskIntervalsConstPtr& m);
  void waitFor(TargetRun& run, int effector, const std::function<void()>& publish);
  void onJointState(const sensor_msgs::JointState& msg);
  // Publishes `obstacles` (root frame) and waits until the self distance's nearest obstacle pair
  // is with one of them (none for an empty set); while a set is out, self_distance is followed
  // for the samples' obstacle distance.
  void publishObstacles(const std::vector<PrimitiveObstacle>& obstacles);
  void onSelfDistance(const SelfDistanceConstPtr& m);
  // The sample of the joint state just read (q_, state_), under mutex_.
  TargetRunSample sample(const ros::Time& stamp) const;

  const ExperimentRobot& robot_;
  const ExperimentConfig& config_;
  const KinematicModel& model_;
  JointNameMap names_;
  KinematicState state_;
  Eigen::VectorXd q_;
  Eigen::VectorXd previous_q_;     // of the joint state before (the joint speed of a sample)
  std::vector<int> final_limits_;  // of the sample that finished the last run
  double period_ = 0.0;  // s, of the joint states (simulation.rate)
  ros::Time last_stamp_;
  bool gate_pending_ = false;  // armGate() .. onTaskIntervals()
  int gate_effector_ = 0;
  bool gate_want_target_ = false;
  Eigen::Vector3d gate_target_ = Eigen::Vector3d::Zero();
  ros::Time gate_stamp_;
  long samples_ = 0;
  long missed_ = 0;
  Eigen::Isometry3d last_base_pose_ = Eigen::Isometry3d::Identity();
  std::vector<ros::Publisher> target_pubs_, clear_pubs_;
  ros::NodeHandle nh_;
  ros::Publisher obstacles_pub_;
  ros::Subscriber distance_sub_;  // only while the case has obstacles
  bool obstacles_out_ = false;    // a non-empty set was published and not cleared yet
  std::set<std::string> obstacle_ids_;  // of the set last published, under mutex_
  bool obstacles_seen_ = false;   // the self distance measures against it, under mutex_
  double obstacle_distance_;      // m, of the latest self distance, under mutex_
  ros::Subscriber joint_sub_, state_sub_, interval_sub_, stop_sub_;
  AvoidanceStateConstPtr avoidance_;
  TaskIntervalsConstPtr intervals_;
  bool emergency_stop_ = false;
  bool have_state_ = false;
  mutable std::mutex mutex_;  // active_, active_effector_, last_base_pose_: main thread vs callbacks
  TargetRun* active_ = nullptr;
  int active_effector_ = 0;
};

}  // namespace self_collision_avoidance
