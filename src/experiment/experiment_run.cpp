#include <self_collision_avoidance/experiment/experiment_run.h>

#include <algorithm>
#include <cstdio>

namespace self_collision_avoidance
{
ExperimentResult runExperimentCase(TargetDriver& driver, ExperimentRobot& robot, const ExperimentConfig& config,
                                   const ExperimentCase& c, int index, int count)
{
  driver.startCase(c);
  if (c.via && !driver.goTo(c.effector, *c.via, nullptr))
    std::printf("[experiment] %s: the via point was not reached; scoring from where the arm is\n", c.name.c_str());
  driver.placeObstacles(c);
  TargetRun run(config.target_run, Eigen::Vector3d::Zero());
  driver.goTo(c.effector, c.target, &run);
  ExperimentResult r{c,
                     run.outcome(),
                     run.reason(),
                     run.error(),
                     run.minDistance(),
                     run.settleTime(),
                     run.walkedDistance(),
                     run.redZoneEntered(),
                     false,
                     robot.dofNames(driver.finalLimits()),
                     run.nearestReachable(),
                     reachedTarget(run.outcome()) || run.nearestReachable() < config.target_run.reach_tolerance,
                     run.yellowEntries(),
                     run.settledJointSpeed(),
                     run.minObstacleDistance()};
  r.as_expected = c.expect.empty() ? r.outcome != TargetOutcome::Failed
                                   : std::find(c.expect.begin(), c.expect.end(), r.outcome) != c.expect.end();
  printExperimentResult(r, robot.config().effectors[c.effector].name, index, count, config.target_run.walk_distance);
  std::fflush(stdout);
  driver.endCase(c);
  return r;
}

}  // namespace self_collision_avoidance
