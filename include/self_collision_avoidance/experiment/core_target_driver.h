/// @file
/// The experiment's core mode (sca_experiment --cores): the cases on the nodelets' cores in closed
/// loop in this process (closed_loop.h), without the pipeline and its latency; the same targets,
/// samples and judgement, one sample per control period. Every case starts from the rest posture
/// (the pipeline returns the arm to rest between targets); the case's obstacles are set into the
/// cores' self distance for the case, as the pipeline driver publishes them. ROS-free.
#pragma once

#include <self_collision_avoidance/collision_avoidance.h>
#include <self_collision_avoidance/experiment/experiment_run.h>
#include <self_collision_avoidance/experiment/experiment_setup.h>
#include <self_collision_avoidance/experiment/experiment_trace.h>
#include <self_collision_avoidance/simulation/closed_loop.h>

#include <memory>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
/// The experiment's core mode: drives one target through the cores in closed loop, without ROS.
class CoreTargetDriver : public TargetDriver
{
public:
  /// The cores as the robot YAML configures them, the avoidance `avoidance_enabled` (off, nothing
  /// stops a run in the red zone either). With a `trace`, every scored run is written to it.
  /// Throws what the cores throw for configurations that do not fit the model.
  CoreTargetDriver(const ExperimentRobot& robot, const ExperimentConfig& config, bool avoidance_enabled,
                   ExperimentTrace* trace);

  void startCase(const ExperimentCase& c) override;
  /// Sets the case's obstacles into the cores' self distance.
  void placeObstacles(const ExperimentCase& c) override;
  bool goTo(int effector, const Eigen::Vector3d& base_target, TargetRun* scored) override;
  std::vector<int> finalLimits() const override { return final_limits_; }
  /// Removes the case's obstacles; the next case starts from rest (startCase).
  void endCase(const ExperimentCase&) override;

private:
  // The sample of the control period just computed.
  TargetRunSample sample(int effector) const;

  const ExperimentRobot& robot_;
  const ExperimentConfig& config_;
  std::unique_ptr<ClosedLoop> loop_;
  std::vector<EffectorTarget> targets_;
  ExperimentTrace* trace_;
  std::string trace_name_;  // the case being traced
  long trace_every_ = 1;    // control periods between rows of the trace (trace_period rounded)
  std::vector<int> final_limits_;  // of the sample that finished the last run
};

}  // namespace self_collision_avoidance
