#include <self_collision_avoidance/experiment/experiment_run.h>

#include <algorithm>
#include <cstdio>
#include <limits>

namespace self_collision_avoidance
{
ExperimentResult runExperimentCase(TargetDriver& driver, ExperimentRobot& robot, const ExperimentConfig& config,
                                   const ExperimentCase& c, int index, int count)
{
  driver.startCase(c);
  if (c.via && !driver.goTo(c.effector, *c.via, nullptr))
    std::printf("[experiment] %s: the via point was not reached; scoring from where the arm is\n", c.name.c_str());
  TargetRun run(config.target_run, Eigen::Vector3d::Zero());
  driver.goTo(c.effector, c.target, &run);
  ExperimentResult r{c, run.outcome(), run.reason(), run.error(), run.minDistance(), run.settleTime(),
                     run.walkedDistance(), run.redZoneEntered(), false, robot.dofNames(driver.finalLimits()),
                     run.nearestReachable(), std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::quiet_NaN(), false};
  // The proof is local: another posture of the arm may come closer. From the rest posture, with
  // the base where it settled, is the one other start measured (reported, not judged); a
  // posture it finds inside the yellow zone is not one the avoidance would allow.
  if (r.outcome == TargetOutcome::OutOfReach)
  {
    const ReachSearchResult rest = robot.nearestReachable(c.effector, driver.finalPosture(), run.target(), true);
    r.reachable_from_rest = rest.distance;
    r.rest_search_distance = robot.selfDistance(rest.q);
    r.closer_from_rest = r.error - r.reachable_from_rest >= config.target_run.reach_tolerance &&
                         r.rest_search_distance >= robot.config().zones.yellow_zone;
  }
  r.as_expected = c.expect.empty() ? r.outcome != TargetOutcome::Failed
                                   : std::find(c.expect.begin(), c.expect.end(), r.outcome) != c.expect.end();
  printExperimentResult(r, robot.config().effectors[c.effector].name, index, count, config.target_run.walk_distance);
  std::fflush(stdout);
  driver.endCase(c);
  return r;
}

}  // namespace self_collision_avoidance
