// Drives effector targets through the running pipeline and classifies what the robot did with
// each (paper Section V): the engine of scripts/random_targets and scripts/demo.
//
//   sca_experiment [--cases FILE] [--n N] [--seed S] [--csv FILE] [--label TEXT] [--time-limit S]
//                  [--cores [--no-avoidance] [--trace FILE]]
//
// --cases: a YAML list of scripted cases (config/demo_cases.yaml) run first; --n: that many
// random targets after them, one at a time for a random arm, drawn from the arm's workspace box
// (target_run.h: effectorWorkspaceBox) which includes the body and space beyond reach. Targets
// are given in the robot's base frame and published in the root frame on <effector>/target;
// between targets the target is dropped (<effector>/clear_target) and the arm returns to rest.
// Parameters: config/experiment.yaml (loaded as ~experiment by the launch files). Ends with the
// line "targets: N reached: A walked: B interval: C out_of_reach: O failed: F
// red_zone_entries: R min_distance_mm: D". Exit status 0 when every scripted case behaved as it
// expects and no random target failed.
// --cores: the same cases, samples and judgement on the nodelets' cores in closed loop in this
// process (closed_loop.h), without the pipeline; --no-avoidance (only with --cores) disables the
// avoidance there. Each case starts from the rest posture. --time-limit: seconds instead of
// target_run.time_limit. --trace (only with --cores): a CSV of every scored run, one row per
// trace_period (config/experiment.yaml; whole control periods) and one for the sample that finished
// the run: where the effector is, its commanded target and task interval, the closest pair, the
// zone, the avoidance flags the run is judged by, the walking DOFs and every DOF at a limit; to
// see why a target failed (e.g. one replayed alone with --n 0 --cases).
#include "sca_experiment/pipeline_target_driver.h"

#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/experiment/core_target_driver.h>
#include <self_collision_avoidance/experiment/experiment_cases.h>
#include <self_collision_avoidance/experiment/experiment_results.h>
#include <self_collision_avoidance/experiment/experiment_run.h>
#include <self_collision_avoidance/experiment/experiment_setup.h>
#include <self_collision_avoidance/experiment/experiment_trace.h>
#include <self_collision_avoidance/ros/robot_loader.h>

#include <ros/ros.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;

namespace
{
struct Options
{
  std::string cases_file, csv, trace, label = "run";
  bool cores = false, avoidance = true;
  double time_limit = 0.0;  // 0: config/experiment.yaml's
  int n = 0;
  unsigned seed = 1;
};

// Bounds of the command-line numbers: the largest --n (an int count of targets) and --seed (the
// 32 bits of a std::mt19937 seed).
constexpr double kMaxRandomCases = std::numeric_limits<int>::max();
constexpr double kMaxSeed = std::numeric_limits<std::uint32_t>::max();

void usage()
{
  std::fprintf(stderr, "usage: sca_experiment [--cases FILE] [--n N] [--seed S] [--csv FILE] [--label TEXT] "
                       "[--time-limit S] [--cores [--no-avoidance] [--trace FILE]]\n");
}

// False on a usage error (printed); a missing or bad value exits with status 2 at once.
bool parseOptions(int argc, char** argv, Options& o)
{
  if (sca::printHelpIfAsked(argc, argv,
                             "usage: sca_experiment [--cases FILE] [--n N] [--seed S] [--csv FILE] [--label TEXT]\n"
                             "                      [--time-limit S] [--cores [--no-avoidance] [--trace FILE]]\n"
                             "The paper's random-target experiment (run by scripts/random_targets and scripts/demo):\n"
                             "the cases of --cases, then N random targets of seed S, each classed (reached, walked,\n"
                             "interval, out_of_reach, failed); --cores runs the cores in closed loop without ROS,\n"
                             "otherwise it drives the running pipeline.\n"))
    std::exit(0);
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc)
      {
        usage();
        std::exit(2);
      }
      return argv[++i];
    };
    // A whole number in [0, max]; a bad one is a usage error, as a missing value.
    auto whole = [&](double max) {
      try
      {
        return sca::parseWholeNumberArgument(a, value(), 0.0, max);
      }
      catch (const sca::ConfigError& e)
      {
        std::fprintf(stderr, "sca_experiment: %s\n", e.what());
        usage();
        std::exit(2);
      }
    };
    if (a == "--cases")
      o.cases_file = value();
    else if (a == "--n")  // 0: only the --cases
      o.n = static_cast<int>(whole(kMaxRandomCases));
    else if (a == "--seed")
      o.seed = static_cast<unsigned>(whole(kMaxSeed));
    else if (a == "--csv")
      o.csv = value();
    else if (a == "--label")
      o.label = value();
    else if (a == "--trace")
      o.trace = value();
    else if (a == "--cores")
      o.cores = true;
    else if (a == "--time-limit")
    {
      try
      {
        o.time_limit = sca::parsePositiveArgument(a, value());
      }
      catch (const sca::ConfigError& e)
      {
        std::fprintf(stderr, "sca_experiment: %s\n", e.what());
        usage();
        return false;
      }
    }
    else if (a == "--no-avoidance")  // the pipeline's is the launch argument avoidance:=false
      o.avoidance = false;
    else
    {
      usage();
      return false;
    }
  }
  return true;
}

// Runs the cases while ROS is up; false if one did not behave as expected. Stops early when the
// pipeline stops: the results so far, then the error.
bool runCases(sca::TargetDriver& driver, sca::ExperimentRobot& robot, const sca::ExperimentConfig& config,
              const std::vector<sca::ExperimentCase>& cases, std::vector<sca::ExperimentResult>& results)
{
  bool ok = true;
  try
  {
    for (std::size_t i = 0; i < cases.size() && ros::ok(); ++i)
    {
      if (!cases[i].description.empty())
        std::printf("[experiment] %s: %s\n", cases[i].name.c_str(), cases[i].description.c_str());
      results.push_back(sca::runExperimentCase(driver, robot, config, cases[i], static_cast<int>(i + 1),
                                               static_cast<int>(cases.size())));
      ok = ok && results.back().as_expected;
    }
  }
  catch (const std::runtime_error& e)
  {
    std::fprintf(stderr, "sca_experiment: %s\n", e.what());
    ok = false;
  }
  return ok;
}

int runExperiment(const Options& o)
{
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  ros::AsyncSpinner spinner(1);  // one thread: the callbacks never run concurrently
  spinner.start();
  try
  {
    const sca::LoadedRobot robot = sca::loadRobot(nh);
    XmlRpc::XmlRpcValue experiment_param;
    if (!pnh.getParam("experiment", experiment_param))
      throw std::runtime_error("parameter '" + pnh.resolveName("experiment") +
                               "' (config/experiment.yaml) is not set");
    // The drivers read it as they run: --time-limit below applies to every run.
    sca::ExperimentConfig config = sca::parseExperimentConfig(sca::toYaml(experiment_param), "experiment");
    sca::ExperimentRobot experiment_robot(robot.model, robot.config, robot.yaml, config.reach_search);
    sca::PipelineTargetDriver pipeline(nh, experiment_robot, config);
    std::vector<sca::ExperimentCase> cases;
    if (!o.cases_file.empty())
      cases = sca::loadExperimentCases(o.cases_file, experiment_robot);
    for (const sca::ExperimentCase& c : sca::randomExperimentCases(experiment_robot, config, o.n, o.seed))
      cases.push_back(c);
    if (!o.avoidance && !o.cores)
      throw std::runtime_error("--no-avoidance needs --cores (the pipeline's switch is the launch argument avoidance)");
    if (!o.trace.empty() && !o.cores)
      throw std::runtime_error("--trace needs --cores (a pipeline run is recorded with random_targets --record)");
    if (o.time_limit > 0.0)
      config.target_run.time_limit = o.time_limit;
    std::unique_ptr<sca::ExperimentTrace> trace;
    if (!o.trace.empty())
      trace = std::make_unique<sca::ExperimentTrace>(o.trace, experiment_robot.model());
    std::unique_ptr<sca::CoreTargetDriver> cores;
    if (o.cores)
      cores = std::make_unique<sca::CoreTargetDriver>(experiment_robot, config, o.avoidance, trace.get());
    else if (!pipeline.waitForPipeline(60.0))
      throw std::runtime_error("the pipeline did not come up (joint_states, avoidance_state, target subscribers)");
    sca::TargetDriver& driver = cores ? static_cast<sca::TargetDriver&>(*cores) : pipeline;
    std::vector<sca::ExperimentResult> results;
    const bool ok = runCases(driver, experiment_robot, config, cases, results);
    if (!o.cores)
      std::printf("[experiment] %ld joint states received, %ld gaps (joint states dropped on the way to this node)\n",
                  pipeline.samples(), pipeline.missedSamples());
    sca::printExperimentSummary(results, o.csv, o.label);
    std::fflush(stdout);  // the summary is out even if something fails on the way out
    return ok && results.size() == cases.size() ? 0 : 1;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "sca_experiment: %s\n", e.what());
    return 1;
  }
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "sca_experiment");
  Options options;
  if (!parseOptions(argc, argv, options))
    return 2;
  return runExperiment(options);
}
