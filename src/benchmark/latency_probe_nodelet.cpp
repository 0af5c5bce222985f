// LatencyProbeNodelet: the measuring end of scripts/bench (the performance suite). Load
// it into the pipeline's nodelet manager (launch/bench.launch) to measure the pipeline as it runs;
// load it standalone to measure the pipeline split over processes (TCPROS).
//
// What it measures over a window of ~duration seconds after ~warmup seconds, every figure from
// message stamps and ros::Time::now() taken first thing in the probe's callbacks:
//   - latency from a joint state to the outputs computed from it: every output carries the stamp
//     of the joint state it was computed from (the simulator stamps joint_states when it steps,
//     just before publishing), so latency = time the probe receives the output - its stamp. This
//     is the publish-to-publish latency plus the delivery to the probe (an upper bound).
//     Topics: self_distance, joint_center (the avoidance output the motion control uses),
//     joint_command (the command computed from that joint state).
//   - missed control deadlines: a control period with no new joint_command. Detected on the
//     arrival times of joint_command: a gap of more than ~deadline_tolerance control periods
//     counts round(gap / period) - 1 missed periods (latency_stats.h, PeriodMonitor); as a
//     percentage of the periods in the window. Gaps longer than ~stall_tolerance periods are
//     also counted apart (stalls, and the periods missed in them). Also reported: joint states that no command was
//     computed from (gaps in the stamps of joint_command) and simulator steps missed (gaps in the
//     stamps of joint_states).
//   - CPU: user + system time of the processes of the nodes ~cpu_nodes (their PIDs asked from
//     each node over its XML-RPC API, getPid; read from /proc/PID/stat) over the window, as a
//     percentage of one core.
//   - zero-copy: whether each received message is one that a publisher in this process noted
//     just before publishing it (benchmark/publish_registry.h: by shared_ptr ownership; the
//     probe installs the registry as the nodelets' publish hook while it is loaded).
// While measuring it moves the targets: every ~target_period seconds the next case of
// ~targets_file (config/demo_cases.yaml format: effector, target) goes out on
// <effector>/target in frame ~target_frame.
// With ~repeat (scripts/soak) a new window starts as soon as one ends, its figures from zero,
// until the nodelet is stopped; every report carries its window_index (0, 1, ...).
//
// Publishes: ~report (std_msgs/String, latched): the report of the last window, YAML; also
// written to ~report_file if that is set. Parameters (defaults in config/bench.yaml): warmup,
// duration, deadline_tolerance, stall_tolerance, repeat, cpu_nodes, targets_file, target_period, target_frame,
// report_file; the
// control period from sca_config/motion_control/control_rate, the simulator's from
// sca_config/simulation/rate.
#include <self_collision_avoidance/config_util.h>
#include <self_collision_avoidance/experiment/latency_stats.h>
#include <self_collision_avoidance/robot_config.h>
#include <self_collision_avoidance/benchmark/publish_registry.h>
#include <self_collision_avoidance/ros/cycle_queue.h>
#include <self_collision_avoidance/ros/topic_names.h>
#include <self_collision_avoidance/SelfDistance.h>

#include <boost/function.hpp>
#include <geometry_msgs/PointStamped.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/network.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>
#include <xmlrpcpp/XmlRpcClient.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace self_collision_avoidance
{
namespace
{
// One output topic: latencies from the joint-state stamp, zero-copy matches.
struct TopicStats
{
  long received = 0;
  long zero_copy = 0;
  std::vector<double> latency_us;
};

// user + system time of a process, s; NaN if it cannot be read.
double processCpuSeconds(int pid)
{
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line))
    return std::nan("");
  const std::size_t end_of_name = line.rfind(')');
  if (end_of_name == std::string::npos)
    return std::nan("");
  std::istringstream fields(line.substr(end_of_name + 2));
  // Fields 3..13 (state .. cmajflt), then utime (14) and stime (15), in clock ticks.
  std::string skip;
  for (int i = 3; i <= 13; ++i)
    fields >> skip;
  double utime = 0.0, stime = 0.0;
  if (!(fields >> utime >> stime))
    return std::nan("");
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// The PID of a ROS node, asked over its XML-RPC slave API (getPid); -1 if unknown.
int nodePid(const std::string& node, std::string& error)
{
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false))
  {
    error = "node " + node + " unknown to the master";
    return -1;
  }
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port))
  {
    error = "node " + node + ": bad URI";
    return -1;
  }
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue pid_args, pid_result;
  pid_args[0] = ros::this_node::getName();
  if (!client.execute("getPid", pid_args, pid_result) || pid_result.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      pid_result.size() < 3 || pid_result[2].getType() != XmlRpc::XmlRpcValue::TypeInt)
  {
    error = "node " + node + ": getPid failed";
    return -1;
  }
  return static_cast<int>(pid_result[2]);
}

// A private parameter that must be a number >= 0.
void readNonNegative(const ros::NodeHandle& pnh, const char* name, double& value)
{
  if (!pnh.getParam(name, value) || !std::isfinite(value) || value < 0.0)
    throw ConfigError(pnh.resolveName(name) + ": missing or not a number >= 0 (defaults: config/bench.yaml)");
}

void emitLatency(YAML::Emitter& out, const std::vector<double>& samples)
{
  const LatencySummary s = summarizeLatencies(samples);
  out << YAML::Key << "latency_us" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "p50" << YAML::Value << s.p50 << YAML::Key << "p99" << YAML::Value << s.p99;
  out << YAML::Key << "max" << YAML::Value << s.max << YAML::EndMap;
}

// zero_copy: the number of received messages that were the published object; only for the
// topics whose publishers note their messages (not joint_states: the simulator does not).
void emitTopic(YAML::Emitter& out, const char* name, const TopicStats& t, bool with_zero_copy = true)
{
  out << YAML::Key << name << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "received" << YAML::Value << t.received;
  if (with_zero_copy)
    out << YAML::Key << "zero_copy" << YAML::Value << t.zero_copy;
  emitLatency(out, t.latency_us);
}
}  // namespace

class LatencyProbeNodelet : public nodelet::Nodelet
{
private:
  struct Target
  {
    std::string effector;
    geometry_msgs::Point point;
  };

  void onInit() override;

public:
  ~LatencyProbeNodelet() override
  {
    // Every callback source first: each shutdown waits for its callback in flight.
    timer_.stop();
    for (ros::Subscriber& s : subscribers_)
      s.shutdown();
    publish_registry::uninstall();
  }

private:
  void readParameters();
  void loadTargets();
  void subscribe();
  void tick(const ros::WallTimerEvent& event);
  void startWindow();
  void finishWindow();
  void resetStats();
  void publishNextTarget();
  double cpuSeconds() const;
  template <class M>
  void record(const char* topic, const boost::shared_ptr<const M>& msg, TopicStats& stats, const ros::Time& now);

  bool stage_topics_ = false;
  bool repeat_ = false;
  long window_index_ = 0;
  double warmup_ = 0.0;
  double duration_ = 0.0;
  double tolerance_ = 0.0;
  double stall_tolerance_ = 0.0;
  double control_period_ = 0.0;
  double sim_period_ = 0.0;
  double target_period_ = 0.0;
  std::string target_frame_;
  std::string report_file_;
  std::vector<std::string> cpu_nodes_;
  std::vector<int> cpu_pids_;
  std::string cpu_error_;
  std::vector<Target> targets_;
  std::size_t next_target_ = 0;
  std::map<std::string, ros::Publisher> target_pubs_;

  std::shared_ptr<CycleQueue> cycle_queue_;  // before the subscriptions on it: destroyed after them
  std::vector<ros::Subscriber> subscribers_;
  ros::Publisher report_pub_;
  ros::WallTimer timer_;
  ros::WallTime started_;
  ros::WallTime last_target_;

  std::mutex mutex_;  // guards everything below
  enum class Phase { Warmup, Measuring, Done } phase_ = Phase::Warmup;
  ros::WallTime window_start_;
  double window_cpu_start_ = 0.0;
  TopicStats joint_states_, self_distance_, joint_center_, joint_command_;
  std::unique_ptr<PeriodMonitor> sim_steps_;         // joint_states stamps
  std::unique_ptr<PeriodMonitor> command_arrivals_;  // joint_command arrival times
  std::unique_ptr<PeriodMonitor> command_stamps_;    // joint_command stamps (joint states used)
};

template <class M>
void LatencyProbeNodelet::record(const char* topic, const boost::shared_ptr<const M>& msg, TopicStats& stats,
                                 const ros::Time& now)
{
  const bool same_object = publish_registry::publishedInThisProcess(topic, msg);
  ++stats.received;
  stats.zero_copy += same_object;
  stats.latency_us.push_back(1e6 * (now - msg->header.stamp).toSec());
}

void LatencyProbeNodelet::onInit()
{
  // From now on the nodelets of this process note what they publish (the warm-up lets messages
  // published before pass).
  publish_registry::install();
  try
  {
    readParameters();
    loadTargets();
    resetStats();
  }
  catch (const std::exception& e)
  {
    NODELET_FATAL("LatencyProbeNodelet: %s", e.what());
    throw;
  }
  const std::size_t expected = static_cast<std::size_t>(duration_ / std::min(control_period_, sim_period_)) + 1;
  for (TopicStats* t : { &joint_states_, &self_distance_, &joint_center_, &joint_command_ })
    t->latency_us.reserve(expected);

  report_pub_ = getPrivateNodeHandle().advertise<std_msgs::String>("report", 1, true);
  subscribe();
  started_ = ros::WallTime::now();
  timer_ = getNodeHandle().createWallTimer(ros::WallDuration(0.1), [this](const ros::WallTimerEvent& ev) { tick(ev); });
  NODELET_INFO("LatencyProbeNodelet: %.1f s warm-up, then %.1f s of measurement; CPU of %zu node(s)", warmup_,
               duration_, cpu_nodes_.size());
}

// The window, the tolerances, the control and simulator periods, the nodes to measure.
void LatencyProbeNodelet::readParameters()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  readNonNegative(pnh, "warmup", warmup_);
  readNonNegative(pnh, "duration", duration_);
  readNonNegative(pnh, "deadline_tolerance", tolerance_);
  readNonNegative(pnh, "stall_tolerance", stall_tolerance_);
  readNonNegative(pnh, "target_period", target_period_);
  if (!(duration_ > 0.0))
    throw ConfigError(pnh.resolveName("duration") + ": must be > 0");
  checkPeriodTolerances(tolerance_, pnh.resolveName("deadline_tolerance"), stall_tolerance_,
                        pnh.resolveName("stall_tolerance"));
  if (!pnh.getParam("repeat", repeat_))
    throw ConfigError(pnh.resolveName("repeat") + ": missing or not a bool (defaults: config/bench.yaml)");
  double control_rate = 0.0, sim_rate = 0.0;
  const std::string control_param = std::string(names::kConfigParam) + "/motion_control/control_rate";
  const std::string sim_param = std::string(names::kConfigParam) + "/simulation/rate";
  if (!nh.getParam(control_param, control_rate) || !(control_rate > 0.0))
    throw ConfigError(nh.resolveName(control_param) + ": missing or not > 0");
  if (!nh.getParam(sim_param, sim_rate) || !(sim_rate > 0.0))
    throw ConfigError(nh.resolveName(sim_param) + ": missing or not > 0");
  control_period_ = 1.0 / control_rate;
  sim_period_ = 1.0 / sim_rate;
  if (!pnh.getParam("cpu_nodes", cpu_nodes_) || cpu_nodes_.empty())
    throw ConfigError(pnh.resolveName("cpu_nodes") + ": missing or empty (list of node names)");
  pnh.param<std::string>("report_file", report_file_, "");
  pnh.param<std::string>("target_frame", target_frame_, "");
  cycle_queue_ = acquireCycleQueue(pnh, "cycle_thread");  // used by subscribe()
}

// ~targets_file, if set: the cases to move the targets through, and a publisher per effector.
void LatencyProbeNodelet::loadTargets()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  std::string targets_file;
  pnh.param<std::string>("targets_file", targets_file, "");
  if (targets_file.empty())
    return;
  if (target_frame_.empty() || !(target_period_ > 0.0))
    throw ConfigError(pnh.resolveName("targets_file") + ": needs target_frame and target_period > 0");
  const YAML::Node cases = requireNode(loadYamlFile(targets_file), "cases", targets_file);
  for (std::size_t i = 0; i < cases.size(); ++i)
  {
    const std::string path = targets_file + ": cases[" + std::to_string(i) + "]";
    Target t;
    t.effector = requireString(cases[i], "effector", path);
    const Eigen::Vector3d p = requireVector3(cases[i], "target", path);
    t.point.x = p.x();
    t.point.y = p.y();
    t.point.z = p.z();
    targets_.push_back(t);
    if (!target_pubs_.count(t.effector))
      target_pubs_[t.effector] =
          nh.advertise<geometry_msgs::PointStamped>(t.effector + "/" + names::kTargetSuffix, 1, true);
  }
}

void LatencyProbeNodelet::subscribe()
{
  // ~cycle_thread (default true): on the pipeline's cycle queue, beside the simulator's command
  // subscription, so the probe takes each message on the simulator's thread and adds no thread
  // hand-off of its own (ros/cycle_queue.h). false: the manager's multi-threaded queue, where a
  // message is taken by the first free worker thread.
  ros::NodeHandle mt = cycle_queue_ ? cycleHandle(getNodeHandle(), cycle_queue_) : getMTNodeHandle();
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  // Every subscription of the probe is load on the process it measures (two more callbacks per
  // cycle each): joint_states and self_distance only with ~stage_topics.
  getPrivateNodeHandle().param("stage_topics", stage_topics_, false);
  if (stage_topics_)
  {
    subscribers_.push_back(mt.subscribe<sensor_msgs::JointState>(
        names::kJointStates, 10,
        boost::function<void(const sensor_msgs::JointState::ConstPtr&)>(
            [this](const sensor_msgs::JointState::ConstPtr& m) {
              const ros::Time now = ros::Time::now();
              std::lock_guard<std::mutex> lock(mutex_);
              if (phase_ != Phase::Measuring)
                return;
              record(names::kJointStates, m, joint_states_, now);
              sim_steps_->add(m->header.stamp.toSec());
            }),
        ros::VoidConstPtr(), hints));
    subscribers_.push_back(mt.subscribe<SelfDistance>(
        names::kSelfDistance, 10,
        boost::function<void(const SelfDistance::ConstPtr&)>([this](const SelfDistance::ConstPtr& m) {
          const ros::Time now = ros::Time::now();
          std::lock_guard<std::mutex> lock(mutex_);
          if (phase_ == Phase::Measuring)
            record(names::kSelfDistance, m, self_distance_, now);
        }),
        ros::VoidConstPtr(), hints));
  }
  subscribers_.push_back(mt.subscribe<sensor_msgs::JointState>(
      names::kJointCenter, 10,
      boost::function<void(const sensor_msgs::JointState::ConstPtr&)>([this](const sensor_msgs::JointState::ConstPtr& m) {
        const ros::Time now = ros::Time::now();
        std::lock_guard<std::mutex> lock(mutex_);
        if (phase_ == Phase::Measuring)
          record(names::kJointCenter, m, joint_center_, now);
      }),
      ros::VoidConstPtr(), hints));
  subscribers_.push_back(mt.subscribe<sensor_msgs::JointState>(
      names::kJointCommand, 10,
      boost::function<void(const sensor_msgs::JointState::ConstPtr&)>([this](const sensor_msgs::JointState::ConstPtr& m) {
        const ros::Time now = ros::Time::now();
        std::lock_guard<std::mutex> lock(mutex_);
        if (phase_ != Phase::Measuring)
          return;
        record(names::kJointCommand, m, joint_command_, now);
        command_arrivals_->add(now.toSec());
        command_stamps_->add(m->header.stamp.toSec());
      }),
      ros::VoidConstPtr(), hints));
}

double LatencyProbeNodelet::cpuSeconds() const
{
  double sum = 0.0;
  for (int pid : cpu_pids_)
    sum += processCpuSeconds(pid);
  return sum;
}

void LatencyProbeNodelet::publishNextTarget()
{
  if (targets_.empty())
    return;
  const Target& t = targets_[next_target_];
  next_target_ = (next_target_ + 1) % targets_.size();
  geometry_msgs::PointStampedPtr msg(new geometry_msgs::PointStamped);
  msg->header.stamp = ros::Time::now();
  msg->header.frame_id = target_frame_;
  msg->point = t.point;
  target_pubs_[t.effector].publish(geometry_msgs::PointStampedConstPtr(msg));
}

void LatencyProbeNodelet::tick(const ros::WallTimerEvent&)
{
  const ros::WallTime now = ros::WallTime::now();
  const double elapsed = (now - started_).toSec();
  if (!targets_.empty() && (last_target_.isZero() || (now - last_target_).toSec() >= target_period_))
  {
    publishNextTarget();
    last_target_ = now;
  }
  Phase phase;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase = phase_;
  }
  if (phase == Phase::Warmup && elapsed >= warmup_)
    startWindow();
  else if (phase == Phase::Measuring && (now - window_start_).toSec() >= duration_)
  {
    finishWindow();
    if (repeat_)
    {
      resetStats();
      startWindow();
    }
  }
}

void LatencyProbeNodelet::resetStats()
{
  std::lock_guard<std::mutex> lock(mutex_);
  for (TopicStats* t : { &joint_states_, &self_distance_, &joint_center_, &joint_command_ })
  {
    t->received = 0;
    t->zero_copy = 0;
    t->latency_us.clear();  // keeps its capacity: a repeated window allocates nothing new
  }
  sim_steps_ = std::make_unique<PeriodMonitor>(sim_period_, tolerance_);
  command_arrivals_ = std::make_unique<PeriodMonitor>(control_period_, tolerance_, stall_tolerance_);
  command_stamps_ = std::make_unique<PeriodMonitor>(sim_period_, tolerance_);
}

void LatencyProbeNodelet::startWindow()
{
  cpu_pids_.clear();
  cpu_error_.clear();
  for (const std::string& node : cpu_nodes_)
  {
    std::string error;
    const int pid = nodePid(ros::names::resolve(node), error);
    if (pid < 0)
      cpu_error_ += (cpu_error_.empty() ? "" : "; ") + error;
    else
      cpu_pids_.push_back(pid);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  window_cpu_start_ = cpuSeconds();
  window_start_ = ros::WallTime::now();
  phase_ = Phase::Measuring;
  NODELET_INFO("LatencyProbeNodelet: measuring for %.1f s", duration_);
}

void LatencyProbeNodelet::finishWindow()
{
  YAML::Emitter out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    phase_ = Phase::Done;
    const double wall = (ros::WallTime::now() - window_start_).toSec();
    const double cpu = cpuSeconds() - window_cpu_start_;
    out << YAML::BeginMap;
    out << YAML::Key << "window_index" << YAML::Value << window_index_++;
    out << YAML::Key << "window_s" << YAML::Value << wall;
    out << YAML::Key << "control_period_us" << YAML::Value << 1e6 * control_period_;
    out << YAML::Key << "deadline_tolerance" << YAML::Value << tolerance_;
    if (stage_topics_)
    {
      emitTopic(out, "joint_states", joint_states_, false);
      out << YAML::Key << "missed_steps" << YAML::Value << sim_steps_->missed() << YAML::EndMap;
      emitTopic(out, "self_distance", self_distance_);
      out << YAML::EndMap;
    }
    emitTopic(out, "joint_center", joint_center_);
    out << YAML::EndMap;
    emitTopic(out, "joint_command", joint_command_);
    out << YAML::Key << "deadline_missed" << YAML::Value << command_arrivals_->missed();
    out << YAML::Key << "deadline_miss_pct" << YAML::Value << command_arrivals_->missedPercent();
    out << YAML::Key << "control_periods" << YAML::Value << command_arrivals_->expectedPeriods();
    out << YAML::Key << "largest_gap_us" << YAML::Value << 1e6 * command_arrivals_->largestStep();
    out << YAML::Key << "stall_tolerance" << YAML::Value << stall_tolerance_;
    out << YAML::Key << "stalls" << YAML::Value << command_arrivals_->stalls();
    out << YAML::Key << "deadline_missed_in_stalls" << YAML::Value << command_arrivals_->missedInStalls();
    out << YAML::Key << "joint_states_without_command" << YAML::Value << command_stamps_->missed();
    out << YAML::Key << "repeated_stamps" << YAML::Value << command_stamps_->repeats();
    out << YAML::EndMap;
    out << YAML::Key << "cpu" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "nodes" << YAML::Value << YAML::Flow << cpu_nodes_;
    out << YAML::Key << "pids" << YAML::Value << YAML::Flow << cpu_pids_;
    out << YAML::Key << "pct_of_one_core" << YAML::Value
        << (cpu_error_.empty() ? cpuPercent(cpu, wall) : std::nan(""));
    if (!cpu_error_.empty())
      out << YAML::Key << "error" << YAML::Value << cpu_error_;
    out << YAML::EndMap;
    out << YAML::EndMap;
  }
  std_msgs::StringPtr report(new std_msgs::String);
  report->data = std::string(out.c_str()) + "\n";
  report_pub_.publish(std_msgs::StringConstPtr(report));
  if (!report_file_.empty())
  {
    // Written under a temporary name and renamed: a reader never sees half a report.
    const std::string partial = report_file_ + ".partial";
    std::ofstream(partial) << report->data;
    if (std::rename(partial.c_str(), report_file_.c_str()) != 0)
      NODELET_ERROR("LatencyProbeNodelet: cannot write %s", report_file_.c_str());
  }
  NODELET_INFO("LatencyProbeNodelet: report\n%s", report->data.c_str());
}

}  // namespace self_collision_avoidance

PLUGINLIB_EXPORT_CLASS(self_collision_avoidance::LatencyProbeNodelet, nodelet::Nodelet)
