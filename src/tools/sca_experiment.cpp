// Drives effector targets through the running pipeline and classifies what the robot did with
// each (paper Section V; issue 7): the engine of scripts/random_targets and scripts/demo.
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
#include <self_collision_avoidance/AvoidanceState.h>
#include <self_collision_avoidance/TaskIntervals.h>
#include <self_collision_avoidance/simulation/closed_loop.h>
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/joint_name_map.h>
#include <self_collision_avoidance/simulation/kinematic_sim.h>
#include <self_collision_avoidance/kinematics.h>
#include <self_collision_avoidance/motion_control.h>
#include <self_collision_avoidance/ros/robot_loader.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/ros/wall_throttle.h>
#include <self_collision_avoidance/experiment/target_run.h>

#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Empty.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace sca = self_collision_avoidance;

namespace
{
constexpr double kSameTarget = 1e-9;   // m: the avoidance reports the target this experiment sent
constexpr std::uint32_t kQueue = 1000;  // messages per subscription (a few wall-clock ms of lockstep)

struct Case
{
  std::string name;
  std::string description;
  int effector = 0;                        // index into RobotConfig::effectors
  std::optional<Eigen::Vector3d> via;      // base frame: reached first, not scored
  Eigen::Vector3d target;                  // base frame
  std::vector<sca::TargetOutcome> expect;  // empty: anything but failed
};

struct Result
{
  Case c;
  sca::TargetOutcome outcome;
  std::string reason;
  double error, min_distance, settle_time, walked;
  bool red_zone;
  bool as_expected;
  std::string limits;  // the DOFs of the effector's arm at a position limit when it settled ("" none)
  double nearest_reachable;    // m: the proof of out_of_reach, from the settled posture (NaN: not asked)
  // out_of_reach only (else NaN, false): a search from the rest posture, the base as settled ...
  double reachable_from_rest;  // m: ... ends this far from the target,
  double rest_search_distance; // m: ... at a posture this far from self-collision (self distance),
  bool closer_from_rest;       // ... more than reach_tolerance closer, outside the yellow zone
};

std::string millimetres(double metres)
{
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f", 1000.0 * metres);
  return text;
}

sca::TargetOutcome outcomeFromName(const std::string& name, const std::string& path)
{
  for (auto o : {sca::TargetOutcome::Reached, sca::TargetOutcome::Walked, sca::TargetOutcome::Interval,
                 sca::TargetOutcome::OutOfReach, sca::TargetOutcome::Failed})
    if (name == sca::targetOutcomeName(o))
      return o;
  throw sca::ConfigError(path + ": unknown outcome '" + name + "'");
}

class Experiment
{
public:
  Experiment(ros::NodeHandle& nh, const sca::LoadedRobot& robot, const YAML::Node& experiment)
    : robot_(robot)
    , model_(*robot.model)
    , names_(model_)
    , state_(model_.makeState())
    , distance_(model_, robot.config.capsules, robot.config.zones)
    , distance_result_(distance_.makeResult())
  {
    run_config_ = sca::parseTargetRunConfig(sca::requireNode(experiment, "target_run", "experiment"),
                                            "experiment.target_run");
    const YAML::Node sampling = sca::requireNode(experiment, "sampling", "experiment");
    workspace_samples_ = static_cast<int>(sca::requirePositive(sampling, "workspace_samples", "experiment.sampling"));
    workspace_margin_ = sca::requireNonNegative(sampling, "workspace_margin", "experiment.sampling");
    interval_epsilon_ = sca::requirePositive(experiment, "interval_epsilon", "experiment");
    rest_time_limit_ = sca::requirePositive(experiment, "rest_time_limit", "experiment");
    limit_tolerance_ = sca::requirePositive(experiment, "joint_limit_tolerance", "experiment");
    stall_timeout_ = sca::requirePositive(experiment, "stall_timeout", "experiment");
    republish_period_ = sca::requirePositive(experiment, "republish_period", "experiment");
    trace_period_ = sca::requirePositive(experiment, "trace_period", "experiment");
    reach_search_ = sca::parseReachSearchConfig(sca::requireNode(experiment, "reach_search", "experiment"),
                                                "experiment.reach_search");

    const sca::MotionControlConfig control =
        sca::parseMotionControlConfig(robot.yaml["motion_control"], model_, "motion_control");
    for (int d : {control.walking.x_dof, control.walking.y_dof, control.walking.yaw_dof})
      if (d >= 0)
        walking_dofs_.push_back(d);
    // The base: the link the walking DOFs carry, i.e. the deepest child of their joints (the
    // root without walking DOFs).
    base_link_ = model_.rootLink();
    for (const sca::Joint& j : model_.joints())
      if (std::find(walking_dofs_.begin(), walking_dofs_.end(), j.dof) != walking_dofs_.end() &&
          isAncestor(base_link_, j.child_link))
        base_link_ = j.child_link;
    period_ = 1.0 / sca::parseKinematicSimConfig(robot.yaml["simulation"], "simulation").rate;
    for (int d = 0; d < model_.dofCount(); ++d)
      all_dofs_.push_back(d);
    // Per effector: the DOFs of its arm, i.e. those that move it and no other effector (the
    // body DOFs, shared by the arms, have small ranges and sit at a limit for reachable targets
    // too; the walking DOFs have no effective limit).
    for (const sca::Effector& e : robot.config.effectors)
    {
      effector_dofs_.emplace_back();
      for (int d = 0; d < model_.dofCount(); ++d)
      {
        bool own = model_.dofMovesLink(d, e.link_index);
        for (const sca::Effector& other : robot.config.effectors)
          if (other.link_index != e.link_index && model_.dofMovesLink(d, other.link_index))
            own = false;
        if (own)
          effector_dofs_.back().push_back(d);
      }
      // The DOFs the proof of out_of_reach may move: all that move the effector but walking.
      reach_dofs_.emplace_back();
      for (int d = 0; d < model_.dofCount(); ++d)
        if (model_.dofMovesLink(d, e.link_index) &&
            std::find(walking_dofs_.begin(), walking_dofs_.end(), d) == walking_dofs_.end())
          reach_dofs_.back().push_back(d);
    }
    model_.forwardKinematics(robot.config.rest_posture, state_);
    base_at_rest_ = state_.link_poses[base_link_];

    for (const sca::Effector& e : robot.config.effectors)
    {
      target_pubs_.push_back(nh.advertise<geometry_msgs::PointStamped>(e.name + "/" + sca::names::kTargetSuffix, 1, true));
      clear_pubs_.push_back(nh.advertise<std_msgs::Empty>(e.name + "/" + sca::names::kClearTargetSuffix, 1));
    }
    // Deep queues: in lockstep the pipeline may outrun this process for a while.
    joint_sub_ = nh.subscribe<sensor_msgs::JointState>(
        sca::names::kJointStates, kQueue,
        boost::function<void(const sensor_msgs::JointStateConstPtr&)>(
            [this](const sensor_msgs::JointStateConstPtr& m) { onJointState(*m); }),
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    state_sub_ = nh.subscribe<sca::AvoidanceState>(
        sca::names::kAvoidanceState, kQueue,
        boost::function<void(const sca::AvoidanceStateConstPtr&)>([this](const sca::AvoidanceStateConstPtr& m) {
          avoidance_ = m;
        }),
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    interval_sub_ = nh.subscribe<sca::TaskIntervals>(
        sca::names::kTaskIntervals, kQueue,
        boost::function<void(const sca::TaskIntervalsConstPtr&)>([this](const sca::TaskIntervalsConstPtr& m) {
          onTaskIntervals(m);
        }),
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    stop_sub_ = nh.subscribe<std_msgs::Bool>(
        sca::names::kEmergencyStop, 1,
        boost::function<void(const std_msgs::BoolConstPtr&)>([this](const std_msgs::BoolConstPtr& m) {
          emergency_stop_ = m->data;
        }));
  }

  // The subscriptions first: the spinner thread keeps running callbacks into this object until
  // each is shut down (shutdown() waits for a callback in flight), and members such as mutex_
  // are declared after them, so without this they were destroyed while a callback could still
  // use them. The pipeline publishes joint states until the launch ends: a CI run of the N = 120
  // rostest once aborted here with "malloc(): smallbin double linked list corrupted".
  ~Experiment()
  {
    joint_sub_.shutdown();
    state_sub_.shutdown();
    interval_sub_.shutdown();
    stop_sub_.shutdown();
  }

  std::vector<Case> loadCases(const std::string& file) const
  {
    const YAML::Node root = sca::loadYamlFile(file);
    const YAML::Node list = sca::requireNode(root, "cases", file);
    std::vector<Case> cases;
    for (std::size_t i = 0; i < list.size(); ++i)
    {
      const std::string path = file + ": cases[" + std::to_string(i) + "]";
      Case c;
      c.name = sca::requireString(list[i], "name", path);
      c.description = list[i]["description"] ? list[i]["description"].as<std::string>() : "";
      c.effector = effectorIndex(sca::requireString(list[i], "effector", path), path);
      if (list[i]["via"])
        c.via = sca::requireVector3(list[i], "via", path);
      c.target = sca::requireVector3(list[i], "target", path);
      if (list[i]["expect"])
        for (std::size_t k = 0; k < list[i]["expect"].size(); ++k)
          c.expect.push_back(outcomeFromName(list[i]["expect"][k].as<std::string>(), path + ".expect"));
      cases.push_back(c);
    }
    return cases;
  }

  std::vector<Case> randomCases(int n, unsigned seed) const
  {
    std::mt19937 rng(seed);
    std::vector<int> fixed = walking_dofs_;
    // The body DOFs (everything that moves the base link's children but not an arm alone) stay at
    // rest too: the box is the arm's reach from the resting body.
    for (int d = 0; d < model_.dofCount(); ++d)
      if (model_.dofMovesLink(d, robot_.config.effectors[0].link_index) &&
          robot_.config.effectors.size() > 1 && model_.dofMovesLink(d, robot_.config.effectors[1].link_index))
        fixed.push_back(d);
    std::vector<Eigen::AlignedBox3d> boxes;
    for (const sca::Effector& e : robot_.config.effectors)
    {
      boxes.push_back(sca::effectorWorkspaceBox(model_, e.link_index, robot_.config.rest_posture, fixed,
                                                workspace_samples_, workspace_margin_, rng));
      const Eigen::AlignedBox3d& b = boxes.back();
      std::printf("[experiment] %s targets from the box [%.2f %.2f] x [%.2f %.2f] x [%.2f %.2f] m (base frame)\n",
                  e.name.c_str(), b.min().x(), b.max().x(), b.min().y(), b.max().y(), b.min().z(), b.max().z());
    }
    std::uniform_int_distribution<int> which(0, static_cast<int>(boxes.size()) - 1);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Case> cases;
    for (int i = 0; i < n; ++i)
    {
      Case c;
      c.effector = which(rng);
      const Eigen::AlignedBox3d& b = boxes[c.effector];
      for (int k = 0; k < 3; ++k)
        c.target[k] = b.min()[k] + unit(rng) * (b.max()[k] - b.min()[k]);
      c.name = "random_" + std::to_string(i + 1);
      cases.push_back(c);
    }
    return cases;
  }

  // Waits for the pipeline: joint states, the avoidance state and a subscriber on every target.
  bool waitForPipeline(double timeout)
  {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::ok() && ros::WallTime::now() < end)
    {
      bool subscribed = true;
      for (auto& p : target_pubs_)
        subscribed = subscribed && p.getNumSubscribers() > 0;
      if (have_state_ && avoidance_ && subscribed)
        return true;
      ros::WallDuration(0.01).sleep();
    }
    return false;
  }

  // --time-limit: instead of target_run.time_limit (config/experiment.yaml), e.g. to see how long
  // a slow target takes to settle.
  void setTimeLimit(double seconds) { run_config_.time_limit = seconds; }

  // --trace: from now on every scored run on the cores is written to `path` (useCores() first).
  void setTrace(const std::string& path)
  {
    trace_.open(path);
    if (!trace_)
      throw std::runtime_error("cannot write the trace " + path);
    trace_ << std::setprecision(10);
    trace_ << "name,time_s,effector_x,effector_y,effector_z,error_m,commanded_x,commanded_y,commanded_z,"
              "displacement_x,displacement_y,displacement_z,min_distance_m,zone,link_a,link_b,avoidance_active,"
              "interval_active,base_x,base_y,base_yaw,dofs_at_limit\n";
  }

  // From now on the cases run on the nodelets' cores in closed loop in this process
  // (closed_loop.h), not through the pipeline; every case starts from the rest posture (the
  // pipeline returns the arm to rest between targets).
  void useCores(bool avoidance_enabled)
  {
    sca::CollisionAvoidanceParams avoidance =
        sca::parseCollisionAvoidanceParams(robot_.yaml, model_, robot_.config);
    avoidance.enabled = avoidance_enabled;
    // The avoidance-off comparison counts the red-zone entries the method prevents: nothing
    // may stop the run there (as the pipeline's red_zone_stop:=false).
    avoidance.red_zone_stop = avoidance_enabled;
    cores_ = std::make_unique<sca::ClosedLoop>(
        robot_.model, robot_.config,
        sca::parseMotionControlConfig(robot_.yaml["motion_control"], model_, "motion_control"), avoidance,
        sca::parseKinematicSimConfig(robot_.yaml["simulation"], "simulation"));
    core_targets_.resize(robot_.config.effectors.size());
    trace_every_ = std::max(1L, std::lround(trace_period_ / cores_->period()));
  }

  Result runCase(const Case& c, int index, int count)
  {
    if (cores_)
      cores_->reset();
    if (c.via && !(cores_ ? goToOnCores(c.effector, *c.via, nullptr) : goTo(c.effector, *c.via, nullptr)))
      std::printf("[experiment] %s: the via point was not reached; scoring from where the arm is\n", c.name.c_str());
    sca::TargetRun run(run_config_, Eigen::Vector3d::Zero());
    trace_name_ = c.name;
    if (cores_)
      goToOnCores(c.effector, c.target, &run);
    else
      goTo(c.effector, c.target, &run);
    Result r{c, run.outcome(), run.reason(), run.error(), run.minDistance(), run.settleTime(), run.walkedDistance(),
             run.redZoneEntered(), false, limitNames(), run.nearestReachable(),
             std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(), false};
    // The proof is local: another posture of the arm may come closer. From the rest posture, with
    // the base where it settled, is the one other start measured (reported, not judged); a
    // posture it finds inside the yellow zone is not one the avoidance would allow.
    if (r.outcome == sca::TargetOutcome::OutOfReach)
    {
      const sca::ReachSearchResult rest = nearestReachable(c.effector, finalPosture(), run.target(), true);
      r.reachable_from_rest = rest.distance;
      r.rest_search_distance = selfDistance(rest.q);
      r.closer_from_rest = r.error - r.reachable_from_rest >= run_config_.reach_tolerance &&
                           r.rest_search_distance >= robot_.config.zones.yellow_zone;
    }
    r.as_expected = c.expect.empty() ? r.outcome != sca::TargetOutcome::Failed
                                     : std::find(c.expect.begin(), c.expect.end(), r.outcome) != c.expect.end();
    std::printf("[%3d/%d] %-22s %-9s target (%6.3f %6.3f %6.3f) %-12s error %7.1f mm  min distance %6.1f mm  "
                "settled %5.2f s%s%s%s%s%s\n",
                index, count, c.name.c_str(), robot_.config.effectors[c.effector].name.c_str(), c.target.x(),
                c.target.y(), c.target.z(), sca::targetOutcomeName(r.outcome), 1000.0 * r.error,
                1000.0 * r.min_distance, r.settle_time, r.walked > run_config_.walk_distance ? "  walked" : "",
                r.red_zone ? "  RED ZONE" : "", r.limits.empty() ? "" : ("  at limit: " + r.limits).c_str(),
                r.closer_from_rest ? ("  from rest: " + millimetres(r.reachable_from_rest) + " mm").c_str() : "",
                r.reason.empty() ? "" : ("  (" + r.reason + ")").c_str());
    std::fflush(stdout);
    if (cores_)
      return r;  // the next case starts from rest (ClosedLoop::reset)
    // Back to rest for the next target (not scored).
    armGate(c.effector, false, Eigen::Vector3d::Zero());
    clear_pubs_[c.effector].publish(std_msgs::Empty());
    settle(c.effector, rest_time_limit_);
    return r;
  }

  // Joint states that arrived with a gap larger than one period (dropped on the way here).
  long missedSamples() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return missed_;
  }
  long samples() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }

private:
  // The names of `dofs`, separated by '+' (a CSV field).
  std::string dofNames(const std::vector<int>& dofs) const
  {
    std::string names;
    for (int d : dofs)
      names += (names.empty() ? "" : "+") + model_.dofs()[static_cast<std::size_t>(d)].name;
    return names;
  }

  // The DOFs of the arm at a position limit in the sample that finished the last run.
  std::string limitNames() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return dofNames(final_limits_);
  }

  // One row of --trace: the sample the run was judged by and what the avoidance commanded.
  void writeTrace(const sca::TargetRunSample& s, const Eigen::Vector3d& target, const sca::AvoidanceOutput& a,
                  int effector)
  {
    const std::size_t e = static_cast<std::size_t>(effector);
    const Eigen::Vector3d& c = a.commanded_targets[e];
    const Eigen::Vector3d& d = a.intervals[e].displacement;
    const std::string limits = dofNames(sca::dofsAtLimit(model_, cores_->q(), all_dofs_, limit_tolerance_));
    trace_ << trace_name_ << ',' << s.time << ',' << s.effector.x() << ',' << s.effector.y() << ','
           << s.effector.z() << ',' << (target - s.effector).norm() << ',' << c.x() << ',' << c.y() << ',' << c.z()
           << ',' << d.x() << ',' << d.y() << ',' << d.z() << ',' << s.min_distance << ','
           << sca::zoneName(s.zone) << ',' << (a.link_a >= 0 ? model_.linkName(a.link_a) : "") << ','
           << (a.link_b >= 0 ? model_.linkName(a.link_b) : "") << ',' << (s.avoidance_active ? 1 : 0) << ','
           << (s.interval_active ? 1 : 0) << ',' << s.base.x() << ',' << s.base.y() << ',' << s.base.z() << ','
           << limits << '\n';
  }

  // The nearest the effector can come to `target` without walking (target_run.h,
  // nearestReachable): searched from q (the proof of out_of_reach), or, from_rest, from the rest
  // posture with the base where q has it.
  sca::ReachSearchResult nearestReachable(int effector, const Eigen::VectorXd& q, const Eigen::Vector3d& target,
                                          bool from_rest = false) const
  {
    Eigen::VectorXd start = q;
    if (from_rest)
    {
      start = robot_.config.rest_posture;
      for (int d : walking_dofs_)
        start[d] = q[d];
    }
    const std::size_t e = static_cast<std::size_t>(effector);
    return sca::nearestReachable(model_, robot_.config.effectors[e].link_index, target, reach_dofs_[e], {start},
                                 reach_search_);
  }

  // m, the smallest distance between the robot's segments at q (the self distance's).
  double selfDistance(const Eigen::VectorXd& q)
  {
    sca::KinematicState state = model_.makeState();
    model_.forwardKinematics(q, state);
    distance_.compute(state, distance_result_);
    return distance_result_.minimum.distance;
  }

  // The configuration of the sample that finished the last run.
  Eigen::VectorXd finalPosture() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return final_q_;
  }

  int effectorIndex(const std::string& name, const std::string& path) const
  {
    for (std::size_t i = 0; i < robot_.config.effectors.size(); ++i)
      if (robot_.config.effectors[i].name == name)
        return static_cast<int>(i);
    throw sca::ConfigError(path + ".effector: unknown effector '" + name + "'");
  }

  bool isAncestor(int ancestor, int link) const
  {
    for (int l = link; l >= 0; l = model_.parentLink(l))
      if (l == ancestor)
        return true;
    return false;
  }

  // The root-frame point of a base-frame target, with the base at `base_pose` (root frame).
  Eigen::Vector3d toRoot(const Eigen::Isometry3d& base_pose, const Eigen::Vector3d& base_target) const
  {
    return base_pose * (base_at_rest_.inverse() * base_target);
  }

  // The run of goTo on the cores: the same target, samples and judgement, one per control period.
  bool goToOnCores(int effector, const Eigen::Vector3d& base_target, sca::TargetRun* scored)
  {
    const Eigen::Vector3d target = toRoot(cores_->linkPose(base_link_), base_target);
    const sca::NearestReachableDistance nearest = [this, effector, target] {
      return nearestReachable(effector, cores_->q(), target).distance;
    };
    sca::TargetRun own(run_config_, target, nearest);
    sca::TargetRun& run = scored ? *scored : own;
    if (scored)
      *scored = sca::TargetRun(run_config_, target, nearest);
    const int link = robot_.config.effectors[static_cast<std::size_t>(effector)].link_index;
    const std::vector<int>& arm = effector_dofs_[static_cast<std::size_t>(effector)];
    for (std::size_t e = 0; e < core_targets_.size(); ++e)
      core_targets_[e] = {static_cast<int>(e) == effector, target};
    long cycle = 0;
    while (!run.finished())  // a run finishes by itself at its time limit
    {
      cores_->step(core_targets_);
      const sca::AvoidanceOutput& a = cores_->avoidance();
      const sca::TaskInterval& interval = a.intervals[static_cast<std::size_t>(effector)];
      sca::TargetRunSample s;
      s.time = cores_->time();
      s.effector = cores_->state().link_poses[link].translation();
      s.base.setZero();
      for (std::size_t k = 0; k < walking_dofs_.size() && k < 3; ++k)
        s.base[k] = cores_->q()[walking_dofs_[k]];
      s.min_distance = a.min_distance;
      s.zone = a.zone;
      s.emergency_stop = a.emergency_stop;
      s.avoidance_active = sca::avoidanceActive(a.virtual_force.norm(), a.delta_q_norm);
      s.interval_active = sca::intervalNonZero(interval.lower, interval.upper, interval_epsilon_);
      run.add(s);
      if (run.finished())
      {
        final_limits_ = sca::dofsAtLimit(model_, cores_->q(), arm, limit_tolerance_);
        final_q_ = cores_->q();
      }
      if (scored && trace_.is_open() && (cycle % trace_every_ == 0 || run.finished()))
        writeTrace(s, target, a, effector);
      ++cycle;
    }
    return run.outcome() == sca::TargetOutcome::Reached || run.outcome() == sca::TargetOutcome::Walked;
  }

  // Publishes the target and feeds `run` (or a run of its own) until it finishes.
  bool goTo(int effector, const Eigen::Vector3d& base_target, sca::TargetRun* scored)
  {
    Eigen::Isometry3d base_pose;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      base_pose = last_base_pose_;
    }
    const Eigen::Vector3d target = toRoot(base_pose, base_target);
    // Asked from onJointState, under mutex_, when q_ is the sample's configuration.
    const sca::NearestReachableDistance nearest = [this, effector, target] {
      return nearestReachable(effector, q_, target).distance;
    };
    sca::TargetRun own(run_config_, target, nearest);
    sca::TargetRun& run = scored ? *scored : own;
    if (scored)
      *scored = sca::TargetRun(run_config_, target, nearest);
    geometry_msgs::PointStamped msg;
    // Stamp zero ("now", the latest transform): the target is in the root frame, and this
    // process's clock may lag the simulated time (it reads /clock behind a queue of joint states;
    // a lagging stamp was refused as stale and the run waited for ever).
    msg.header.stamp = ros::Time(0);
    msg.header.frame_id = model_.linkName(model_.rootLink());
    msg.point.x = target.x();
    msg.point.y = target.y();
    msg.point.z = target.z();
    armGate(effector, true, target);
    target_pubs_[effector].publish(msg);
    waitFor(run, effector, [&] { target_pubs_[effector].publish(msg); });
    return run.outcome() == sca::TargetOutcome::Reached || run.outcome() == sca::TargetOutcome::Walked;
  }

  // Waits until the effector has settled wherever it goes (the rest posture after a drop).
  void settle(int effector, double time_limit)
  {
    sca::TargetRunConfig config = run_config_;
    config.time_limit = time_limit;
    sca::TargetRun run(config, Eigen::Vector3d::Zero());
    waitFor(run, effector, [&] { clear_pubs_[effector].publish(std_msgs::Empty()); });
  }

  // The run is fed only from the joint states from the cycle on which the avoidance reports the
  // effector's new target (or, want_target false, no target): the motion starts there, and the
  // robot standing still before the pipeline has the target is not "settled".
  void armGate(int effector, bool want_target, const Eigen::Vector3d& target)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    gate_pending_ = true;
    gate_effector_ = effector;
    gate_want_target_ = want_target;
    gate_target_ = target;
  }

  void onTaskIntervals(const sca::TaskIntervalsConstPtr& m)
  {
    intervals_ = m;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!gate_pending_)
      return;
    for (const auto& i : m->intervals)
    {
      if (i.effector != robot_.config.effectors[static_cast<std::size_t>(gate_effector_)].name)
        continue;
      const Eigen::Vector3d t(i.target.x, i.target.y, i.target.z);
      if (gate_want_target_ ? (i.has_target && (t - gate_target_).norm() < kSameTarget) : !i.has_target)
      {
        gate_pending_ = false;
        gate_stamp_ = m->header.stamp;
      }
    }
  }

  // Feeds `run` from the joint-state callback until it finishes. Until the avoidance reports the
  // new target (the gate), `publish` sends it again every republish_period (wall clock), as an
  // operator would: a message can be lost (queues of one) or refused.
  void waitFor(sca::TargetRun& run, int effector, const std::function<void()>& publish)
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      active_ = &run;
      active_effector_ = effector;
    }
    long seen = -1;
    ros::WallTime last_progress = ros::WallTime::now();
    ros::WallTime published = last_progress;
    const ros::WallTime first_published = last_progress;
    for (bool done = false; ros::ok() && !done;)
    {
      ros::WallDuration(0.001).sleep();
      std::lock_guard<std::mutex> lock(mutex_);
      done = run.finished();
      const ros::WallTime now = ros::WallTime::now();
      if (gate_pending_ && (now - published).toSec() > republish_period_)
      {
        if ((now - first_published).toSec() > stall_timeout_)
        {
          // Not the pipeline stopping (that is the joint-state check below): it never took this
          // target (or its drop). The target fails; the experiment goes on.
          gate_pending_ = false;
          run.abort("the avoidance did not report the " + std::string(gate_want_target_ ? "target" : "drop") +
                    " within " + std::to_string(stall_timeout_) + " s (wall clock)");
          break;
        }
        publish();
        published = now;
      }
      if (samples_ != seen)
      {
        seen = samples_;
        last_progress = ros::WallTime::now();
      }
      else if ((ros::WallTime::now() - last_progress).toSec() > stall_timeout_)
      {
        active_ = nullptr;
        throw std::runtime_error("no joint states for " + std::to_string(stall_timeout_) +
                                 " s (wall clock) after the one stamped " + std::to_string(last_stamp_.toSec()) +
                                 ": the pipeline stopped");
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    active_ = nullptr;
  }

  void onJointState(const sensor_msgs::JointState& msg)
  {
    std::string error;
    if (!names_.read(msg.name, msg.position, q_, error))
    {
      SCA_WALL_THROTTLE(ROS_ERROR, sca::kRepeatedLogPeriod, "sca_experiment: joint_states refused: %s", error.c_str());
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    model_.forwardKinematics(q_, state_);
    last_base_pose_ = state_.link_poses[base_link_];
    have_state_ = true;
    ++samples_;
    if (!last_stamp_.isZero() && (msg.header.stamp - last_stamp_).toSec() > 1.5 * period_)
      ++missed_;
    last_stamp_ = msg.header.stamp;
    sca::TargetRun* run = active_;
    if (!run || gate_pending_ || msg.header.stamp < gate_stamp_)
      return;
    sca::TargetRunSample s;
    s.time = msg.header.stamp.toSec();
    s.effector = state_.link_poses[robot_.config.effectors[active_effector_].link_index].translation();
    s.base.setZero();
    for (std::size_t k = 0; k < walking_dofs_.size() && k < 3; ++k)
      s.base[k] = q_[walking_dofs_[k]];
    const sca::AvoidanceStateConstPtr avoidance = avoidance_;
    s.min_distance = avoidance ? avoidance->min_distance : std::numeric_limits<double>::infinity();
    s.zone = avoidance ? static_cast<sca::Zone>(avoidance->zone) : sca::Zone::Free;
    s.emergency_stop = emergency_stop_ || (avoidance && avoidance->emergency_stop);
    s.avoidance_active =
        avoidance && sca::avoidanceActive(std::hypot(avoidance->virtual_force.x, avoidance->virtual_force.y,
                                                     avoidance->virtual_force.z),
                                          avoidance->delta_q_norm);
    s.interval_active = false;
    const sca::TaskIntervalsConstPtr intervals = intervals_;
    if (intervals)
      for (const auto& i : intervals->intervals)
        if (i.effector == robot_.config.effectors[active_effector_].name)
          s.interval_active = sca::intervalNonZero(Eigen::Vector3d(i.lower.x, i.lower.y, i.lower.z),
                                                   Eigen::Vector3d(i.upper.x, i.upper.y, i.upper.z),
                                                   interval_epsilon_);
    const bool was_finished = run->finished();
    run->add(s);
    if (run->finished() && !was_finished)
    {
      final_limits_ =
          sca::dofsAtLimit(model_, q_, effector_dofs_[static_cast<std::size_t>(active_effector_)], limit_tolerance_);
      final_q_ = q_;
    }
  }

  const sca::LoadedRobot& robot_;
  const sca::KinematicModel& model_;
  sca::JointNameMap names_;
  sca::KinematicState state_;
  Eigen::VectorXd q_;
  sca::TargetRunConfig run_config_{};
  int workspace_samples_ = 0;
  double workspace_margin_ = 0.0;
  double interval_epsilon_ = 0.0;
  double rest_time_limit_ = 0.0;
  double limit_tolerance_ = 0.0;
  double stall_timeout_ = 0.0;
  double republish_period_ = 0.0;
  double trace_period_ = 0.0;  // s, simulated time between rows of --trace
  std::ofstream trace_;
  std::string trace_name_;  // the case being traced
  long trace_every_ = 1;  // control periods between rows of --trace (trace_period rounded)
  std::vector<int> all_dofs_;  // 0 .. dofCount - 1 (--trace lists every DOF at a limit)
  std::vector<int> final_limits_;  // of the sample that finished the last run
  Eigen::VectorXd final_q_;  // of the sample that finished the last run
  std::vector<std::vector<int>> effector_dofs_;
  std::vector<std::vector<int>> reach_dofs_;  // per effector: the DOFs nearestReachable moves
  sca::SelfDistanceCalculator distance_;      // selfDistance: the postures that search finds
  sca::SelfDistanceResult distance_result_;
  sca::ReachSearchConfig reach_search_{};
  double period_ = 0.0;  // s, of the joint states (simulation.rate)
  ros::Time last_stamp_;
  bool gate_pending_ = false;  // armGate() .. onTaskIntervals()
  int gate_effector_ = 0;
  bool gate_want_target_ = false;
  Eigen::Vector3d gate_target_ = Eigen::Vector3d::Zero();
  ros::Time gate_stamp_;
  long samples_ = 0;
  long missed_ = 0;
  std::vector<int> walking_dofs_;
  int base_link_ = 0;
  Eigen::Isometry3d base_at_rest_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d last_base_pose_ = Eigen::Isometry3d::Identity();
  std::vector<ros::Publisher> target_pubs_, clear_pubs_;
  ros::Subscriber joint_sub_, state_sub_, interval_sub_, stop_sub_;
  sca::AvoidanceStateConstPtr avoidance_;
  sca::TaskIntervalsConstPtr intervals_;
  bool emergency_stop_ = false;
  bool have_state_ = false;
  mutable std::mutex mutex_;  // active_, active_effector_, last_base_pose_: main thread vs callbacks
  sca::TargetRun* active_ = nullptr;
  int active_effector_ = 0;
  std::unique_ptr<sca::ClosedLoop> cores_;  // --cores
  std::vector<sca::EffectorTarget> core_targets_;
};

void printSummary(const std::vector<Result>& results, const std::string& csv, const std::string& label)
{
  std::map<sca::TargetOutcome, std::vector<const Result*>> by_class;
  int red = 0;
  double min_distance = std::numeric_limits<double>::infinity();
  for (const Result& r : results)
  {
    by_class[r.outcome].push_back(&r);
    red += r.red_zone ? 1 : 0;
    min_distance = std::min(min_distance, r.min_distance);
  }
  std::printf("\n%-13s %6s %14s %14s %16s\n", "class", "count", "settle mean s", "error max mm", "min distance mm");
  for (auto o : {sca::TargetOutcome::Reached, sca::TargetOutcome::Walked, sca::TargetOutcome::Interval,
                 sca::TargetOutcome::OutOfReach, sca::TargetOutcome::Failed})
  {
    const auto& list = by_class[o];
    double settle = 0.0, error = 0.0, dmin = std::numeric_limits<double>::infinity();
    int settled = 0;
    for (const Result* r : list)
    {
      if (std::isfinite(r->settle_time))
      {
        settle += r->settle_time;
        ++settled;
      }
      error = std::max(error, r->error);
      dmin = std::min(dmin, r->min_distance);
    }
    if (list.empty())
      std::printf("%-13s %6d %14s %14s %16s\n", sca::targetOutcomeName(o), 0, "-", "-", "-");
    else
      std::printf("%-13s %6zu %14.2f %14.1f %16.1f\n", sca::targetOutcomeName(o), list.size(),
                  settled ? settle / settled : std::nan(""), 1000.0 * error, 1000.0 * dmin);
  }
  if (!csv.empty())
  {
    std::ofstream out(csv);
    out << "label,name,effector_index,target_x,target_y,target_z,outcome,reason,error_m,min_distance_m,settle_time_s,"
           "walked_m,red_zone,as_expected,dofs_at_limit,nearest_reachable_m,reachable_from_rest_m,"
           "rest_search_self_distance_m\n";
    for (const Result& r : results)
      out << label << ',' << r.c.name << ',' << r.c.effector << ',' << r.c.target.x() << ',' << r.c.target.y() << ','
          << r.c.target.z() << ',' << sca::targetOutcomeName(r.outcome) << ",\"" << r.reason << "\"," << r.error << ','
          << r.min_distance << ',' << r.settle_time << ',' << r.walked << ',' << (r.red_zone ? 1 : 0) << ','
          << (r.as_expected ? 1 : 0) << ',' << r.limits << ',' << r.nearest_reachable << ',' << r.reachable_from_rest << ','
          << r.rest_search_distance << '\n';
    std::printf("[experiment] CSV: %s\n", csv.c_str());
  }
  const auto& out_of_reach = by_class[sca::TargetOutcome::OutOfReach];
  if (!out_of_reach.empty())
    std::printf("[experiment] out_of_reach targets that a search from the rest posture (the base where it settled) "
                "gets more than reach_tolerance closer to, outside the yellow zone: %ld of %zu\n",
                static_cast<long>(std::count_if(out_of_reach.begin(), out_of_reach.end(),
                                                [](const Result* r) { return r->closer_from_rest; })),
                out_of_reach.size());
  std::printf("targets: %zu reached: %zu walked: %zu interval: %zu out_of_reach: %zu failed: %zu red_zone_entries: %d "
              "min_distance_mm: %.1f\n",
              results.size(), by_class[sca::TargetOutcome::Reached].size(), by_class[sca::TargetOutcome::Walked].size(),
              by_class[sca::TargetOutcome::Interval].size(), by_class[sca::TargetOutcome::OutOfReach].size(),
              by_class[sca::TargetOutcome::Failed].size(), red, 1000.0 * min_distance);
}

// Bounds of the command-line numbers: the largest --n (an int count of targets) and --seed (the
// 32 bits of a std::mt19937 seed).
constexpr double kMaxRandomCases = std::numeric_limits<int>::max();
constexpr double kMaxSeed = std::numeric_limits<std::uint32_t>::max();

void usage()
{
  std::fprintf(stderr, "usage: sca_experiment [--cases FILE] [--n N] [--seed S] [--csv FILE] [--label TEXT] "
                       "[--time-limit S] [--cores [--no-avoidance] [--trace FILE]]\n");
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "sca_experiment");
  std::string cases_file, csv, trace, label = "run";
  bool cores = false, avoidance = true;
  double time_limit = 0.0;  // 0: config/experiment.yaml's
  int n = 0;
  unsigned seed = 1;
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
      cases_file = value();
    else if (a == "--n")  // 0: only the --cases
      n = static_cast<int>(whole(kMaxRandomCases));
    else if (a == "--seed")
      seed = static_cast<unsigned>(whole(kMaxSeed));
    else if (a == "--csv")
      csv = value();
    else if (a == "--label")
      label = value();
    else if (a == "--trace")
      trace = value();
    else if (a == "--cores")
      cores = true;
    else if (a == "--time-limit")
    {
      try
      {
        time_limit = sca::parsePositiveArgument(a, value());
      }
      catch (const sca::ConfigError& e)
      {
        std::fprintf(stderr, "sca_experiment: %s\n", e.what());
        usage();
        return 2;
      }
    }
    else if (a == "--no-avoidance")  // the pipeline's is the launch argument avoidance:=false
      avoidance = false;
    else
    {
      usage();
      return 2;
    }
  }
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
    Experiment experiment(nh, robot, sca::toYaml(experiment_param));
    std::vector<Case> cases;
    if (!cases_file.empty())
      cases = experiment.loadCases(cases_file);
    for (const Case& c : experiment.randomCases(n, seed))
      cases.push_back(c);
    if (!avoidance && !cores)
      throw std::runtime_error("--no-avoidance needs --cores (the pipeline's switch is the launch argument avoidance)");
    if (!trace.empty() && !cores)
      throw std::runtime_error("--trace needs --cores (a pipeline run is recorded with random_targets --record)");
    if (time_limit > 0.0)
      experiment.setTimeLimit(time_limit);
    if (!trace.empty())
      experiment.setTrace(trace);
    if (cores)
      experiment.useCores(avoidance);
    else if (!experiment.waitForPipeline(60.0))
      throw std::runtime_error("the pipeline did not come up (joint_states, avoidance_state, target subscribers)");
    std::vector<Result> results;
    bool ok = true;
    try
    {
      for (std::size_t i = 0; i < cases.size() && ros::ok(); ++i)
      {
        if (!cases[i].description.empty())
          std::printf("[experiment] %s: %s\n", cases[i].name.c_str(), cases[i].description.c_str());
        results.push_back(experiment.runCase(cases[i], static_cast<int>(i + 1), static_cast<int>(cases.size())));
        ok = ok && results.back().as_expected;
      }
    }
    catch (const std::runtime_error& e)
    {
      // The pipeline stopped: the summary of the targets done so far, then the error.
      std::fprintf(stderr, "sca_experiment: %s\n", e.what());
      ok = false;
    }
    if (!cores)
      std::printf("[experiment] %ld joint states received, %ld gaps (joint states dropped on the way to this node)\n",
                  experiment.samples(), experiment.missedSamples());
    printSummary(results, csv, label);
    std::fflush(stdout);  // the summary is out even if something fails on the way out
    return ok && results.size() == cases.size() ? 0 : 1;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "sca_experiment: %s\n", e.what());
    return 1;
  }
}
