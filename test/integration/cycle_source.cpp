// rostest of the motion control's cycle source (cycle_source.h) on bringup.launch:
// - cycle_source.test, as it ships (auto): with the simulator's joint states at the control rate
//   the motion control reports cycling on each joint state (diagnostics "cycle source");
// - cycle_source_joint_state.test (cycle_on_joint_state:=true): every joint_command carries the
//   stamp of a joint state of its own, none computed again from the previous one;
// - cycle_source_slow.test (auto, joint states at a quarter of the control rate): it cycles on
//   its timer, several commands per joint state.
// ~expected_source: the diagnostics value expected; ~check_commands: compare the commands with
// the joint states. CycleThread: the cycle on the cycle queue's thread, or (cycle_thread_off.test)
// no such thread. RealtimeExec: the manager's launch prefix (scripts/realtime_exec) pins and
// raises the scheduling where allowed, and where refused warns once and runs the command anyway.
#include <self_collision_avoidance/ros/cycle_queue.h>
#include <self_collision_avoidance/ros/topic_names.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <dirent.h>
#include <ros/topic.h>
#include <sched.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <cstdio>
#include <mutex>
#include <thread>
#include <set>
#include <string>
#include <vector>

namespace names = self_collision_avoidance::names;

namespace
{
constexpr double kStartupTimeout = 60.0;  // s: the source is decided after the first window
constexpr double kWindow = 2.0;           // s of joint states and commands compared

std::string expectedSource()
{
  std::string value;
  ros::NodeHandle("~").param<std::string>("expected_source", value, "each joint state");
  return value;
}

bool checkCommands()
{
  bool value = true;
  ros::NodeHandle("~").param("check_commands", value, true);
  return value;
}

TEST(CycleSource, TheMotionControlReportsTheExpectedSourceAndCommandsFollowIt)
{
  ros::NodeHandle nh;
  const std::string expected = expectedSource();
  std::mutex mutex;
  std::string source;
  ros::Subscriber diagnostics = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 10, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
        for (const diagnostic_msgs::DiagnosticStatus& status : msg->status)
          for (const diagnostic_msgs::KeyValue& kv : status.values)
            if (kv.key == "cycle source")
            {
              std::lock_guard<std::mutex> lock(mutex);
              source = kv.value;
            }
      });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kStartupTimeout);
  while (ros::ok() && ros::WallTime::now() < deadline)
  {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (source == expected)
        break;
    }
    ros::WallDuration(0.1).sleep();
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_EQ(source, expected) << "the motion control's diagnostics, 'cycle source'";
  }
  if (!checkCommands())
    return;

  std::vector<std::uint64_t> state_list, command_stamps;
  bool counting = true;
  // The stamps of a topic's messages while counting.
  auto stampsOf = [&](const char* topic, std::vector<std::uint64_t>& stamps) {
    return nh.subscribe<sensor_msgs::JointState>(
        topic, 5000,
        [&](const sensor_msgs::JointState::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex);
          if (counting)
            stamps.push_back(msg->header.stamp.toNSec());
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  };
  ros::Subscriber states = stampsOf(names::kJointStates, state_list);
  ros::Subscriber commands = stampsOf(names::kJointCommand, command_stamps);
  ros::WallDuration(kWindow).sleep();
  std::lock_guard<std::mutex> lock(mutex);
  counting = false;
  const std::set<std::uint64_t> state_stamps(state_list.begin(), state_list.end());
  ASSERT_GT(state_stamps.size(), 10u);
  ASSERT_GT(command_stamps.size(), 10u);
  if (expected == "each joint state")
  {
    // One command per joint state: no stamp twice (the subscriptions start at different
    // moments, so the first and last few need not match).
    const std::set<std::uint64_t> distinct(command_stamps.begin(), command_stamps.end());
    EXPECT_EQ(distinct.size(), command_stamps.size()) << "commands computed again from the previous joint state";
    std::size_t from_states = 0;
    for (std::uint64_t s : command_stamps)
      from_states += state_stamps.count(s);
    EXPECT_GE(from_states + 10, command_stamps.size()) << "commands stamped with no joint state's stamp";
  }
  else
  {
    // The timer at the control rate, the joint states at a quarter of it: several commands per
    // joint state (at least two, room for a loaded machine).
    EXPECT_GT(command_stamps.size(), 2 * state_stamps.size())
        << command_stamps.size() << " commands, " << state_stamps.size() << " joint states";
  }
}

struct ShellRun
{
  int status = -1;
  std::string output;  // stdout and stderr
};

ShellRun shell(const std::string& command)
{
  ShellRun r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe)
    return r;
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe))
    r.output += buffer.data();
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const std::string kExec = std::string(SCA_SOURCE_DIR) + "/scripts/realtime_exec";

// The CPUs this process may use, as taskset prints them.
std::string allowedCpus(int* last)
{
  cpu_set_t set;
  CPU_ZERO(&set);
  std::string list;
  *last = -1;
  if (sched_getaffinity(0, sizeof(set), &set) != 0)
    return list;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(cpu, &set))
    {
      list += (list.empty() ? "" : ",") + std::to_string(cpu);
      *last = cpu;
    }
  return list;
}

TEST(RealtimeExec, AtNormalSchedulingAutoLeavesEveryCpuAndPassesTheExitStatusOn)
{
  int last = -1;
  const std::string cpus = allowedCpus(&last);
  const ShellRun r = shell(kExec + " --priority 0 --cpus auto -- sh -c 'taskset -pc $$; exit 3'");
  EXPECT_EQ(r.status, 3) << r.output;
  // taskset prints ranges (0-3) where a list (0,1,2,3) has more than two in a row.
  if (cpus.find(',') == cpus.rfind(','))
    EXPECT_NE(r.output.find("affinity list: " + cpus + "\n"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("WARNING"), std::string::npos) << r.output;
}

TEST(RealtimeExec, SchedFifoWhereAllowedOnTheLastAllowedCpu)
{
  if (shell("chrt -f 50 true").status != 0)
    GTEST_SKIP() << "SCHED_FIFO is not allowed here";
  int last = -1;
  const std::string cpus = allowedCpus(&last);
  const ShellRun r = shell(kExec + " --priority 50 --cpus auto -- sh -c 'chrt -p $$; taskset -pc $$'");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("SCHED_FIFO"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("priority: 50"), std::string::npos) << r.output;
  if (cpus.find(',') != std::string::npos)  // more than one CPU allowed: pinned to the last
    EXPECT_NE(r.output.find("affinity list: " + std::to_string(last) + "\n"), std::string::npos) << r.output;
}

TEST(RealtimeExec, RefusedSchedulingWarnsOnceWithWhatToSetAndStillRuns)
{
  // No rtprio limit and no CAP_SYS_NICE: what an unprivileged user has by default.
  const std::string drop = "prlimit --rtprio=0 setpriv --inh-caps=-sys_nice --bounding-set=-sys_nice ";
  if (shell(drop + "true").status != 0)
    GTEST_SKIP() << "prlimit / setpriv cannot drop the privilege here";
  const ShellRun r = shell(drop + kExec + " --priority 50 --cpus '' -- sh -c 'chrt -p $$; exit 4'");
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("SCHED_OTHER"), std::string::npos) << r.output;
  const std::size_t first = r.output.find("WARNING");
  ASSERT_NE(first, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("WARNING", first + 1), std::string::npos) << "one message: " << r.output;
  EXPECT_NE(r.output.find("rtprio"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("realtime_priority:=0"), std::string::npos) << r.output;
}

// The manager's thread of the given name: its tid, or 0 when it has none (/proc of this host:
// rostest starts the manager here).
long managerThread(const std::string& manager, const std::string& name)
{
  DIR* proc = opendir("/proc");
  if (proc == nullptr)
    return 0;
  long found = 0;
  while (dirent* entry = readdir(proc))
  {
    const std::string pid = entry->d_name;
    if (pid.find_first_not_of("0123456789") != std::string::npos)
      continue;
    std::ifstream cmdline_file("/proc/" + pid + "/cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(cmdline_file)), std::istreambuf_iterator<char>());
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    cmdline += ' ';
    if (cmdline.find("nodelet manager") == std::string::npos ||
        cmdline.find("__name:=" + manager + " ") == std::string::npos)
      continue;
    DIR* tasks = opendir(("/proc/" + pid + "/task").c_str());
    while (tasks != nullptr && found == 0)
    {
      dirent* task = readdir(tasks);
      if (task == nullptr)
        break;
      std::ifstream comm("/proc/" + pid + "/task/" + task->d_name + "/comm");
      std::string value;
      if (std::getline(comm, value) && value == name)
        found = std::atol(task->d_name);
    }
    if (tasks != nullptr)
      closedir(tasks);
    if (found != 0)
      break;
  }
  closedir(proc);
  return found;
}

// Voluntary context switches of a thread so far (-1: gone).
long voluntarySwitches(long tid)
{
  std::ifstream status("/proc/" + std::to_string(tid) + "/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("voluntary_ctxt_switches:", 0) == 0)
      return std::atol(line.substr(line.find(':') + 1).c_str());
  return -1;
}

// ~expect_cycle_thread (default true): the manager has the cycle queue's thread
// (ros/cycle_queue.h) and the cycle runs on it: it wakes for the joint states, at the control
// rate, where nothing else on it would (a lower bound of a tenth, for a slow sanitizer build).
// false (cycle_thread:=false): the manager has no such thread.
TEST(CycleThread, TheCycleRunsOnItsOwnThreadAsConfigured)
{
  bool expected = true;
  ros::NodeHandle("~").param("expect_cycle_thread", expected, true);
  ros::NodeHandle nh;
  ASSERT_TRUE(ros::topic::waitForMessage<sensor_msgs::JointState>(names::kJointCommand, nh,
                                                                 ros::Duration(kStartupTimeout)))
      << "no joint_command: the pipeline is not up";
  const long tid = managerThread("sca_manager", self_collision_avoidance::kCycleThreadName);
  if (!expected)
  {
    EXPECT_EQ(tid, 0) << "a thread named " << self_collision_avoidance::kCycleThreadName << " with cycle_thread false";
    return;
  }
  ASSERT_NE(tid, 0) << "no thread named " << self_collision_avoidance::kCycleThreadName << " in sca_manager";
  const long before = voluntarySwitches(tid);
  ros::WallDuration(1.0).sleep();
  const long after = voluntarySwitches(tid);
  ASSERT_GE(before, 0);
  EXPECT_GE(after - before, 100) << "the cycle thread hardly runs: the cycle is elsewhere";
}

TEST(RealtimeExec, BadArgumentsAreRefused)
{
  ShellRun r = shell(kExec + " --priority 100 -- true");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--priority"), std::string::npos) << r.output;
  r = shell(kExec + " --priority 10");
  EXPECT_EQ(r.status, 2) << r.output;
  r = shell(kExec + " --priority 0 --cpus 100000 -- true");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("refused"), std::string::npos) << r.output;
}
}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "cycle_source_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return result;
}
